// Property test of issue 18 "Replay reproduces the taught path": random taught trajectories
// (random waypoints within the limits, near the KR 5's singularities, long and short segments)
// retimed with the TCP cap and replayed on the stepped simulated KR 5 at speed overrides of
// 10–100 %, with pauses and override changes. Checked on the setpoints the link commanded,
// against the taught waypoints and the limits (ground truth, not the code's own output).
// HG_TEST_CASES raises the number of cases.
#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "core/link/simulated_link.hpp"
#include "core/trajectory/path_stream.hpp"
#include "core/trajectory/replay.hpp"
#include "core/trajectory/retime.hpp"
#include "core/trajectory/trace_check.hpp"
#include "tests/core/trajectory/stepped_rsi_link.hpp"
#include "tests/core/trajectory/trajectory_fixtures.hpp"
#include "tests/support/error_text.hpp"

namespace hg {
namespace {

constexpr double kCap = 0.25;  // m/s, the links' default
constexpr double kCycle = 0.004;

const KinematicModel& kr5() { return test::kr5().kinematics; }

MotionSettings linkMotion(double cap_mps = kCap) {
  MotionSettings motion;
  motion.tcp_speed_cap_mps = cap_mps;
  return motion;
}

/// A taught trajectory of one of four kinds: random waypoints anywhere within the limits; near
/// the wrist singularity (A5 ≈ 0) and the stretched elbow (A3 ≈ its straight-arm value); long
/// jumps mixed with tiny steps (1e-4 … 1e-2 rad); one joint resting on its limit.
Trajectory taughtTrajectory(std::mt19937& rng, int kind) {
  const KinematicModel& model = kr5();
  std::uniform_int_distribution<int> count(2, 15);
  Trajectory t = test::randomTrajectory(model, rng, count(rng), 0.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0), tiny(1e-4, 1e-2), sign(-1.0, 1.0);
  for (std::size_t k = 0; k < t.size(); ++k) {
    Eigen::VectorXd& q = t.waypoints[k].q;
    t.waypoints[k].measured.resize(0);
    if (kind == 1) {
      q[4] = 0.02 * sign(rng);                                // A5 ≈ 0: wrist singular
      if (unit(rng) < 0.5) q[2] = 1.5708 + 0.02 * sign(rng);  // elbow near stretched (home A3)
    } else if (kind == 2 && k > 0 && unit(rng) < 0.5) {
      q = t.waypoints[k - 1].q;
      for (Eigen::Index j = 0; j < q.size(); ++j) q[j] += tiny(rng) * (sign(rng) < 0 ? -1 : 1);
    } else if (kind == 3 && unit(rng) < 0.4) {
      q[1] = model.lower[1];  // A2 on its limit
    }
    q = model.clampToLimits(q);
  }
  return t;
}

struct Replayed {
  std::vector<Eigen::VectorXd> setpoints;  ///< commanded, one per cycle while streaming
  ReplayState state = ReplayState::Idle;
  std::string message;
};

/// Replays on the stepped simulated KR 5 (starting on the first waypoint, TCP cap `cap_mps`)
/// at `speed`, with a pause and an override change when `disturb`.
Replayed replay(const Trajectory& trajectory, double speed, bool disturb, std::mt19937& rng,
                double cap_mps = kCap) {
  SimulatedLinkSettings link_settings;
  link_settings.real_time = false;
  link_settings.motion = linkMotion(cap_mps);
  link_settings.initial_joints = trajectory.waypoints.front().q;
  SimulatedLink link(kr5(), link_settings);
  EXPECT_EQ(test::errorText(link.connect()), "");
  ReplaySettings settings;
  settings.speed_override = speed;
  settings.path_rates = pathStreamRates(MotionLimits::fromModel(kr5(), link_settings.motion),
                                        RetimeSettings{}.transition_margin);
  TrajectoryReplay player(link, trajectory, settings);
  Replayed out;
  double now = 0.0;
  EXPECT_TRUE(player.start(now));
  const double planned = trajectory.duration() / speed;
  std::uniform_real_distribution<double> when(0.05, 0.9), other(0.1, 1.0);
  const double pause_at = when(rng) * planned, change_at = when(rng) * planned;
  const double new_speed = other(rng);
  bool paused = false, changed = false;
  double paused_since = 0.0, play_start = -1.0;
  for (long cycle = 0; cycle < 2'000'000; ++cycle) {
    const ReplayState state = player.update(now);
    if (state == ReplayState::AwaitingConfirmation) {
      player.confirmStart();  // false (and Fault) when the path cannot be streamed
      play_start = now;
    }
    if (state == ReplayState::Finished || state == ReplayState::Fault) break;
    if (disturb && play_start >= 0.0) {
      const double played = now - play_start;
      if (!changed && played > change_at) changed = player.setSpeedOverride(new_speed);
      if (!paused && played > pause_at && player.pause()) {
        paused = true;
        paused_since = now;
      }
      if (paused && player.state() == ReplayState::Paused && now - paused_since > 2.0)
        player.resume();
    }
    link.step();
    now += kCycle;
    RobotState robot;
    if (player.streaming() && link.latestState(robot))
      out.setpoints.push_back(Eigen::VectorXd(robot.commanded));
  }
  RobotState robot;
  link.latestState(robot);
  out.setpoints.push_back(Eigen::VectorXd(robot.commanded));
  out.state = player.state();
  out.message = player.message();
  return out;
}

TEST(ReplayProperty, RandomTaughtPathsPassEveryWaypointWithinEveryLimitAtAnyOverride) {
  const int cases = test::caseCount(24);
  std::mt19937 rng(18);
  const MotionLimits limits = MotionLimits::fromModel(kr5(), linkMotion());
  std::uniform_real_distribution<double> speed(0.1, 1.0);
  double worst_acceleration = 0.0;
  double worst_distance = 0.0, worst_tcp = 0.0, worst_jerk = 0.0;
  for (int c = 0; c < cases; ++c) {
    const Trajectory taught = taughtTrajectory(rng, c % 4);
    // Every fifth case without the cap, so that the joint limits bind (at 0.25 m/s the cap
    // sets the pace of almost every KR 5 segment).
    const double cap = c % 5 == 4 ? 0.0 : kCap;
    RetimeSettings retime;
    retime.tcp_speed_cap_mps = cap;
    retime.tcp_model = &kr5();
    const RetimeResult timing = retimeTrajectory(taught, limits, retime);
    ASSERT_EQ(timing.status, RetimeStatus::Ok) << timing.message;
    const Trajectory retimed = applyTimes(taught, timing.times, Interpolation::Quintic);
    const double override = c % 3 == 0 ? 0.1 : c % 3 == 1 ? 1.0 : speed(rng);
    const Replayed run = replay(retimed, override, c % 2 == 1, rng, cap);
    ASSERT_EQ(run.state, ReplayState::Finished)
        << "case " << c << " (kind " << c % 4 << ", speed " << override << "): " << run.message;
    const TraceCheck check = checkTrace(taught, run.setpoints, kCycle, limits, kr5());
    EXPECT_LE(check.worst_waypoint_distance_rad, 1e-4)
        << "case " << c << ": waypoint " << check.worst_waypoint;
    EXPECT_EQ(check.end_error_rad, 0.0) << "case " << c;  // exactly the last waypoint
    EXPECT_TRUE(check.within_position_limits) << "case " << c;
    EXPECT_LE(check.velocity_ratio, 1.0 + 1e-9) << "case " << c;
    EXPECT_LE(check.acceleration_ratio, 1.0 + 1e-6) << "case " << c;
    EXPECT_LE(check.jerk_ratio, 1.0 + 1e-3) << "case " << c;
    if (cap > 0.0) {
      EXPECT_LE(check.peak_tcp_speed_mps, cap) << "case " << c;
      worst_tcp = std::max(worst_tcp, check.peak_tcp_speed_mps);
    }
    worst_distance = std::max(worst_distance, check.worst_waypoint_distance_rad);
    worst_jerk = std::max(worst_jerk, check.jerk_ratio);
    worst_acceleration = std::max(worst_acceleration, check.acceleration_ratio);
  }
  const auto text = [](double value) {
    std::ostringstream out;
    out << value;
    return out.str();
  };
  RecordProperty("worst_waypoint_distance_rad", text(worst_distance));
  RecordProperty("peak_tcp_speed_mps", text(worst_tcp));
  RecordProperty("worst_jerk_ratio", text(worst_jerk));
  RecordProperty("worst_acceleration_ratio", text(worst_acceleration));
}

TEST(ReplayProperty, ATrajectoryTooFastForTheCapIsRefusedAndReportedNotReshaped) {
  // Retimed without the cap, the same path is too fast for a link that caps the TCP at
  // 0.25 m/s: the safety filter refuses it, the robot brakes and the replay says why.
  std::mt19937 rng(7);
  const MotionLimits limits = MotionLimits::fromModel(kr5(), linkMotion());
  const Trajectory taught = test::pickAndPlace();
  const RetimeResult timing = retimeTrajectory(taught, limits, RetimeSettings{});
  ASSERT_EQ(timing.status, RetimeStatus::Ok) << timing.message;
  const Replayed run =
      replay(applyTimes(taught, timing.times, Interpolation::Quintic), 1.0, false, rng);
  EXPECT_EQ(run.state, ReplayState::Fault);
  EXPECT_NE(run.message.find("safety filter refused the path"), std::string::npos) << run.message;
  EXPECT_NE(run.message.find("tcp_too_fast"), std::string::npos) << run.message;
}

TEST(ReplayProperty, APchipTrajectoryIsRefusedBeforeAnythingMoves) {
  std::mt19937 rng(3);
  Trajectory pchip = test::pickAndPlace();
  pchip.interpolation = Interpolation::Pchip;
  const Replayed run = replay(pchip, 1.0, false, rng);
  EXPECT_EQ(run.state, ReplayState::Fault);
  EXPECT_NE(run.message.find("retime it first"), std::string::npos) << run.message;
  EXPECT_EQ(run.setpoints.size(), 1u);  // only the final state: nothing was streamed
}

/// Replays `trajectory` over the RSI answer path (stepped, no sockets) from the KR 5 home at
/// `speed`; returns the controller's setpoint trace while playing.
Replayed replayOverRsi(const Trajectory& trajectory, double speed, double cap_mps) {
  RsiLinkSettings rsi_settings;
  rsi_settings.motion = linkMotion(cap_mps);
  test::SteppedRsiLink link(kr5(), rsi_settings, test::homeDeg());
  EXPECT_EQ(test::errorText(link.connect()), "");
  ReplaySettings settings;
  settings.speed_override = speed;
  settings.path_rates = pathStreamRates(MotionLimits::fromModel(kr5(), rsi_settings.motion),
                                        RetimeSettings{}.transition_margin);
  TrajectoryReplay player(link, trajectory, settings);
  EXPECT_TRUE(player.start(0.0));
  Replayed out;
  for (long cycle = 0; cycle < 2'000'000; ++cycle) {
    const ReplayState state = player.update(0.0);
    if (state == ReplayState::AwaitingConfirmation) {
      player.confirmStart();
      link.clearTrace();  // from here on: the path
    }
    if (state == ReplayState::Finished || state == ReplayState::Fault) break;
    link.step();
  }
  out.setpoints = link.trace();
  out.state = player.state();
  out.message = player.message() + " [path time " + std::to_string(player.trajectoryTime()) +
                " of " + std::to_string(trajectory.waypoints.back().t_s) +
                (player.streaming() ? ", streaming]" : "]");
  return out;
}

TEST(ReplayProperty, OverTheRsiAnswerPathEveryTaughtWaypointIsPassedWithinAHundredthOfADegree) {
  // The issue's setup in process: 15 and 40 taught waypoints around the home pose (near the
  // wrist singularity, with 2 mrad steps), retimed with the 0.25 m/s cap, replayed at 10-100 %
  // through RsiSession and a controller that applies the AKs in absolute mode.
  const MotionLimits limits = MotionLimits::fromModel(kr5(), linkMotion());
  double worst = 0.0, worst_tcp = 0.0, worst_jerk = 0.0;
  for (const char* file : {"taught_15.csv", "taught_40.csv"}) {
    Trajectory taught = loadTrajectoryCsv(test::dataDir() / "trajectory" / file);
    RetimeSettings retime;
    retime.tcp_speed_cap_mps = kCap;
    retime.tcp_model = &kr5();
    const RetimeResult timing = retimeTrajectory(taught, limits, retime);
    ASSERT_EQ(timing.status, RetimeStatus::Ok) << timing.message;
    const Trajectory retimed = applyTimes(taught, timing.times, Interpolation::Quintic);
    for (const double speed : {1.0, 0.3, 0.1}) {
      SCOPED_TRACE(std::string(file) + " at " + std::to_string(speed));
      const Replayed run = replayOverRsi(retimed, speed, kCap);
      ASSERT_EQ(run.state, ReplayState::Finished) << run.message;
      const TraceCheck check = checkTrace(taught, run.setpoints, kCycle, limits, kr5());
      EXPECT_LE(check.worst_waypoint_distance_rad, 0.01 / test::kDegPerRad);
      EXPECT_LE(check.end_error_rad, 1e-6 / test::kDegPerRad);  // the AK resolution
      EXPECT_TRUE(check.within_position_limits);
      EXPECT_LE(check.velocity_ratio, 1.0 + 1e-5);
      EXPECT_LE(check.acceleration_ratio, 1.0 + 1e-3);
      EXPECT_LE(check.jerk_ratio, 1.05);  // 1e-6° steps in a third difference over 4 ms
      EXPECT_LE(check.peak_tcp_speed_mps, kCap);
      worst = std::max(worst, check.worst_waypoint_distance_rad);
      worst_tcp = std::max(worst_tcp, check.peak_tcp_speed_mps);
      worst_jerk = std::max(worst_jerk, check.jerk_ratio);
      std::ostringstream run_figures;  // README's table
      run_figures << "worst_waypoint_deg=" << check.worst_waypoint_distance_rad * test::kDegPerRad
                  << " end_error_deg=" << check.end_error_rad * test::kDegPerRad
                  << " peak_tcp_mps=" << check.peak_tcp_speed_mps
                  << " velocity_ratio=" << check.velocity_ratio
                  << " acceleration_ratio=" << check.acceleration_ratio
                  << " jerk_ratio=" << check.jerk_ratio
                  << " play_s=" << static_cast<double>(run.setpoints.size()) * kCycle;
      RecordProperty(std::string(file) + "@" + std::to_string(static_cast<int>(speed * 100)),
                     run_figures.str());
    }
  }
  std::ostringstream text;
  text << worst * test::kDegPerRad;
  RecordProperty("worst_waypoint_distance_deg", text.str());
  RecordProperty("peak_tcp_speed_mps", std::to_string(worst_tcp));
  RecordProperty("worst_jerk_ratio", std::to_string(worst_jerk));
}

}  // namespace
}  // namespace hg
