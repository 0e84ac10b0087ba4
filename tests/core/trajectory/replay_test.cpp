// Replay through a RobotLink on the stepped simulated KR 5: the slow approach to the first
// waypoint, the confirmation it waits for, playing through the waypoints in order, pause/resume,
// single steps, scrubbing, the speed override and faults.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/link/simulated_link.hpp"
#include "core/trajectory/replay.hpp"
#include "core/trajectory/retime.hpp"
#include "tests/core/trajectory/trajectory_fixtures.hpp"
#include "tests/support/error_text.hpp"

namespace hg {
namespace {

using ::testing::HasSubstr;

const KinematicModel& kr5() { return test::kr5().kinematics; }

/// A stepped simulated KR 5 starting away from the fixture's first waypoint.
struct Rig {
  explicit Rig(double tcp_cap_mps = 0.0) : link(kr5(), linkSettings(tcp_cap_mps)) {
    EXPECT_EQ(test::errorText(link.connect()), "");
  }
  /// tcp_cap_mps 0: the trajectory's own timing decides; 0.25: the link's hand-guiding default.
  static SimulatedLinkSettings linkSettings(double tcp_cap_mps = 0.0) {
    SimulatedLinkSettings settings;
    settings.real_time = false;
    settings.motion.tcp_speed_cap_mps = tcp_cap_mps;
    settings.initial_joints = JointVector::Zero(6);
    settings.initial_joints[1] = -1.2;
    settings.initial_joints[2] = 1.0;
    settings.initial_joints[4] = 0.8;
    return settings;
  }
  double cycle() const { return linkSettings().motion.cycle_s; }
  Eigen::VectorXd measured() const {
    RobotState state;
    link.latestState(state);
    return Eigen::VectorXd(state.position);
  }
  /// Ticks replay and link until `done` or `max_s` of simulated time; returns the time used.
  template <typename Done>
  double run(TrajectoryReplay& replay, Done done, double max_s,
             std::vector<Eigen::VectorXd>* trace = nullptr) {
    const double start = now;
    while (now - start < max_s) {
      replay.update(now);
      link.step();
      now += cycle();
      if (trace) trace->push_back(measured());
      if (done()) break;
    }
    return now - start;
  }
  SimulatedLink link;
  double now = 100.0;
};

/// The fixture retimed (quintic law) to the simulated link's own limits and TCP cap at
/// `percent`.
Trajectory replayable(double percent, double tcp_cap_mps = 0.0) {
  RetimeSettings settings;
  settings.speed_percent = percent;
  settings.tcp_speed_cap_mps = tcp_cap_mps;
  settings.tcp_model = &kr5();
  const MotionLimits limits = MotionLimits::fromModel(kr5(), Rig::linkSettings().motion);
  const Trajectory t = test::pickAndPlace();
  return applyTimes(t, retimeTrajectory(t, limits, settings).times, Interpolation::Quintic);
}

/// Replay settings whose path-time rate bounds fit the link's limits.
ReplaySettings replaySettings(double speed_override = 1.0) {
  ReplaySettings settings;
  settings.speed_override = speed_override;
  settings.path_rates = pathStreamRates(MotionLimits::fromModel(kr5(), Rig::linkSettings().motion),
                                        RetimeSettings{}.transition_margin);
  return settings;
}

double distance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

class ReplayPath : public ::testing::TestWithParam<double> {};

TEST_P(ReplayPath, ApproachesSlowlyWaitsForConfirmationThenReachesTheWaypointsInOrder) {
  const double cap = GetParam();
  Rig rig(cap);
  const Trajectory t = replayable(60.0, cap);
  TrajectoryReplay replay(rig.link, t, replaySettings());
  ASSERT_EQ(replay.state(), ReplayState::Idle);
  ASSERT_TRUE(replay.start(rig.now));
  EXPECT_EQ(replay.state(), ReplayState::MovingToStart);
  EXPECT_FALSE(replay.confirmStart());  // not there yet

  std::vector<Eigen::VectorXd> approach;
  rig.run(
      replay, [&] { return replay.state() == ReplayState::AwaitingConfirmation; }, 30.0, &approach);
  ASSERT_EQ(replay.state(), ReplayState::AwaitingConfirmation);
  EXPECT_LE(distance(rig.measured(), t.waypoints[0].q), 1e-3);
  // The approach ran at the reduced velocity scale (0.2 of the link's limits).
  const MotionLimits limits = MotionLimits::fromModel(kr5(), Rig::linkSettings().motion);
  for (std::size_t i = 1; i < approach.size(); ++i)
    for (int j = 0; j < 6; ++j)
      ASSERT_LE(std::abs(approach[i][j] - approach[i - 1][j]) / rig.cycle(),
                0.2 * limits.max_velocity[j] * 1.1 + 1e-6);

  // It waits: nothing moves until the confirmation.
  rig.run(
      replay, [] { return false; }, 1.0);
  EXPECT_EQ(replay.state(), ReplayState::AwaitingConfirmation);
  EXPECT_LE(distance(rig.measured(), t.waypoints[0].q), 1e-3);
  EXPECT_FALSE(replay.pause());

  ASSERT_TRUE(replay.confirmStart());
  std::vector<Eigen::VectorXd> trace;
  const double played = rig.run(
      replay, [&] { return replay.state() == ReplayState::Finished; }, 60.0, &trace);
  ASSERT_EQ(replay.state(), ReplayState::Finished);
  EXPECT_GE(played, t.duration());
  EXPECT_LE(played, t.duration() + 1.0);  // on time: the retime planned the cap in

  EXPECT_LE(distance(rig.measured(), t.waypoints.back().q), 1e-3);
  // Every waypoint is passed, in order, by the measured joints: the closest approach to
  // waypoint k comes after that to waypoint k − 1 and lies within 0.025 rad (the simulated
  // arm's 6 Hz response lags the exact setpoints; replay_property_test checks those).
  std::size_t from = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    double best = INFINITY;
    std::size_t at = from;
    for (std::size_t i = from; i < trace.size(); ++i) {
      const double d = distance(trace[i], t.waypoints[k].q);
      if (d < best) {
        best = d;
        at = i;
      }
      if (best < 0.025 && d > 0.1) break;  // left the neighbourhood: the next waypoint's turn
    }
    EXPECT_LT(best, 0.025) << "waypoint " << k;
    EXPECT_GE(at, from) << "waypoint " << k;
    from = at;
  }
  EXPECT_EQ(replay.currentWaypoint(), static_cast<int>(t.size()) - 1);
}

INSTANTIATE_TEST_SUITE_P(TcpCap, ReplayPath, ::testing::Values(0.0, 0.25));

TEST(Replay, PauseHoldsAndResumeFinishes) {
  Rig rig;
  const Trajectory t = replayable(100.0);
  TrajectoryReplay replay(rig.link, t, replaySettings());
  replay.start(rig.now);
  rig.run(
      replay, [&] { return replay.state() == ReplayState::AwaitingConfirmation; }, 30.0);
  replay.confirmStart();
  rig.run(
      replay, [] { return false; }, 0.4 * t.duration());
  const double paused_at = replay.trajectoryTime();
  ASSERT_TRUE(replay.pause());
  // It brakes along the path: the path time still advances a little, then freezes.
  rig.run(
      replay, [] { return false; }, 3.0);
  const double frozen = replay.trajectoryTime();
  EXPECT_GT(frozen, paused_at);
  EXPECT_FALSE(replay.streaming());  // at rest: handed back to the generator
  rig.run(
      replay, [] { return false; }, 1.0);
  EXPECT_EQ(replay.state(), ReplayState::Paused);
  EXPECT_EQ(replay.trajectoryTime(), frozen);
  EXPECT_FALSE(rig.link.status().moving);
  const TrajectoryInterpolant motion(t);
  EXPECT_LE(distance(rig.measured(), motion.positionAt(frozen)), 1e-3);
  ASSERT_TRUE(replay.resume());
  rig.run(
      replay, [&] { return replay.state() == ReplayState::Finished; }, 30.0);
  EXPECT_EQ(replay.state(), ReplayState::Finished);
}

TEST(Replay, SingleStepsAndScrubbingReachTheirPoints) {
  Rig rig;
  const Trajectory t = replayable(100.0);
  TrajectoryReplay replay(rig.link, t, replaySettings());
  replay.start(rig.now);
  rig.run(
      replay, [&] { return replay.state() == ReplayState::AwaitingConfirmation; }, 30.0);
  ASSERT_TRUE(replay.confirmStart(/*paused=*/true));
  EXPECT_EQ(replay.state(), ReplayState::Paused);
  EXPECT_FALSE(replay.step(-1));  // already at the first waypoint
  for (std::size_t k = 1; k < t.size(); ++k) {
    ASSERT_TRUE(replay.step(+1)) << k;
    rig.run(
        replay, [&] { return replay.state() == ReplayState::Paused; }, 20.0);
    ASSERT_EQ(replay.state(), ReplayState::Paused) << k;
    EXPECT_LE(distance(rig.measured(), t.waypoints[k].q), 1e-3) << k;
    EXPECT_EQ(replay.currentWaypoint(), static_cast<int>(k));
  }
  EXPECT_FALSE(replay.step(+1));
  ASSERT_TRUE(replay.step(-1));
  rig.run(
      replay, [&] { return replay.state() == ReplayState::Paused; }, 20.0);
  EXPECT_LE(distance(rig.measured(), t.waypoints[t.size() - 2].q), 1e-3);

  const double middle = 0.5 * (t.waypoints.front().t_s + t.waypoints.back().t_s);
  ASSERT_TRUE(replay.scrub(middle));
  rig.run(
      replay, [&] { return replay.state() == ReplayState::Paused; }, 20.0);
  EXPECT_LE(distance(rig.measured(), TrajectoryInterpolant(t).positionAt(middle)), 1e-3);
  EXPECT_EQ(replay.trajectoryTime(), middle);
  ASSERT_TRUE(replay.resume());
  rig.run(
      replay, [&] { return replay.state() == ReplayState::Finished; }, 30.0);
  EXPECT_EQ(replay.state(), ReplayState::Finished);
}

TEST(Replay, SpeedOverrideScalesTimeAlongThePath) {
  Rig rig;
  const Trajectory t = replayable(100.0);
  TrajectoryReplay replay(rig.link, t, replaySettings(0.5));
  replay.start(rig.now);
  rig.run(
      replay, [&] { return replay.state() == ReplayState::AwaitingConfirmation; }, 30.0);
  replay.confirmStart();
  const double played = rig.run(
      replay, [&] { return replay.state() == ReplayState::Finished; }, 60.0);
  EXPECT_GE(played, 2.0 * t.duration());
  EXPECT_LE(played, 2.0 * t.duration() + 2.0);
  EXPECT_FALSE(replay.setSpeedOverride(0.0));
  EXPECT_FALSE(replay.setSpeedOverride(1.5));
  EXPECT_TRUE(replay.setSpeedOverride(0.25));
  EXPECT_EQ(replay.speedOverride(), 0.25);
}

TEST(Replay, FaultsWhenTheLinkCannotFollow) {
  SimulatedLink idle(kr5(), Rig::linkSettings());  // never connected
  TrajectoryReplay replay(idle, test::pickAndPlace());
  EXPECT_FALSE(replay.start(0.0));
  EXPECT_EQ(replay.state(), ReplayState::Fault);
  EXPECT_EQ(replay.message(), "the robot link is not connected");

  Rig rig;
  Trajectory outside = test::pickAndPlace();
  outside.waypoints[0].q[1] = 2.0;  // A2 beyond +65°: the link refuses it
  TrajectoryReplay refused(rig.link, outside);
  EXPECT_FALSE(refused.start(rig.now));
  EXPECT_EQ(refused.state(), ReplayState::Fault);
  EXPECT_THAT(refused.message(), HasSubstr("refused the target"));

  TrajectoryReplay dropped(rig.link, test::pickAndPlace());
  dropped.start(rig.now);
  rig.link.disconnect();
  EXPECT_EQ(dropped.update(rig.now + 0.004), ReplayState::Fault);
  EXPECT_THAT(dropped.message(), HasSubstr("dropped out"));
  EXPECT_STREQ(replayStateName(dropped.state()), "fault");
}

}  // namespace
}  // namespace hg
