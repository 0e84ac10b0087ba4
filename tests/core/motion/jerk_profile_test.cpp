// Single-axis profiles: ground truth (the analytic minimum time), exact end states and the limit
// invariants on densely sampled random states.
#include <gtest/gtest.h>

#include <random>

#include "core/motion/jerk_profile.hpp"
#include "tests/core/motion/motion_checks.hpp"
#include "tests/support/robots.hpp"

namespace hg {
namespace {

struct RandomCase {
  AxisLimits limits;   ///< the plan's limits (velocity possibly below the start speed)
  double v_max = 0.0;  ///< the start lies within this speed envelope
  AxisState start;
  double target = 0.0;
};

double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

/// Random limits and a random state whose velocity envelope lies within v_max.
RandomCase randomCase(std::mt19937& rng) {
  RandomCase c;
  c.v_max = uniform(rng, 0.1, 5.0);
  c.limits.acceleration = c.v_max * uniform(rng, 0.5, 20.0);
  c.limits.jerk = c.limits.acceleration * uniform(rng, 2.0, 100.0);
  c.limits.velocity = c.v_max * (uniform(rng, 0.0, 1.0) < 0.3 ? uniform(rng, 0.01, 1.0) : 1.0);
  const int kind = std::uniform_int_distribution<int>(0, 3)(rng);
  c.start.p = uniform(rng, -3.0, 3.0);
  if (kind > 0) {
    c.start.a = uniform(rng, -1.0, 1.0) * c.limits.acceleration;
    const double reserve = c.start.a * c.start.a / (2.0 * c.limits.jerk);
    c.start.v = uniform(rng, -1.0, 1.0) * c.v_max;
    // Keep the envelope |v + a|a|/(2j)| within v_max.
    const double natural = c.start.v + std::copysign(reserve, c.start.a);
    if (std::abs(natural) > c.v_max) c.start.v -= natural - std::copysign(c.v_max, natural);
    if (kind == 3) c.start.a = 0.0;
  }
  const double jump = uniform(rng, 0.0, 1.0);
  c.target = jump < 0.1
                 ? c.start.p
                 : c.start.p + uniform(rng, -1.0, 1.0) * std::pow(10.0, uniform(rng, -4.0, 1.0));
  return c;
}

/// Samples the profile densely and checks the invariants every profile promises.
void expectValid(const JerkProfile& profile, const RandomCase& c, const std::string& label) {
  const double v_bound = std::max(velocityEnvelope(c.start, c.limits.jerk), c.limits.velocity);
  const PositionRange range = profile.positionRange();
  const double peak = profile.peakSpeed();
  EXPECT_LE(peak, v_bound * (1.0 + 1e-9) + 1e-12) << label;
  const int samples = 200;
  const double dt = profile.duration() / samples;
  AxisState previous = profile.at(0.0);
  EXPECT_NEAR(previous.p, c.start.p, 1e-15) << label;
  for (int k = 1; k <= samples + 2; ++k) {
    const AxisState s = profile.at(k * dt);
    ASSERT_TRUE(std::isfinite(s.p) && std::isfinite(s.v) && std::isfinite(s.a)) << label;
    EXPECT_LE(std::abs(s.v), peak + 1e-12) << label << " t " << k * dt;
    EXPECT_LE(std::abs(s.a), c.limits.acceleration * (1.0 + 1e-9)) << label;
    if (dt > 0.0) {
      EXPECT_LE(std::abs(s.a - previous.a) / dt, c.limits.jerk * (1.0 + 1e-6)) << label;
    }
    EXPECT_GE(s.p, range.min - 1e-10)
        << label << " by " << range.min - s.p << " t " << k * dt << " of " << profile.duration();
    EXPECT_LE(s.p, range.max + 1e-10)
        << label << " by " << s.p - range.max << " t " << k * dt << " of " << profile.duration();
    previous = s;
  }
  EXPECT_EQ(profile.end().v, 0.0) << label;
  EXPECT_EQ(profile.end().a, 0.0) << label;
}

TEST(JerkProfile, RestToRestMatchesTheAnalyticMinimumTime) {
  std::mt19937 rng(1);
  const int cases = test::caseCount(20000);
  for (int c = 0; c < cases; ++c) {
    const double v = uniform(rng, 0.1, 5.0), a = v * uniform(rng, 0.5, 20.0),
                 j = a * uniform(rng, 2.0, 100.0);
    const double distance =
        std::copysign(std::pow(10.0, uniform(rng, -5.0, 1.0)), uniform(rng, -1.0, 1.0));
    const AxisState start{uniform(rng, -2.0, 2.0), 0.0, 0.0};
    JerkProfile profile;
    ASSERT_TRUE(planToTarget(start, start.p + distance, {v, a, j}, profile));
    const double expected = test::restToRestTime(distance, v, a, j);
    ASSERT_NEAR(profile.duration(), expected, 1e-9 * expected) << "case " << c;
    EXPECT_NEAR(profile.at(profile.duration() * (1.0 - 1e-12)).p, start.p + distance,
                1e-9 * (1.0 + std::abs(distance)));
    EXPECT_EQ(profile.end().p, start.p + distance);
  }
}

TEST(JerkProfile, RandomStatesReachTheTargetWithinTheLimits) {
  std::mt19937 rng(2);
  const int cases = test::caseCount(20000);
  for (int c = 0; c < cases; ++c) {
    const RandomCase rc = randomCase(rng);
    JerkProfile profile;
    ASSERT_TRUE(planToTarget(rc.start, rc.target, rc.limits, profile));
    const std::string label = "case " + std::to_string(c);
    expectValid(profile, rc, label);
    // Continuous at the end (the end state was snapped to the target).
    const AxisState before = profile.at(profile.duration() * (1.0 - 1e-13));
    EXPECT_NEAR(before.p, rc.target, 1e-9 * (1.0 + std::abs(rc.target))) << label;
    EXPECT_EQ(profile.end().p, rc.target) << label;
    // Never slower than stopping and then moving rest-to-rest (a feasible alternative), with
    // slack for the near-optimal branch.
    const double stop = stopPosition(rc.start, rc.limits);
    const double bound =
        test::stopTimeBound(rc.start.v, rc.start.a, rc.limits.acceleration, rc.limits.jerk) +
        test::restToRestTime(rc.target - stop, rc.limits.velocity, rc.limits.acceleration,
                             rc.limits.jerk);
    EXPECT_LE(profile.duration(), 1.05 * bound + 1e-9) << label;
    if (HasFailure()) break;
  }
}

TEST(JerkProfile, StopIsTheShortestAndWithinTheBound) {
  std::mt19937 rng(3);
  const int cases = test::caseCount(20000);
  for (int c = 0; c < cases; ++c) {
    const RandomCase rc = randomCase(rng);
    const JerkProfile stop = planStop(rc.start, rc.limits);
    const std::string label = "case " + std::to_string(c);
    RandomCase bounded = rc;
    bounded.limits.velocity = 0.0;
    expectValid(stop, bounded, label);
    EXPECT_LE(
        stop.duration(),
        test::stopTimeBound(rc.start.v, rc.start.a, rc.limits.acceleration, rc.limits.jerk) + 1e-12)
        << label;
    EXPECT_NEAR(stop.end().p, stopPosition(rc.start, rc.limits), 1e-12) << label;
    // Lower bound for any stop: the acceleration must reach zero (|a|/j) and the speed must be
    // removed with |a| ≤ a_max; the shortest stop is within a few percent of max(|a|/j, |v|/a).
    EXPECT_GE(stop.duration() + 1e-12, std::abs(rc.start.a) / rc.limits.jerk) << label;
    if (HasFailure()) break;
  }
}

TEST(JerkProfile, StretchedProfilesTakeTheRequestedDuration) {
  std::mt19937 rng(4);
  const int cases = test::caseCount(20000);
  int stretched = 0, from_rest = 0;
  for (int c = 0; c < cases; ++c) {
    RandomCase rc = randomCase(rng);
    const bool rest = c % 2 == 0;
    if (rest) rc.start.v = rc.start.a = 0.0;
    JerkProfile fastest;
    ASSERT_TRUE(planToTarget(rc.start, rc.target, rc.limits, fastest));
    const double duration = fastest.duration() * uniform(rng, 1.0, 20.0) + uniform(rng, 0.0, 0.1);
    JerkProfile profile;
    const std::string label = "case " + std::to_string(c);
    if (!planToTargetIn(rc.start, rc.target, rc.limits, duration, profile)) {
      // Only a move that needs no motion may refuse from rest.
      if (rest) {
        EXPECT_NEAR(rc.target, rc.start.p, 1e-12) << label << " T " << duration;
      }
      continue;
    }
    ++stretched;
    from_rest += rest;
    EXPECT_NEAR(profile.duration(), duration, 1e-8 * duration) << label;
    EXPECT_EQ(profile.end().p, rc.target) << label;
    expectValid(profile, rc, label);
    if (HasFailure()) break;
  }
  EXPECT_GT(from_rest, cases * 0.4);
  EXPECT_GT(stretched, cases * 0.6);
}

TEST(JerkProfile, ZeroVelocityLimitBrakesAndReportsIncomplete) {
  const AxisLimits limits{0.0, 2.0, 20.0};
  JerkProfile profile;
  EXPECT_FALSE(planToTarget({0.0, 0.5, 0.3}, 3.0, limits, profile));
  EXPECT_EQ(profile.end().v, 0.0);
  EXPECT_NEAR(profile.end().p, stopPosition({0.0, 0.5, 0.3}, limits), 1e-15);
  // Already on the target at rest: nothing to do, complete.
  EXPECT_TRUE(planToTarget({1.0, 0.0, 0.0}, 1.0, limits, profile));
  EXPECT_EQ(profile.duration(), 0.0);
}

}  // namespace
}  // namespace hg
