// The example link of docs/add-a-robot-link.md (loopback_link.hpp) on the cyclic core: what the
// core gives every link (limits on every cycle, peaks, stops, refusals, the Fault of a failed
// open(), its own thread), checked against the loopback's ground truth: the drives stand where
// the previous cycle's command put them.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/core/link/link_test_support.hpp"
#include "tests/core/link/loopback_link.hpp"
#include "tests/support/error_text.hpp"
#include "tests/support/robots.hpp"

namespace hg {
namespace {

const KinematicModel& kr5() { return test::kr5().kinematics; }

test::LoopbackLinkSettings stepped() {
  test::LoopbackLinkSettings settings;
  settings.motion.tcp_speed_cap_mps = 0.0;  // let the joints reach their own limits
  settings.start = kr5().clampToLimits(Eigen::VectorXd::Zero(kr5().dof()));
  return settings;
}

TEST(LoopbackLink, MeasuresEachCommandOneCycleLaterWithinTheLimits) {
  const test::LoopbackLinkSettings settings = stepped();
  test::LoopbackLink link(kr5(), settings);
  const MotionLimits limits = MotionLimits::fromModel(kr5(), settings.motion);
  ASSERT_EQ(test::errorText(link.connect()), "");
  EXPECT_EQ(link.status().state, LinkState::Connected);
  std::mt19937 rng(29);
  RobotState state, previous;
  ASSERT_TRUE(link.latestState(previous));
  EXPECT_EQ(previous.position, settings.start);
  for (int t = 0; t < test::caseCount(6); ++t) {
    const JointVector target = test::randomJoints(kr5(), rng);
    ASSERT_TRUE(link.setTarget(target));
    int steps = 0;
    do {
      link.step();
      ASSERT_TRUE(link.latestState(state));
      EXPECT_EQ(state.position, previous.commanded) << "measured = the last cycle's command";
      for (int i = 0; i < 6; ++i) {
        ASSERT_GE(state.commanded[i], limits.lower[i]);
        ASSERT_LE(state.commanded[i], limits.upper[i]);
        ASSERT_LE(std::abs(state.commanded[i] - previous.commanded[i]) / 0.004,
                  limits.max_velocity[i] * (1 + 1e-9))
            << "joint " << i;
      }
      previous = state;
    } while (link.status().moving && ++steps < 10000);
    EXPECT_LT((state.commanded - target).cwiseAbs().maxCoeff(), 1e-9) << "target " << t;
  }
  const LinkStatistics stats = link.statistics();
  ASSERT_EQ(stats.peak_joint_velocity_rad_s.size(), 6);
  for (int i = 0; i < 6; ++i) {
    EXPECT_LE(stats.peak_joint_velocity_rad_s[i], limits.max_velocity[i] * (1 + 1e-9));
    EXPECT_LE(stats.peak_joint_acceleration_rad_s2[i], limits.max_acceleration[i] * (1 + 1e-9));
  }
  EXPECT_GT(stats.peak_velocity_rad_s, 0.0);
  EXPECT_EQ(stats.latency_max_us, 0.0) << "a stepped link times nothing";
}

TEST(LoopbackLink, StopBringsItToRestAndBadTargetsAreRefusedAndCounted) {
  test::LoopbackLink link(kr5(), stepped());
  ASSERT_EQ(test::errorText(link.connect()), "");
  JointVector target = stepped().start;
  target[0] += 1.0;
  ASSERT_TRUE(link.setTarget(target));
  for (int k = 0; k < 100; ++k) link.step();
  ASSERT_TRUE(link.status().moving);
  link.requestStop();
  RobotState state;
  for (int k = 0; k < 2000 && link.status().moving; ++k) link.step();
  link.step();  // the drives reach the last command
  link.step();  // and stand there
  ASSERT_TRUE(link.latestState(state));
  EXPECT_FALSE(link.status().moving);
  EXPECT_LT(state.velocity.cwiseAbs().maxCoeff(), 1e-12) << "at rest";
  EXPECT_LT(state.position[0], target[0] - 0.1) << "stopped short of the target";

  target[1] = NAN;
  EXPECT_FALSE(link.setTarget(target));
  EXPECT_FALSE(link.setTarget(JointVector::Zero(3)));
  EXPECT_EQ(link.statistics().rejected_targets, 2);
}

TEST(LoopbackLink, AStartPoseThatDoesNotFitIsAFaultNamingIt) {
  test::LoopbackLinkSettings settings = stepped();
  settings.start = JointVector::Zero(3);
  test::LoopbackLink link(kr5(), settings);
  std::string error;
  error = test::errorText(link.connect());
  const std::string why =
      "loopback link: the start pose must have 6 joints within the joint limits";
  EXPECT_EQ(error, why);
  EXPECT_EQ(link.status().state, LinkState::Fault);
  EXPECT_EQ(link.status().message, why);
  RobotState state;
  EXPECT_FALSE(link.latestState(state));
  link.disconnect();
  EXPECT_EQ(link.status().state, LinkState::Fault) << "a fault stays until the next connect()";
}

TEST(LoopbackLink, OnItsOwnThreadItReachesTheTarget) {
  test::LoopbackLinkSettings settings = stepped();
  settings.real_time = true;
  test::LoopbackLink link(kr5(), settings);
  ASSERT_EQ(test::errorText(link.connect()), "");
  JointVector target = settings.start;
  target[2] += 0.2;
  ASSERT_TRUE(link.setTarget(target));
  RobotState state;
  EXPECT_TRUE(test::waitFor(
      [&] {
        return link.latestState(state) && (state.position - target).cwiseAbs().maxCoeff() < 1e-9;
      },
      20.0));
  link.disconnect();
  const LinkStatistics stats = link.statistics();
  EXPECT_GT(stats.cycles, 0u);
  EXPECT_GT(stats.latency_max_us, 0.0);
  EXPECT_LE(stats.latency_p50_us, stats.latency_max_us);
  EXPECT_EQ(link.status().state, LinkState::Disconnected);
}

}  // namespace
}  // namespace hg
