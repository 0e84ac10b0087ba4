// SimulatedLink (the reference RobotLink) and its joint response: the discretisation against the
// closed-form second-order response, lag and convergence, limits on every cycle, stops, command
// ordering, rejected targets, status, and the real-time thread's clock.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>
#include <thread>

#include "core/common/error.hpp"
#include "core/link/second_order_response.hpp"
#include "core/link/simulated_link.hpp"
#include "tests/core/link/link_test_support.hpp"
#include "tests/support/error_text.hpp"
#include "tests/support/robots.hpp"

namespace hg {
namespace {

const KinematicModel& kr5() { return test::kr5().kinematics; }

SimulatedLinkSettings stepped() {
  SimulatedLinkSettings settings;
  settings.real_time = false;
  return settings;
}

/// Closed-form response of x'' = ωn²(u − x) − 2ζωn x' at rest at 0 to a unit ramp u = t
/// (ζ < 1): r(t) = t − 2ζ/ωn + e^(−ζωn t)·((2ζ/ωn)·cos ωd t + ((2ζ² − 1)/ωd)·sin ωd t).
double rampResponse(double t, double wn, double zeta) {
  if (t <= 0.0) return 0.0;
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  return t - 2.0 * zeta / wn +
         std::exp(-zeta * wn * t) * (2.0 * zeta / wn * std::cos(wd * t) +
                                     (2.0 * zeta * zeta - 1.0) / wd * std::sin(wd * t));
}

TEST(SecondOrderResponse, MatchesTheClosedFormResponse) {
  const double f = 6.0, zeta = 0.8, cycle = 0.004, wn = 2 * M_PI * f;
  SecondOrderResponse response(f, zeta, cycle);
  response.reset(JointVector::Zero(1));
  // Setpoint 0 → 1 over the first cycle (first-order hold), then held: the input is the
  // difference of two ramps, so x(t) = (r(t) − r(t − T)) / T.
  double worst = 0.0;
  for (int k = 1; k <= 500; ++k) {
    response.step(JointVector::Ones(1));
    const double t = k * cycle;
    const double exact = (rampResponse(t, wn, zeta) - rampResponse(t - cycle, wn, zeta)) / cycle;
    worst = std::max(worst, std::abs(response.position()[0] - exact));
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_NEAR(response.position()[0], 1.0, 1e-9) << "settles on the setpoint";
  // Overshoot of the step response: e^(−πζ/√(1−ζ²)).
  const double overshoot = std::exp(-M_PI * zeta / std::sqrt(1 - zeta * zeta));
  EXPECT_NEAR(response.speedGain(), (1 + overshoot) / (1 - overshoot), 1e-15);
}

TEST(SecondOrderResponse, RejectsUnusableParameters) {
  try {
    SecondOrderResponse response(0.0, 0.8, 0.004);
    FAIL();
  } catch (const LoadError& e) {
    EXPECT_STREQ(e.what(),
                 "<input>: simulated joint response: natural_frequency_hz = 0.000000 must be "
                 "positive and finite");
  }
  EXPECT_THROW(SecondOrderResponse(6.0, -1.0, 0.004), LoadError);
  EXPECT_THROW(SecondOrderResponse(6.0, 0.8, NAN), LoadError);
}

TEST(SimulatedLink, ConnectsAndReportsItsState) {
  SimulatedLink link(kr5(), stepped());
  RobotState state;
  EXPECT_EQ(link.status().state, LinkState::Disconnected);
  EXPECT_FALSE(link.latestState(state));
  link.step();  // not connected: nothing happens
  EXPECT_EQ(link.statistics().cycles, 0u);
  ASSERT_EQ(test::errorText(link.connect()), "");
  EXPECT_EQ(link.status().state, LinkState::Connected);
  ASSERT_TRUE(link.latestState(state));
  EXPECT_TRUE(state.valid);
  EXPECT_EQ(state.position, JointVector::Zero(6)) << "the model's zero is inside the KR 5 limits";
  EXPECT_FALSE(link.status().moving);
  link.step();
  EXPECT_EQ(link.statistics().cycles, 1u);
  ASSERT_TRUE(link.latestState(state));
  EXPECT_DOUBLE_EQ(state.stamp_s, 0.004);
  link.disconnect();
  EXPECT_EQ(link.status().state, LinkState::Disconnected);
}

TEST(SimulatedLink, MeasuredStateLagsAndConvergesOnTheTarget) {
  SimulatedLinkSettings settings = stepped();
  settings.initial_joints = (JointVector(6) << 0.0, -1.2, 1.3, 0.0, 1.0, 0.0).finished();
  SimulatedLink link(kr5(), settings);
  ASSERT_EQ(test::errorText(link.connect()), "");
  const JointVector target = (JointVector(6) << 0.4, -0.9, 1.0, 0.6, 0.7, -0.8).finished();
  ASSERT_TRUE(link.setTarget(target));
  RobotState state;
  int lagging = 0, moving_cycles = 0, cycles = 0;
  MotionStatus status = MotionStatus::Moving;
  for (; cycles < 10000 && status != MotionStatus::Reached; ++cycles) {
    status = link.step();
    ASSERT_TRUE(link.latestState(state));
    if (status != MotionStatus::Moving) continue;
    ++moving_cycles;
    EXPECT_TRUE(link.status().moving);
    // Behind the setpoint, on the way from the start: |target − measured| > |target − command|.
    if ((target - state.position).norm() > (target - state.commanded).norm()) ++lagging;
  }
  ASSERT_EQ(status, MotionStatus::Reached);
  EXPECT_GT(moving_cycles, 50);
  EXPECT_GT(lagging, 0.9 * moving_cycles) << "the arm trails its setpoints";
  EXPECT_FALSE(link.status().moving);
  EXPECT_GT((target - state.position).norm(), 1e-6) << "still settling when the generator ends";
  for (int k = 0; k < 500; ++k) link.step();  // 2 s to settle
  ASSERT_TRUE(link.latestState(state));
  EXPECT_LT((target - state.position).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT(state.velocity.cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_EQ(state.commanded, target);
}

TEST(SimulatedLink, NeverExceedsPositionOrVelocityLimits) {
  SimulatedLinkSettings settings = stepped();
  settings.motion.tcp_speed_cap_mps = 0.0;  // let the joints reach their own limits
  SimulatedLink link(kr5(), settings);
  const MotionLimits limits = MotionLimits::fromModel(kr5(), settings.motion);
  SecondOrderResponse reference(6.0, 0.8, 0.004);
  const double gain = reference.speedGain();
  ASSERT_EQ(test::errorText(link.connect()), "");
  std::mt19937 rng(5);
  RobotState state, previous;
  ASSERT_TRUE(link.latestState(previous));
  const int targets = test::caseCount(25);
  double worst_commanded = 0.0, worst_measured = 0.0;
  for (int t = 0; t < targets; ++t) {
    // Random targets, a third of them on the joint limits themselves.
    JointVector target = test::randomJoints(kr5(), rng);
    if (t % 3 == 0)
      for (int i = 0; i < 6; ++i) target[i] = (rng() & 1) ? limits.upper[i] : limits.lower[i];
    ASSERT_TRUE(link.setTarget(target));
    const int hold = std::uniform_int_distribution<int>(10, 600)(rng);
    for (int k = 0; k < hold; ++k) {
      link.step();
      ASSERT_TRUE(link.latestState(state));
      for (int i = 0; i < 6; ++i) {
        const double vmax = limits.max_velocity[i];
        ASSERT_GE(state.commanded[i], limits.lower[i]);
        ASSERT_LE(state.commanded[i], limits.upper[i]);
        ASSERT_GE(state.position[i], limits.lower[i]);
        ASSERT_LE(state.position[i], limits.upper[i]);
        const double commanded_speed = std::abs(state.commanded[i] - previous.commanded[i]) / 0.004;
        ASSERT_LE(commanded_speed, vmax * (1 + 1e-9)) << "joint " << i;
        ASSERT_LE(std::abs(state.velocity[i]), vmax * gain * (1 + 1e-9)) << "joint " << i;
        worst_commanded = std::max(worst_commanded, commanded_speed / vmax);
        worst_measured = std::max(worst_measured, std::abs(state.velocity[i]) / vmax);
      }
      previous = state;
    }
  }
  EXPECT_GT(worst_commanded, 0.9) << "the test should reach the velocity limits";
  RecordProperty("worst_measured_speed_ratio", std::to_string(worst_measured));
}

TEST(SimulatedLink, RequestStopBringsItToRest) {
  SimulatedLink link(kr5(), stepped());
  ASSERT_EQ(test::errorText(link.connect()), "");
  const JointVector target = JointVector::Constant(6, 0.8);
  ASSERT_TRUE(link.setTarget(target));
  for (int k = 0; k < 150; ++k) link.step();
  ASSERT_TRUE(link.status().moving);
  link.requestStop();
  MotionStatus status = MotionStatus::Moving;
  int cycles = 0;
  while (status != MotionStatus::Stopped && cycles++ < 2000) status = link.step();
  ASSERT_EQ(status, MotionStatus::Stopped);
  RobotState state;
  ASSERT_TRUE(link.latestState(state));
  const JointVector held = state.commanded;
  EXPECT_GT((target - held).norm(), 0.1) << "stopped short of the target";
  for (int k = 0; k < 500; ++k) EXPECT_EQ(link.step(), MotionStatus::Stopped);
  ASSERT_TRUE(link.latestState(state));
  EXPECT_EQ(state.commanded, held);
  EXPECT_LT(state.velocity.cwiseAbs().maxCoeff(), 1e-5) << "at rest";
  EXPECT_LT((state.position - held).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_FALSE(link.status().moving);
  // The next target resumes.
  ASSERT_TRUE(link.setTarget(target));
  EXPECT_EQ(link.step(), MotionStatus::Moving);
}

TEST(SimulatedLink, CommandsLandInTheOrderTheyWerePosted) {
  SimulatedLink link(kr5(), stepped());
  ASSERT_EQ(test::errorText(link.connect()), "");
  ASSERT_TRUE(link.setTarget(JointVector::Constant(6, 0.5)));
  link.requestStop();  // after the target: wins
  link.step();
  EXPECT_NE(link.step(), MotionStatus::Moving);
  link.requestStop();
  ASSERT_TRUE(link.setTarget(JointVector::Constant(6, 0.5)));  // after the stop: resumes
  EXPECT_EQ(link.step(), MotionStatus::Moving);
}

TEST(SimulatedLink, RejectsBadTargetsAndCountsThem) {
  SimulatedLink link(kr5(), stepped());
  EXPECT_FALSE(link.setTarget(JointVector::Zero(5)));
  JointVector nan = JointVector::Zero(6);
  nan[2] = NAN;
  EXPECT_FALSE(link.setTarget(nan));
  JointVector outside = JointVector::Zero(6);
  outside[2] = 3.0;  // A3 upper limit 158°
  EXPECT_FALSE(link.setTarget(outside));
  EXPECT_TRUE(link.setTarget(JointVector::Zero(6)));
  EXPECT_EQ(link.statistics().rejected_targets, 3u);
}

TEST(SimulatedLink, RejectsBadInitialJoints) {
  SimulatedLinkSettings settings = stepped();
  settings.initial_joints = JointVector::Zero(4);
  try {
    SimulatedLink link(kr5(), settings);
    FAIL();
  } catch (const LoadError& e) {
    EXPECT_STREQ(e.what(),
                 "<input>: simulated link: initial_joints has 4 values, the robot has 6 joints");
  }
}

TEST(SimulatedLink, RealTimeModeKeepsTheClockAndMoves) {
  SimulatedLinkSettings settings;  // real time, 4 ms
  settings.motion.tcp_speed_cap_mps = 0.0;
  SimulatedLink link(kr5(), settings);
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(test::errorText(link.connect()), "");
  const JointVector target = JointVector::Constant(6, 0.1);
  ASSERT_TRUE(link.setTarget(target));
  RobotState state;
  EXPECT_TRUE(test::waitFor(
      [&] {
        return link.latestState(state) && (state.position - target).cwiseAbs().maxCoeff() < 1e-4;
      },
      5.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const LinkStatistics stats = link.statistics();
  link.disconnect();
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Absolute deadlines: the cycle count follows the wall clock (catch-up after a late wake-up).
  EXPECT_NEAR(static_cast<double>(stats.cycles), elapsed / 0.004, 0.05 * elapsed / 0.004 + 5);
  EXPECT_GT(stats.latency_max_us, 0.0);
  EXPECT_LE(stats.latency_p50_us, stats.latency_p99_us);
  EXPECT_LE(stats.latency_p99_us, stats.latency_max_us);
  EXPECT_LT(stats.late_answers, stats.cycles / 4 + 1) << "late cycles (only loosely bounded)";
  EXPECT_EQ(link.status().state, LinkState::Disconnected);
}

}  // namespace
}  // namespace hg
