// Operator protection during a trajectory replay (core/trajectory/path_stream.hpp, "The
// operator"), on the stepped simulated KR 5 and a stepped clock, against brute-force distances
// from the head sphere to the posed collision meshes: a replay that swings link_3 through the
// head slows along its path from 1.0 m, stops 0.5 m short, goes on where it stopped once the
// head moves away and reaches its last waypoint; every joint keeps its own velocity and
// acceleration limits on every cycle (finite differences of the commanded setpoints). A world
// reset (the placement goes stale) stops a replay held for the operator.
#include <regex>

#include "core/trajectory/replay.hpp"
#include "core/trajectory/retime.hpp"
#include "tests/core/session/operator_fixture.hpp"

namespace hg {
namespace {

using namespace operator_test;

/// Where nobody is in the way: 3 m behind the robot.
const Eigen::Vector3d kFarAway(-3.0, 0.0, 1.7);

/// One cycle of a replay: the commanded setpoint, the head distance (brute force, every fifth
/// cycle, else NaN) and whether the replay waited for the operator.
struct Sample {
  Eigen::VectorXd q;
  double head_m = NAN;
  bool waiting = false;
};

class OperatorReplay : public OperatorProtection {
 protected:
  /// The reaching arm swung by A1 from −60° to +60° through waypoints 30° apart, retimed (the
  /// quintic law, which streams exactly) for the session's limits and the 1 m/s TCP cap.
  Trajectory swing() const {
    Trajectory t;
    t.metadata.name = "swing";
    t.metadata.robot = session->robot().kinematics().robot_name;
    t.metadata.joint_names = session->robot().kinematics().joint_names;
    for (int k = 0; k <= 4; ++k) {
      Waypoint w;
      w.t_s = k;
      w.q = reachingOut((-60 + 30 * k) * kDeg);
      t.waypoints.push_back(w);
    }
    RetimeSettings settings;
    settings.tcp_speed_cap_mps = 1.0;
    settings.tcp_model = &session->robot().kinematics();
    const RetimeResult timing = retimeTrajectory(t, limits(), settings);
    EXPECT_EQ(timing.status, RetimeStatus::Ok) << timing.message;
    return applyTimes(t, timing.times, Interpolation::Quintic);
  }

  MotionLimits limits() const {
    return MotionLimits::fromModel(session->robot().kinematics(), session->settings().motion);
  }

  /// Starts the replay with the session's settings, confirms it at the first waypoint (where
  /// the robot already stands) and records every cycle from then on.
  void play(const Trajectory& t) {
    const Result<RobotLink*> link = session->control().beginReplay();
    ASSERT_TRUE(link) << link.error().text();
    replay = std::make_unique<TrajectoryReplay>(**link, t, session->control().replaySettings());
    ASSERT_TRUE(replay->start(clock.now_s())) << replay->message();
    each_cycle = [this] {
      replay->update(clock.now_s());
      RobotState state;
      if (!session->link().robotState(state)) return;
      Sample sample{state.commanded, NAN, replay->waitingForOperator()};
      if (head && cycles % 5 == 0) {
        sample.head_m = INFINITY;
        for (const auto& [name, mesh] : posedLinks(state.commanded))
          sample.head_m = std::min(sample.head_m, headDistance(mesh, *head));
      }
      ++cycles;
      if (recording) samples.push_back(sample);
    };
    advance(0.1);
    ASSERT_EQ(replay->state(), ReplayState::AwaitingConfirmation);
    ASSERT_TRUE(replay->confirmStart()) << replay->message();
    recording = true;
  }

  /// Plays on for up to `seconds`, until the replay finishes or faults.
  void playOn(double seconds) {
    for (double t = 0; t < seconds; t += 0.1) {
      advance(0.1);
      if (replay->state() == ReplayState::Finished || replay->state() == ReplayState::Fault) return;
    }
  }

  /// A1's speed at sample k, rad/s (backward difference of the commanded setpoints).
  double a1Speed(std::size_t k) const {
    return k == 0 ? 0.0 : std::abs(samples[k].q[0] - samples[k - 1].q[0]) / kCycle;
  }

  /// The largest share of its own velocity and acceleration limit any joint reached between
  /// two cycles, by finite differences of the commanded setpoints.
  std::pair<double, double> worstLimitShares() const {
    const MotionLimits l = limits();
    double velocity = 0.0, acceleration = 0.0;
    for (std::size_t k = 2; k < samples.size(); ++k)
      for (int j = 0; j < l.dof(); ++j) {
        const double v1 = (samples[k - 1].q[j] - samples[k - 2].q[j]) / kCycle;
        const double v2 = (samples[k].q[j] - samples[k - 1].q[j]) / kCycle;
        velocity = std::max(velocity, std::abs(v2) / l.max_velocity[j]);
        acceleration = std::max(acceleration, std::abs(v2 - v1) / kCycle / l.max_acceleration[j]);
      }
    return {velocity, acceleration};
  }

  std::vector<std::string> messages(SessionEvent::Kind kind) const {
    std::vector<std::string> out;
    for (const SessionEvent& e : events)
      if (e.kind == kind) out.push_back(e.message);
    return out;
  }

  std::unique_ptr<TrajectoryReplay> replay;
  std::vector<Sample> samples;
  bool recording = false;
  int cycles = 0;
};

// The head stands where link_3 (the elbow) passes at A1 = 30° (the body left out, as in
// operator_protection_test: it would rightly hold the reaching arm from the start).
TEST_F(OperatorReplay, AReplayThroughTheHeadSlowsStopsHalfAMetreShortAndGoesOnWhereItStopped) {
  // The unslowed run: the same replay with nobody in the way, A1's speed by A1.
  start(reachingOut(-60 * kDeg), kFarAway, /*with_body=*/false);
  const Trajectory t = swing();
  play(t);
  playOn(20.0);
  ASSERT_EQ(replay->state(), ReplayState::Finished) << replay->message();
  std::vector<std::pair<double, double>> unslowed;  // (A1, A1's speed), A1 rising
  for (std::size_t k = 1; k < samples.size(); ++k)
    if (samples[k].q[0] > samples[k - 1].q[0]) unslowed.emplace_back(samples[k].q[0], a1Speed(k));
  const auto unslowedAt = [&unslowed](double a1) -> double {
    const auto it = std::lower_bound(unslowed.begin(), unslowed.end(), std::make_pair(a1, 0.0));
    if (it == unslowed.begin() || it == unslowed.end()) return NAN;
    const auto& [a, va] = *(it - 1);
    const auto& [b, vb] = *it;
    return va + (vb - va) * (a1 - a) / (b - a);
  };
  each_cycle = nullptr;
  replay.reset();
  runner.reset();
  session.reset();
  samples.clear();
  events.clear();
  recording = false;
  closest_any = closest_other = INFINITY;

  const Eigen::Vector3d in_path = inLink3sPath(reachingOut(30 * kDeg));
  start(reachingOut(-60 * kDeg), in_path, /*with_body=*/false);
  play(t);
  playOn(8.0);
  // Held for the operator, still playing, at rest 0.5 m short (brute force, every link).
  ASSERT_EQ(replay->state(), ReplayState::Playing) << replay->message();
  EXPECT_TRUE(replay->waitingForOperator());
  EXPECT_LT(a1(), 30 * kDeg);
  EXPECT_GE(closest_any, 0.5);
  EXPECT_LT(closest_any, 0.6) << "stopped much earlier than needed";
  ASSERT_GE(samples.size(), 2u);
  EXPECT_EQ(samples.back().q, samples[samples.size() - 2].q) << "not at rest";

  // The slow zone slows: between 1.0 m and 0.5 m A1 turns slower than in the unslowed run at
  // the same point of the path, and from 0.9 m on clearly so.
  int in_zone = 0, well_inside = 0;
  double worst_ratio = 0.0;
  for (std::size_t k = 1; k < samples.size(); ++k) {
    const double d = samples[k].head_m;
    if (!(d >= 0.5 && d <= 1.0) || samples[k].q[0] <= samples[k - 1].q[0]) continue;
    const double reference = unslowedAt(samples[k].q[0]);
    if (!std::isfinite(reference)) continue;
    ++in_zone;
    EXPECT_LE(a1Speed(k), reference * (1.0 + 1e-9)) << "at " << d << " m";
    if (d <= 0.9) {
      ++well_inside;
      worst_ratio = std::max(worst_ratio, a1Speed(k) / reference);
    }
  }
  EXPECT_GE(in_zone, 10);
  EXPECT_GE(well_inside, 5);
  EXPECT_LT(worst_ratio, 0.9) << "within 0.9 m of the head A1 turns at most 90 % as fast";
  RecordProperty("slow_zone_worst_speed_ratio", std::to_string(worst_ratio));
  RecordProperty("stopped_at_head_m", std::to_string(closest_any));

  // One stop, named once: "stopped: link_3 0.52 m from the operator's head".
  const std::vector<std::string> stops = messages(SessionEvent::Kind::CollisionBlocked);
  ASSERT_EQ(stops.size(), 1u);
  std::smatch m;
  ASSERT_TRUE(std::regex_match(
      stops[0], m, std::regex("stopped: (link_[1-6]) (0\\.[0-9]{2}) m from the operator's head")))
      << stops[0];
  EXPECT_NEAR(std::stod(m[2]), headDistance(posedLinks(samples.back().q).at(m[1]), *head), 0.02);
  EXPECT_TRUE(messages(SessionEvent::Kind::OperatorCleared).empty());

  // The head steps out of the way: the replay goes on where it stopped and finishes.
  const std::size_t stopped_at = samples.size() - 1;
  head = kFarAway;
  playOn(20.0);
  ASSERT_EQ(replay->state(), ReplayState::Finished) << replay->message();
  EXPECT_LE((samples.back().q - t.waypoints.back().q).cwiseAbs().maxCoeff(), 1e-3);
  RobotState state;
  ASSERT_TRUE(session->link().robotState(state));
  EXPECT_LE((Eigen::VectorXd(state.position) - t.waypoints.back().q).cwiseAbs().maxCoeff(), 1e-3);
  // It went on along the path from where it stood: A1 never turned back.
  for (std::size_t k = stopped_at + 1; k < samples.size(); ++k)
    ASSERT_GE(samples[k].q[0], samples[k - 1].q[0] - 1e-12) << "cycle " << k;
  const std::vector<std::string> resumes = messages(SessionEvent::Kind::OperatorCleared);
  ASSERT_EQ(resumes.size(), 1u) << "the resume is said once";
  EXPECT_TRUE(
      std::regex_match(resumes[0], std::regex("resumed: (link_[1-6] [0-9]+\\.[0-9]{2} m from the "
                                              "operator's head|the operator's head is out of the "
                                              "way)")))
      << resumes[0];
  EXPECT_EQ(messages(SessionEvent::Kind::CollisionBlocked).size(), 1u);

  // Every joint within its own limits on every cycle: slowing, holding and speeding up again.
  const auto [velocity, acceleration] = worstLimitShares();
  EXPECT_LE(velocity, 1.0 + 1e-9);
  EXPECT_LE(acceleration, 1.0 + 1e-6);
  const LinkStatistics stats = sim->statistics();
  const MotionLimits l = limits();
  for (int j = 0; j < l.dof(); ++j) {
    EXPECT_LE(stats.peak_joint_velocity_rad_s[j], l.max_velocity[j] * (1.0 + 1e-9)) << j;
    EXPECT_LE(stats.peak_joint_acceleration_rad_s2[j], l.max_acceleration[j] * (1.0 + 1e-9)) << j;
  }
  RecordProperty("worst_velocity_share", std::to_string(velocity));
  RecordProperty("worst_acceleration_share", std::to_string(acceleration));
}

TEST_F(OperatorReplay, AWorldResetEndsAReplayHeldForTheOperator) {
  start(reachingOut(-60 * kDeg), inLink3sPath(reachingOut(30 * kDeg)), /*with_body=*/false);
  play(swing());
  playOn(8.0);
  ASSERT_TRUE(replay->waitingForOperator());
  // The headset relocalised: the placement is stale, the head can no longer be posed, and the
  // replay that waited for it ends instead of going on unguarded.
  session->placement().worldReset("the head moved 0.6 m in 0.02 s");
  playOn(2.0);
  EXPECT_EQ(replay->state(), ReplayState::Fault);
  EXPECT_EQ(replay->message().rfind("stopped at t = ", 0), 0u) << replay->message();
  EXPECT_NE(replay->message().find("a stop was requested"), std::string::npos);
  EXPECT_FALSE(session->guard().operatorObstacles().head);
  EXPECT_LT(a1(), 30 * kDeg);
  EXPECT_GE(closest_any, 0.5);
  EXPECT_TRUE(session->link().settled());
}

}  // namespace
}  // namespace hg
