// Retiming: the output respects every limit, checked by finite differences on a dense sampling
// (independently of the exact peak formulas the retimer uses), the limits are actually reached,
// the speed override scales time exactly, and the waypoints never change.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "core/trajectory/interpolation.hpp"
#include "core/trajectory/retime.hpp"
#include "tests/core/trajectory/trajectory_fixtures.hpp"
#include "tests/support/error_text.hpp"

namespace hg {
namespace {

using ::testing::HasSubstr;

const KinematicModel& kr5() { return test::kr5().kinematics; }

MotionLimits kr5Limits() { return MotionLimits::fromModel(kr5(), MotionSettings{}); }

struct Peaks {
  Eigen::VectorXd velocity, acceleration, jerk;  ///< finite-difference peaks per joint
  bool within_position_limits = true;
  bool within_waypoint_hull = true;  ///< each joint stays between its segment's waypoint values
};

/// Dense finite differences of the retimed motion: first, second and third differences at step
/// dt. Each is a weighted mean of the true derivative over a window (the acceleration steps of
/// Pchip included), so none can exceed the true peak.
Peaks finiteDifferencePeaks(const Trajectory& t, double dt) {
  const TrajectoryInterpolant motion(t);
  const int dof = t.dof();
  Peaks peaks{Eigen::VectorXd::Zero(dof), Eigen::VectorXd::Zero(dof), Eigen::VectorXd::Zero(dof)};
  std::vector<Eigen::VectorXd> q;
  const double start = motion.startTime(), end = motion.endTime();
  const long steps = static_cast<long>(std::ceil((end - start) / dt));
  for (long i = -3; i <= steps + 3; ++i) q.push_back(motion.positionAt(start + i * dt));
  for (std::size_t i = 0; i < q.size(); ++i) {
    const double time = start + (static_cast<long>(i) - 3) * dt;
    if (!kr5().withinLimits(q[i])) peaks.within_position_limits = false;
    if (time > start && time < end) {
      const int k = motion.segmentAt(time);
      const Eigen::VectorXd& a = t.waypoints[k].q;
      const Eigen::VectorXd& b = t.waypoints[k + 1].q;
      if ((q[i].array() < a.cwiseMin(b).array() - 1e-12).any() ||
          (q[i].array() > a.cwiseMax(b).array() + 1e-12).any())
        peaks.within_waypoint_hull = false;
    }
    if (i >= 1) peaks.velocity = peaks.velocity.cwiseMax(((q[i] - q[i - 1]) / dt).cwiseAbs());
    if (i >= 2)
      peaks.acceleration =
          peaks.acceleration.cwiseMax(((q[i] - 2 * q[i - 1] + q[i - 2]) / (dt * dt)).cwiseAbs());
    if (i >= 3)
      peaks.jerk = peaks.jerk.cwiseMax(
          ((q[i] - 3 * q[i - 1] + 3 * q[i - 2] - q[i - 3]) / (dt * dt * dt)).cwiseAbs());
  }
  return peaks;
}

Trajectory retimed(const Trajectory& t, const MotionLimits& limits, const RetimeSettings& s) {
  const RetimeResult result = retimeTrajectory(t, limits, s);
  EXPECT_EQ(result.status, RetimeStatus::Ok) << result.message;
  return applyTimes(t, result.times, s.interpolation);
}

TEST(Retime, RespectsEveryLimitOnADenseSampling) {
  const MotionLimits limits = kr5Limits();
  std::mt19937 rng(51);
  const double speeds[] = {100.0, 50.0, 13.0};
  double tightest = 0.0;
  for (int c = 0; c < test::caseCount(24); ++c) {
    Trajectory input = c % 3 == 2 ? test::recordedLikeTrajectory(kr5(), rng, 60 + c, 0.05)
                                  : test::randomTrajectory(kr5(), rng, 2 + c);
    if (c % 5 == 3) input.waypoints[1].q = input.waypoints[0].q;  // a segment that does not move
    RetimeSettings settings;
    settings.speed_percent = speeds[c % 3];
    settings.interpolation = c % 2 ? Interpolation::StopAtWaypoints : Interpolation::Pchip;
    const Trajectory output = retimed(input, limits, settings);
    const double s = settings.speed_percent / 100.0;
    const double dt = std::min(2e-4, output.duration() / 20000.0);
    const Peaks peaks = finiteDifferencePeaks(output, dt);
    for (int j = 0; j < 6; ++j) {
      const double v = limits.max_velocity[j] * s, a = limits.max_acceleration[j] * s * s,
                   jerk = limits.max_jerk[j] * s * s * s;
      ASSERT_LE(peaks.velocity[j], v * (1 + 1e-9) + 1e-9) << "case " << c << " joint " << j;
      ASSERT_LE(peaks.acceleration[j], a * (1 + 1e-6) + 1e-6) << "case " << c << " joint " << j;
      if (settings.interpolation == Interpolation::StopAtWaypoints) {
        ASSERT_LE(peaks.jerk[j], jerk * (1 + 1e-3) + 1e-3) << "case " << c << " joint " << j;
      }
      tightest = std::max({tightest, peaks.velocity[j] / v, std::sqrt(peaks.acceleration[j] / a)});
    }
    EXPECT_TRUE(peaks.within_position_limits) << "case " << c;
    EXPECT_TRUE(peaks.within_waypoint_hull) << "case " << c;
    // The exact sampler agrees: no analytic velocity above the limit either.
    const TrajectoryInterpolant motion(output);
    for (double time = motion.startTime(); time < motion.endTime(); time += dt * 7) {
      const TrajectorySample sample = motion.at(time);
      for (int j = 0; j < 6; ++j)
        ASSERT_LE(std::abs(sample.v[j]), limits.max_velocity[j] * s * (1 + 1e-9));
    }
    // Retiming keeps the waypoints.
    for (std::size_t i = 0; i < input.size(); ++i) {
      ASSERT_TRUE(output.waypoints[i].q == input.waypoints[i].q);
      ASSERT_TRUE(output.waypoints[i].measured == input.waypoints[i].measured);
    }
    EXPECT_EQ(output.waypoints[0].t_s, input.waypoints[0].t_s);
  }
  EXPECT_GT(tightest, 0.99);  // the limits are reached, not just respected
}

TEST(Retime, EverySegmentIsLimitedBySomeJoint) {
  std::mt19937 rng(52);
  for (int c = 0; c < test::caseCount(10); ++c) {
    const Trajectory input = test::randomTrajectory(kr5(), rng, 5 + 7 * c);
    for (const Interpolation law : {Interpolation::Pchip, Interpolation::StopAtWaypoints}) {
      RetimeSettings settings;
      settings.interpolation = law;
      const RetimeResult result = retimeTrajectory(input, kr5Limits(), settings);
      ASSERT_EQ(result.status, RetimeStatus::Ok);
      EXPECT_LT(result.iterations, settings.max_iterations);
      double highest = 0.0;
      int tight = 0;
      for (const SegmentLimit& limit : result.limits) {
        EXPECT_LE(limit.ratio, 1.0);
        EXPECT_GE(limit.ratio, law == Interpolation::Pchip ? 0.5 : 1.0 - 1e-6);
        EXPECT_GE(limit.joint, 0);
        tight += limit.ratio >= 0.98;
        highest = std::max(highest, limit.ratio);
      }
      // Nearly every segment ends at some joint's limit (all of them for StopAtWaypoints).
      EXPECT_GE(tight, 0.95 * static_cast<double>(result.limits.size()));
      EXPECT_NEAR(highest, 1.0, 1e-8);
      // segmentLimits() on the output reports the same ratios.
      const auto check = segmentLimits(applyTimes(input, result.times, law), kr5Limits());
      for (std::size_t k = 0; k < check.size(); ++k)
        EXPECT_NEAR(check[k].ratio, result.limits[k].ratio, 1e-12);
    }
  }
}

TEST(Retime, StopAtWaypointsIsTheClosedFormOptimum) {
  const Trajectory input = test::pickAndPlace();
  const MotionLimits limits = kr5Limits();
  RetimeSettings settings;
  settings.interpolation = Interpolation::StopAtWaypoints;
  const RetimeResult result = retimeTrajectory(input, limits, settings);
  for (std::size_t k = 0; k + 1 < input.size(); ++k) {
    double h = 0.0;
    for (int j = 0; j < 6; ++j) {
      const double d = std::abs(input.waypoints[k + 1].q[j] - input.waypoints[k].q[j]);
      h = std::max({h, 1.875 * d / limits.max_velocity[j],
                    std::sqrt(5.773502691896258 * d / limits.max_acceleration[j]),
                    std::cbrt(60.0 * d / limits.max_jerk[j])});
    }
    EXPECT_NEAR(result.times[k + 1] - result.times[k], h, 1e-8 * h) << "segment " << k;
  }
}

TEST(Retime, SpeedOverrideScalesTimeExactly) {
  std::mt19937 rng(53);
  const Trajectory input = test::randomTrajectory(kr5(), rng, 20);
  for (const Interpolation law : {Interpolation::Pchip, Interpolation::StopAtWaypoints}) {
    RetimeSettings full, half, tenth;
    full.interpolation = half.interpolation = tenth.interpolation = law;
    half.speed_percent = 50.0;
    tenth.speed_percent = 10.0;
    const auto a = retimeTrajectory(input, kr5Limits(), full);
    const auto b = retimeTrajectory(input, kr5Limits(), half);
    const auto c = retimeTrajectory(input, kr5Limits(), tenth);
    EXPECT_NEAR(b.duration_s, 2.0 * a.duration_s, 1e-12 * a.duration_s);
    EXPECT_NEAR(c.duration_s, 10.0 * a.duration_s, 1e-11 * a.duration_s);
  }
  // Smooth passing is faster than stopping at every waypoint on a densely sampled path.
  const Trajectory dense = test::recordedLikeTrajectory(kr5(), rng, 200);
  RetimeSettings stop;
  stop.interpolation = Interpolation::StopAtWaypoints;
  EXPECT_LT(retimeTrajectory(dense, kr5Limits()).duration_s,
            0.5 * retimeTrajectory(dense, kr5Limits(), stop).duration_s);
}

TEST(Retime, RefusesBadInputAndCanBeCancelled) {
  const Trajectory input = test::pickAndPlace();
  RetimeSettings settings;
  settings.speed_percent = 0.0;
  EXPECT_EQ(retimeTrajectory(input, kr5Limits(), settings).status, RetimeStatus::InvalidInput);
  EXPECT_THAT(test::errorText(validateRetime(input, kr5Limits(), settings)),
              HasSubstr("must be in (0, 100]"));
  settings.speed_percent = 150.0;
  EXPECT_THAT(test::errorText(validateRetime(input, kr5Limits(), settings)),
              HasSubstr("must be in (0, 100]"));
  MotionLimits bad = kr5Limits();
  bad.max_acceleration[2] = -1.0;
  EXPECT_EQ(test::errorText(validateRetime(input, bad, {})),
            "max_acceleration of joint_a3 = -1 must be positive");
  const MotionLimits seven = MotionLimits::fromModel(test::sevenDof().kinematics, MotionSettings{});
  EXPECT_EQ(test::errorText(validateRetime(input, seven, {})),
            "the limits have 7 joints, the trajectory has 6");
  EXPECT_EQ(test::errorText(validateRetime(Trajectory{}, kr5Limits(), {})),
            "the trajectory has no waypoints");

  CancelFlag cancel;
  cancel.cancel();
  EXPECT_EQ(retimeTrajectory(input, kr5Limits(), {}, &cancel).status, RetimeStatus::Cancelled);

  Trajectory single = input;
  single.waypoints.resize(1);
  const RetimeResult one = retimeTrajectory(single, kr5Limits());
  ASSERT_EQ(one.status, RetimeStatus::Ok);
  EXPECT_EQ(one.times, std::vector<double>{0.0});
  EXPECT_EQ(one.duration_s, 0.0);
}

TEST(Retime, DenseSamplingEndsExactlyOnTheLastWaypoint) {
  const Trajectory input = retimed(test::pickAndPlace(), kr5Limits(), {});
  const auto samples = sampleUniformly(input, 0.1);
  EXPECT_EQ(samples.front().t_s, input.waypoints.front().t_s);
  EXPECT_EQ(samples.back().t_s, input.waypoints.back().t_s);
  EXPECT_TRUE(samples.back().q == input.waypoints.back().q);
  EXPECT_EQ(samples.size(), static_cast<std::size_t>(std::ceil(input.duration() / 0.1)) + 1);
}

}  // namespace
}  // namespace hg
