// The quintic time law (FORMAT.md §2), its exact peaks, the allocation-free path a link's cycle
// samples, the retime's jerk and TCP limits, the trace check and the KRL velocities — each
// against an independent reference (dense sampling, finite differences, geometry).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "core/trajectory/interpolation.hpp"
#include "core/trajectory/krl_export.hpp"
#include "core/trajectory/retime.hpp"
#include "core/trajectory/timed_path.hpp"
#include "core/trajectory/trace_check.hpp"
#include "tests/core/trajectory/trajectory_fixtures.hpp"
#include "tests/support/error_text.hpp"

namespace hg {
namespace {

const KinematicModel& kr5() { return test::kr5().kinematics; }

TEST(QuinticLaw, ExactPeaksMatchDenseSamplingAndSegmentsStayBetweenTheirWaypoints) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> value(-2.0, 2.0), duration(0.01, 3.0), slope(0.0, 2.0);
  for (int c = 0; c < 2000; ++c) {
    const double q0 = value(rng), q1 = value(rng), h = duration(rng);
    const double secant = (q1 - q0) / h;
    // End slopes within [0, 2] secants, as quinticVelocities() allows.
    const double v0 = slope(rng) * secant, v1 = slope(rng) * secant;
    const SegmentPeaks exact = quinticHermitePeaks(q0, q1, v0, v1, h);
    const QuinticSegment s = quinticSegment(q0, q1, h * v0, h * v1);
    double v = 0, a = 0, j = 0;
    for (int i = 0; i <= 20000; ++i) {
      const double u = i / 20000.0;
      v = std::max(v, std::abs(s.slope(u)) / h);
      a = std::max(a, std::abs(s.curvature(u)) / (h * h));
      j = std::max(j, std::abs(s.third(u)) / (h * h * h));
      ASSERT_GE(s.position(u), std::min(q0, q1) - 1e-12) << c;
      ASSERT_LE(s.position(u), std::max(q0, q1) + 1e-12) << c;
    }
    EXPECT_NEAR(exact.velocity, v, 1e-6 * (1 + v)) << c;
    EXPECT_NEAR(exact.acceleration, a, 1e-6 * (1 + a)) << c;
    EXPECT_NEAR(exact.jerk, j, 1e-9 * (1 + j)) << c;
    EXPECT_NEAR(s.position(1.0), q1, 1e-12);
    EXPECT_NEAR(s.slope(1.0), h * v1, 1e-12);
    EXPECT_NEAR(s.curvature(1.0), 0.0, 1e-12);
  }
}

TEST(QuinticLaw, TimedPathAgreesWithTheInterpolantAndHasContinuousAcceleration) {
  std::mt19937 rng(9);
  Trajectory t = test::randomTrajectory(kr5(), rng, 9);
  t.interpolation = Interpolation::Quintic;
  const TrajectoryInterpolant interpolant(t);
  const TimedPath path(t);
  JointVector q, dq, ddq;
  for (int i = 0; i <= 4000; ++i) {
    const double u = t.waypoints.front().t_s + t.duration() * i / 4000.0;
    path.evaluate(u, q, dq, ddq);
    const TrajectorySample sample = interpolant.at(u);
    EXPECT_LE((Eigen::VectorXd(q) - sample.q).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LE((Eigen::VectorXd(dq) - sample.v).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LE((Eigen::VectorXd(ddq) - sample.a).cwiseAbs().maxCoeff(), 1e-6);
  }
  // At each interior waypoint the acceleration is zero from both sides (C2).
  for (std::size_t k = 1; k + 1 < t.size(); ++k) {
    const double u = t.waypoints[k].t_s;
    path.evaluate(u - 1e-11, q, dq, ddq);
    EXPECT_LE(Eigen::VectorXd(ddq).cwiseAbs().maxCoeff(), 1e-4) << k;
    path.evaluate(u + 1e-11, q, dq, ddq);
    EXPECT_LE(Eigen::VectorXd(ddq).cwiseAbs().maxCoeff(), 1e-4) << k;
  }
  path.evaluate(t.waypoints.back().t_s + 1.0, q, dq, ddq);
  EXPECT_EQ(Eigen::VectorXd(q), t.waypoints.back().q);  // exactly the last waypoint
  t.interpolation = Interpolation::Pchip;
  EXPECT_THAT(test::errorText(validateTimedPath(t)), testing::HasSubstr("retime it first"));
}

TEST(QuinticRetime, JerkAndTheTcpCapHoldOnDenseSamplesAndBindSomewhere) {
  std::mt19937 rng(11);
  const MotionLimits limits = MotionLimits::fromModel(kr5(), MotionSettings{});
  for (const double cap : {0.0, 0.25}) {
    const Trajectory taught = test::randomTrajectory(kr5(), rng, 8, 0.1);
    RetimeSettings settings;
    settings.tcp_speed_cap_mps = cap;
    settings.tcp_model = &kr5();
    const RetimeResult result = retimeTrajectory(taught, limits, settings);
    ASSERT_EQ(result.status, RetimeStatus::Ok) << result.message;
    const Trajectory t = applyTimes(taught, result.times, Interpolation::Quintic);
    const TrajectoryInterpolant motion(t);
    KinematicData data(kr5());
    double v = 0, a = 0, j = 0, tcp = 0;
    for (int i = 0; i <= 40000; ++i) {
      const TrajectorySample s = motion.at(t.waypoints.front().t_s + t.duration() * i / 40000.0);
      v = std::max(v,
                   s.v.cwiseAbs().cwiseQuotient(Eigen::VectorXd(limits.max_velocity)).maxCoeff());
      a = std::max(
          a, s.a.cwiseAbs().cwiseQuotient(Eigen::VectorXd(limits.max_acceleration)).maxCoeff());
      j = std::max(j, s.j.cwiseAbs().cwiseQuotient(Eigen::VectorXd(limits.max_jerk)).maxCoeff());
      forwardKinematics(kr5(), data, s.q);
      computeJacobian(kr5(), data);
      tcp = std::max(tcp, (data.jacobian.topRows<3>() * s.v).norm());
    }
    EXPECT_LE(v, 1.0 + 1e-9);
    EXPECT_LE(a, 0.8 + 1e-9);  // (1 − η) of the limit, η = 0.2 left for time scaling
    EXPECT_LE(j, 0.8 + 1e-9);
    if (cap > 0.0) {
      EXPECT_LE(tcp, cap);
      EXPECT_GE(tcp, 0.95 * cap);  // the cap binds: the retime is not needlessly slow
    } else {
      EXPECT_GE(std::max({v, a / 0.8, j / 0.8}), 0.97);  // some joint limit binds
    }
  }
}

TEST(TraceCheck, MeasuresTheDistanceToThePolylineAndTheFiniteDifferencePeaks) {
  Trajectory t;
  t.metadata.joint_names = kr5().joint_names;
  const Eigen::VectorXd home = kr5().clampToLimits(Eigen::VectorXd::Zero(6));
  Eigen::VectorXd corner = home;
  corner[0] += 0.1;
  Eigen::VectorXd end = corner;
  end[1] += 0.1;
  t.waypoints = {{0.0, home, {}}, {1.0, corner, {}}, {2.0, end, {}}};
  // A trace that cuts the corner by 0.01 rad in both joints (it passes (0.09, 0.01) off home).
  std::vector<Eigen::VectorXd> trace;
  Eigen::VectorXd cut = home;
  cut[0] += 0.09;
  cut[1] += 0.01;
  trace = {home, cut, end};
  const MotionLimits limits = MotionLimits::fromModel(kr5(), MotionSettings{});
  const TraceCheck check = checkTrace(t, trace, 1.0, limits, kr5());
  EXPECT_NEAR(check.waypoint_distance_rad[0], 0.0, 1e-15);
  EXPECT_NEAR(check.waypoint_distance_rad[1], 0.01, 1e-12);
  EXPECT_EQ(check.worst_waypoint, 1);
  EXPECT_EQ(check.end_error_rad, 0.0);
  EXPECT_NEAR(check.velocity_ratio, 0.09 / limits.max_velocity[0], 1e-12);
}

TEST(QuinticRetime, KrlGetsTheRetimedVelocityOfEachSegment) {
  const MotionLimits limits = MotionLimits::fromModel(kr5(), MotionSettings{});
  const Trajectory taught = test::pickAndPlace();
  const Trajectory t =
      applyTimes(taught, retimeTrajectory(taught, limits).times, Interpolation::Quintic);
  MotionSettings full;
  full.velocity_fraction = 1.0;
  const Eigen::VectorXd urdf(MotionLimits::fromModel(kr5(), full).max_velocity);
  const std::vector<double> percents = retimedVelocityPercents(t, urdf);
  ASSERT_EQ(percents.size(), t.size() - 1);
  // The generator's limits are half the URDF speeds: no segment asks the controller for more.
  EXPECT_LE(*std::max_element(percents.begin(), percents.end()), 50.0 + 1e-9);
  EXPECT_GE(*std::max_element(percents.begin(), percents.end()), 20.0);
  KrlSettings settings;
  settings.segment_velocity_percent = percents;
  settings.crlf = false;
  const KrlProgram program = exportKrl(t, settings);
  EXPECT_TRUE(checkKrlProgram(program.files).empty());
  const std::string& src = program.files.front().text;
  std::size_t velocities = 0;
  for (std::size_t at = src.find("BAS(#VEL_PTP,"); at != std::string::npos;
       at = src.find("BAS(#VEL_PTP,", at + 1))
    ++velocities;
  EXPECT_GE(velocities, 3u);  // approach, then the path's own velocities as they change
}

}  // namespace
}  // namespace hg
