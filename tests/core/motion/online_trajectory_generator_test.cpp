// The multi-joint generator: randomized property tests over target sequences (jumps, NaN and
// out-of-limit targets, speed override changes, stops), synchronisation and time optimality.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <limits>
#include <random>

#include "core/common/error.hpp"
#include "core/motion/online_trajectory_generator.hpp"
#include "tests/core/motion/motion_checks.hpp"
#include "tests/support/error_text.hpp"
#include "tests/support/robots.hpp"

namespace hg {
namespace {

double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

int uniformInt(std::mt19937& rng, int lo, int hi) {
  return std::uniform_int_distribution<int>(lo, hi)(rng);
}

/// Random limits for `dof` joints; now and then a continuous (unlimited) joint.
MotionLimits randomLimits(std::mt19937& rng, int dof) {
  MotionLimits limits;
  limits.lower.resize(dof);
  limits.upper.resize(dof);
  limits.max_velocity.resize(dof);
  limits.max_acceleration.resize(dof);
  limits.max_jerk.resize(dof);
  for (int i = 0; i < dof; ++i) {
    const bool continuous = uniform(rng, 0.0, 1.0) < 0.05;
    const double infinity = std::numeric_limits<double>::infinity();
    limits.lower[i] = continuous ? -infinity : uniform(rng, -3.0, 0.0);
    limits.upper[i] = continuous ? infinity : limits.lower[i] + uniform(rng, 0.1, 6.0);
    limits.max_velocity[i] = uniform(rng, 0.3, 4.0);
    limits.max_acceleration[i] = limits.max_velocity[i] * uniform(rng, 1.0, 10.0);
    limits.max_jerk[i] = limits.max_acceleration[i] * uniform(rng, 5.0, 50.0);
  }
  return limits;
}

double finiteLower(const MotionLimits& limits, int i) {
  return std::isfinite(limits.lower[i]) ? limits.lower[i] : -M_PI;
}
double finiteUpper(const MotionLimits& limits, int i) {
  return std::isfinite(limits.upper[i]) ? limits.upper[i] : M_PI;
}

/// A random valid target: anywhere, on a limit, or near the current target.
JointVector randomTarget(std::mt19937& rng, const MotionLimits& limits,
                         const JointVector& current) {
  const int dof = static_cast<int>(limits.lower.size());
  JointVector target(dof);
  const double kind = uniform(rng, 0.0, 1.0);
  for (int i = 0; i < dof; ++i) {
    const double lo = finiteLower(limits, i), hi = finiteUpper(limits, i);
    if (kind < 0.1) {
      target[i] = uniform(rng, 0.0, 1.0) < 0.5 ? lo : hi;  // on the limits
    } else if (kind < 0.2) {
      target[i] = std::clamp(current[i] + uniform(rng, -0.01, 0.01), lo, hi);  // small step
    } else if (kind < 0.25) {
      target[i] = current[i];
    } else {
      target[i] = uniform(rng, lo, hi);
    }
  }
  return target;
}

/// Time bound to reach `target` from the generator's state: the shortest stop, then a
/// rest-to-rest move over at most the remaining distance plus the stopping distance, 10% slack.
double reachBound(const OnlineTrajectoryGenerator& otg, const JointVector& target) {
  const MotionLimits& limits = otg.limits();
  double bound = 0.0;
  for (int i = 0; i < otg.dof(); ++i) {
    const double v = otg.velocity()[i], a = otg.acceleration()[i];
    const double A = limits.max_acceleration[i], J = limits.max_jerk[i];
    const double stop_s = test::stopTimeBound(v, a, A, J);
    const double envelope = std::abs(v) + a * a / (2.0 * J);
    const double distance = std::abs(target[i] - otg.position()[i]) + envelope * stop_s;
    const double move_s =
        test::restToRestTime(distance, otg.velocityScale() * limits.max_velocity[i], A, J);
    bound = std::max(bound, stop_s + move_s);
  }
  return 1.1 * bound + 3.0 * otg.cycle();
}

double stopBound(const OnlineTrajectoryGenerator& otg) {
  double bound = 0.0;
  for (int i = 0; i < otg.dof(); ++i)
    bound = std::max(
        bound, test::stopTimeBound(otg.velocity()[i], otg.acceleration()[i],
                                   otg.limits().max_acceleration[i], otg.limits().max_jerk[i]));
  return bound + 2.0 * otg.cycle();
}

struct SequenceStats {
  long steps = 0, targets = 0, reached = 0, rejected = 0, stops = 0, scale_changes = 0;
  long position_brakes = 0;
  double worst_reach_ratio = 0.0, worst_stop_ratio = 0.0;
};

/// Runs one random sequence of `changes` target changes; returns false on the first failure.
::testing::AssertionResult runSequence(std::mt19937& rng, int changes, SequenceStats& stats) {
  const int dof = uniformInt(rng, 1, kMaxJoints);
  const MotionLimits limits = randomLimits(rng, dof);
  const double cycle_s = uniform(rng, 0.0, 1.0) < 0.5 ? 0.004 : 0.012;
  OnlineTrajectoryGenerator otg(limits, cycle_s);
  JointVector start(dof);
  for (int i = 0; i < dof; ++i)
    start[i] = uniform(rng, finiteLower(limits, i), finiteUpper(limits, i));
  otg.reset(start);
  test::LimitChecker checker(limits, cycle_s);
  checker.check(otg.position(), otg.velocity(), otg.acceleration());
  auto stepChecked = [&]() {
    const MotionStatus status = otg.step();
    ++stats.steps;
    checker.check(otg.position(), otg.velocity(), otg.acceleration());
    return status;
  };
  for (int change = 0; change < changes; ++change) {
    const double event = uniform(rng, 0.0, 1.0);
    if (event < 0.05) {
      // Invalid: NaN, out of the limits or the wrong size; the old target stays.
      const JointVector before = otg.target();
      JointVector bad = randomTarget(rng, limits, otg.target());
      const int kind = uniformInt(rng, 0, 2), joint = uniformInt(rng, 0, dof - 1);
      if (kind == 0) bad[joint] = std::numeric_limits<double>::quiet_NaN();
      if (kind == 1) bad[joint] = finiteUpper(limits, joint) + uniform(rng, 1e-9, 1.0);
      if (kind == 1 && !std::isfinite(limits.upper[joint]))
        bad[joint] = std::numeric_limits<double>::infinity();
      if (kind == 2) bad.conservativeResize(dof == kMaxJoints ? dof - 1 : dof + 1);
      if (otg.setTarget(bad)) return ::testing::AssertionFailure() << "accepted an invalid target";
      if (otg.target() != before) return ::testing::AssertionFailure() << "lost the old target";
      ++stats.rejected;
    } else if (event < 0.09) {
      otg.setVelocityScale(uniform(rng, 0.0, 1.0) < 0.2 ? 1.0 : uniform(rng, 0.05, 1.0));
      ++stats.scale_changes;
    } else if (event < 0.12) {
      // Stop on demand: at rest within the shortest-stop bound.
      const double bound_s = stopBound(otg);
      otg.requestStop();
      double t = 0.0;
      while (stepChecked() != MotionStatus::Stopped) {
        t += cycle_s;
        if (t > bound_s)
          return ::testing::AssertionFailure() << "stop took more than " << bound_s << " s";
      }
      t += cycle_s;
      stats.worst_stop_ratio = std::max(stats.worst_stop_ratio, t / bound_s);
      if (!otg.velocity().isZero(0.0) || !otg.acceleration().isZero(0.0))
        return ::testing::AssertionFailure() << "stopped but still moving";
      ++stats.stops;
      if (checker.failed()) break;
    }
    const JointVector target = randomTarget(rng, limits, otg.target());
    if (!otg.setTarget(target)) return ::testing::AssertionFailure() << "rejected a valid target";
    ++stats.targets;
    const bool hold_until_reached = change == changes - 1 || uniform(rng, 0.0, 1.0) < 0.06;
    if (hold_until_reached) {
      const double bound_s = reachBound(otg, target);
      double t = 0.0;
      while (stepChecked() != MotionStatus::Reached) {
        t += cycle_s;
        if (t > bound_s || checker.failed()) break;
      }
      t += cycle_s;
      if (checker.failed()) break;
      if (t > bound_s)
        return ::testing::AssertionFailure()
               << "target not reached within " << bound_s << " s (dof " << dof << ")";
      if ((otg.position() - target).cwiseAbs().maxCoeff() > 1e-6)
        return ::testing::AssertionFailure() << "reached, but not on the target";
      stats.worst_reach_ratio = std::max(stats.worst_reach_ratio, t / bound_s);
      ++stats.reached;
    } else {
      for (int k = uniformInt(rng, 1, 25); k > 0 && !checker.failed(); --k) stepChecked();
    }
    if (checker.failed()) break;
  }
  stats.position_brakes += otg.positionBrakes();
  if (checker.failed()) return ::testing::AssertionFailure() << checker.failure();
  return ::testing::AssertionSuccess();
}

TEST(OnlineTrajectoryGenerator, RandomTargetSequencesNeverBreakALimit) {
  // 10^4 sequences × 100 target changes = the 10^6 random targets; HG_TEST_CASES sets
  // the number of sequences.
  const int sequences = test::caseCount(10000);
  const int changes = 100;
  std::mt19937 rng(2024);
  SequenceStats stats;
  const auto start = std::chrono::steady_clock::now();
  for (int s = 0; s < sequences; ++s) {
    const auto result = runSequence(rng, changes, stats);
    ASSERT_TRUE(result) << "sequence " << s;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "[ stats    ] %d sequences, %ld targets, %ld cycles in %.1f s: %ld reached, %ld rejected, "
      "%ld stops, %ld scale changes, %ld position brakes; worst reach %.2f, stop %.2f of bound\n",
      sequences, stats.targets, stats.steps, seconds, stats.reached, stats.rejected, stats.stops,
      stats.scale_changes, stats.position_brakes, stats.worst_reach_ratio, stats.worst_stop_ratio);
}

TEST(OnlineTrajectoryGenerator, PointToPointJointsArriveTogether) {
  std::mt19937 rng(7);
  const int cases = test::caseCount(2000);
  const MotionLimits kr5 = MotionLimits::fromModel(test::kr5().kinematics, MotionSettings{});
  for (int c = 0; c < cases; ++c) {
    const bool random_limits = c % 2 == 1;
    const MotionLimits limits = random_limits ? randomLimits(rng, uniformInt(rng, 2, 8)) : kr5;
    const int dof = limits.dof();
    const double cycle_s = c % 4 < 2 ? 0.004 : 0.012;
    OnlineTrajectoryGenerator otg(limits, cycle_s);
    JointVector start(dof), target(dof);
    for (int i = 0; i < dof; ++i) {
      start[i] = uniform(rng, finiteLower(limits, i), finiteUpper(limits, i));
      target[i] = uniform(rng, finiteLower(limits, i), finiteUpper(limits, i));
    }
    otg.reset(start);
    ASSERT_TRUE(otg.setTarget(target));
    // Arrival: the first cycle on which the joint's setpoint is the target at rest.
    std::array<int, kMaxJoints> arrival{};
    arrival.fill(-1);
    MotionStatus status = MotionStatus::Moving;
    for (int k = 1; status != MotionStatus::Reached; ++k) {
      ASSERT_LT(k, 100000);
      status = otg.step();
      for (int i = 0; i < dof; ++i)
        if (arrival[i] < 0 && otg.position()[i] == target[i] && otg.velocity()[i] == 0.0)
          arrival[i] = k;
    }
    const int first = *std::min_element(arrival.begin(), arrival.begin() + dof);
    const int last = *std::max_element(arrival.begin(), arrival.begin() + dof);
    ASSERT_GT(first, 0);
    EXPECT_LE(last - first, 1) << "case " << c;
  }
}

TEST(OnlineTrajectoryGenerator, SingleJointMoveIsNearTimeOptimal) {
  std::mt19937 rng(8);
  const int cases = test::caseCount(2000);
  for (int c = 0; c < cases; ++c) {
    const MotionLimits limits = randomLimits(rng, uniformInt(rng, 1, 6));
    const int joint = uniformInt(rng, 0, limits.dof() - 1);
    const double cycle_s = c % 2 ? 0.004 : 0.012;
    OnlineTrajectoryGenerator otg(limits, cycle_s);
    JointVector start(limits.dof());
    for (int i = 0; i < limits.dof(); ++i)
      start[i] = uniform(rng, finiteLower(limits, i), finiteUpper(limits, i));
    otg.reset(start);
    JointVector target = start;
    target[joint] = uniform(rng, finiteLower(limits, joint), finiteUpper(limits, joint));
    ASSERT_TRUE(otg.setTarget(target));
    int cycles = 0;
    while (otg.step() != MotionStatus::Reached) ASSERT_LT(++cycles, 100000);
    ++cycles;
    const double minimum =
        test::restToRestTime(target[joint] - start[joint], limits.max_velocity[joint],
                             limits.max_acceleration[joint], limits.max_jerk[joint]);
    EXPECT_LE(cycles * cycle_s, 1.05 * minimum + 2.0 * cycle_s) << "case " << c;
    EXPECT_GE(cycles * cycle_s, minimum - 1e-9) << "case " << c;
  }
}

TEST(OnlineTrajectoryGenerator, LoweredScaleBrakesUnderTheNewLimitWithinLimits) {
  std::mt19937 rng(9);
  const int cases = test::caseCount(2000);
  for (int c = 0; c < cases; ++c) {
    const MotionLimits limits = randomLimits(rng, 6);
    OnlineTrajectoryGenerator otg(limits, 0.004);
    JointVector start(6), target(6);
    for (int i = 0; i < 6; ++i) {
      start[i] = finiteLower(limits, i);
      target[i] = finiteUpper(limits, i);
    }
    otg.reset(start);
    ASSERT_TRUE(otg.setTarget(target));
    test::LimitChecker checker(limits, 0.004);
    for (int k = uniformInt(rng, 1, 200); k > 0; --k) {
      otg.step();
      ASSERT_TRUE(checker.check(otg.position(), otg.velocity(), otg.acceleration()))
          << checker.failure();
    }
    const double scale = uniform(rng, 0.05, 0.9);
    const double brake_s = stopBound(otg);
    otg.setVelocityScale(scale);
    double t = 0.0;
    while (otg.step() != MotionStatus::Reached) {
      t += 0.004;
      ASSERT_TRUE(checker.check(otg.position(), otg.velocity(), otg.acceleration()))
          << checker.failure();
      if (t > brake_s) {
        for (int i = 0; i < 6; ++i)
          ASSERT_LE(std::abs(otg.velocity()[i]), scale * limits.max_velocity[i] * (1 + 1e-9))
              << "case " << c << " joint " << i << " still too fast " << t << " s after";
      }
      ASSERT_LT(t, 1000.0);
    }
  }
}

TEST(OnlineTrajectoryGenerator, ReversalNextToALimitKeepsThePositionLimit) {
  // Full speed towards the upper limit, then the target flips between the limit and just below
  // it: the overshoot must be braked inside the limits.
  std::mt19937 rng(10);
  const int cases = test::caseCount(5000);
  for (int c = 0; c < cases; ++c) {
    const MotionLimits limits = randomLimits(rng, 1);
    const double lo = finiteLower(limits, 0), hi = finiteUpper(limits, 0);
    OnlineTrajectoryGenerator otg(limits, c % 2 ? 0.004 : 0.012);
    test::LimitChecker checker(limits, otg.cycle());
    otg.reset(JointVector::Constant(1, lo));
    ASSERT_TRUE(otg.setTarget(JointVector::Constant(1, hi)));
    for (int k = 0; k < 400; ++k) {
      if (k > 0 && uniform(rng, 0.0, 1.0) < 0.2)
        otg.setTarget(JointVector::Constant(1, hi - uniform(rng, 0.0, 0.2) * (hi - lo)));
      if (uniform(rng, 0.0, 1.0) < 0.05) otg.setVelocityScale(uniform(rng, 0.1, 1.0));
      otg.step();
      ASSERT_TRUE(checker.check(otg.position(), otg.velocity(), otg.acceleration()))
          << "case " << c << ": " << checker.failure();
    }
  }
}

TEST(OnlineTrajectoryGenerator, ConfigurationErrorsNameTheValue) {
  MotionLimits limits = MotionLimits::fromModel(test::kr5().kinematics, MotionSettings{});
  limits.max_jerk[2] = -1.0;
  try {
    OnlineTrajectoryGenerator otg(limits, 0.004);
    FAIL() << "accepted a negative jerk limit";
  } catch (const LoadError& error) {
    EXPECT_STREQ(error.what(),
                 "<input>: motion limits: joint 2: max_jerk = -1 must be positive and finite");
  }
  MotionSettings settings;
  settings.velocity_fraction = 1.5;
  EXPECT_EQ(test::errorText(validateMotionSettings(settings)),
            "velocity_fraction = 1.5 must be in (0, 1]");
}

}  // namespace
}  // namespace hg
