// The Session's parts built alone, without a Session: the event queue, the placement keeper, the
// guard, the link part and the arbiter, each given only what it needs (a clock, the queue, a
// LinkSlot or ControlState the test fills as the Session would, plain functions for the rest).
// The stops they ask for, the events they say, the operator they pose and the link state they
// report are checked against the rules in session.hpp, an independent transform of the tracked
// points and the fake link's own values.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/motion/clearance_feed.hpp"
#include "core/motion/motion_types.hpp"
#include "core/session/placement_keeper.hpp"
#include "core/session/session_control.hpp"
#include "core/session/session_events.hpp"
#include "core/session/session_guard.hpp"
#include "core/session/session_link.hpp"
#include "core/trajectory/path_stream.hpp"
#include "core/trajectory/replay.hpp"
#include "core/trajectory/retime.hpp"
#include "tests/support/error_text.hpp"
#include "tests/support/placements.hpp"
#include "tests/support/robots.hpp"

namespace hg {
namespace {

const InputId kHeadset1{InputKind::Headset, 1};

TEST(SessionEvents, StampsWithTheClockTakesOnceAndKeepsTheNewestThousand) {
  ManualSessionClock clock;
  SessionEvents events(clock);
  clock.set(2.5);
  events.post(SessionEvent::Kind::ControlAcquired, StopReason::Released, "mouse",
              InputId{InputKind::Mouse, 0});
  std::vector<SessionEvent> taken = events.take();
  ASSERT_EQ(taken.size(), 1u);
  EXPECT_EQ(taken[0].time_s, 2.5);
  EXPECT_EQ(taken[0].message, "mouse");
  EXPECT_EQ(taken[0].origin, (InputId{InputKind::Mouse, 0}));
  EXPECT_TRUE(events.take().empty());
  for (int i = 0; i < 1005; ++i)
    events.post(SessionEvent::Kind::Stopped, StopReason::StopCommand, std::to_string(i));
  taken = events.take();
  ASSERT_EQ(taken.size(), SessionEvents::kMaxPending);
  EXPECT_EQ(taken.front().message, "5");
  EXPECT_EQ(taken.back().message, "1004");
}

/// A keeper alone: its stops are recorded, "a real robot is attached" is a flag.
struct KeeperAlone {
  ManualSessionClock clock;
  SessionEvents events{clock};
  bool real_robot = true;
  std::vector<StopReason> stops;
  PlacementKeeper keeper{events, [this] { return real_robot; },
                         [this](StopReason reason) { stops.push_back(reason); }};

  std::vector<std::string> said() {
    std::vector<std::string> out;
    for (const SessionEvent& e : events.take()) out.push_back(e.message);
    return out;
  }
};

TEST(PlacementKeeperAlone, AWorldResetStopsTheRobotAndLeavesThePlacementStale) {
  KeeperAlone k;
  EXPECT_EQ(k.keeper.worldInputRefusal(),
            "the robot is not referenced yet: accept a registration, or place the robot by hand "
            "(--world-base or manual placement), before headset input moves the real robot");
  k.real_robot = false;  // a simulated robot needs no placement
  EXPECT_EQ(k.keeper.worldInputRefusal(), "");
  k.real_robot = true;
  const Eigen::Isometry3d T(Eigen::Translation3d(1, 0, 0));
  k.keeper.acceptRegistration(
      test::registrationAt(T, "rms 3.0 mm", {-1, -1, 4.0, 0.002 * 180.0 / M_PI}));  // 4 mm, 2 mrad
  EXPECT_EQ(k.keeper.worldInputRefusal(), "");
  EXPECT_EQ(k.keeper.generation(), 1u);
  k.keeper.worldReset("head jumped 0.6 m");
  EXPECT_EQ(k.stops, std::vector<StopReason>{StopReason::WorldReset});
  EXPECT_EQ(k.keeper.kind(), Placement::Stale);
  EXPECT_TRUE(k.keeper.T_world_base().isApprox(T));  // the hologram stays
  EXPECT_EQ(k.said(), (std::vector<std::string>{"accepted", "stale"}));
  EXPECT_EQ(k.keeper.worldInputRefusal(),
            "the headset's world frame was reset (head jumped 0.6 m): register and accept again, "
            "or place the robot by hand, before headset input moves the real robot");
  // A second reset stops again but changes nothing more.
  k.keeper.worldReset("again");
  EXPECT_EQ(k.stops.size(), 2u);
  EXPECT_TRUE(k.said().empty());
  k.keeper.reset();
  EXPECT_EQ(k.keeper.kind(), Placement::None);
  EXPECT_TRUE(k.keeper.T_world_base().isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_EQ(k.said(), std::vector<std::string>{"none"});
  k.keeper.reset();  // already none: no news
  EXPECT_TRUE(k.said().empty());
}

TEST(PlacementKeeperAlone, OnlyARegisteredPlacementTakesADriftAndADriftStops) {
  KeeperAlone k;
  k.keeper.placeManually(Eigen::Isometry3d::Identity());
  k.said();
  k.keeper.noteDrift({0.05, 0.0, true}, "5.0 cm");
  EXPECT_TRUE(k.stops.empty());
  EXPECT_TRUE(k.said().empty());
  k.keeper.acceptRegistration(test::registrationAt(Eigen::Isometry3d::Identity(), "rms 3.0 mm"));
  k.said();
  k.keeper.noteDrift({0.001, 0.0, false}, "1.0 mm");
  EXPECT_TRUE(k.stops.empty());
  EXPECT_EQ(k.keeper.kind(), Placement::Registered);
  k.keeper.noteDrift({0.05, 0.0, true}, "drifted 5.0 cm");
  EXPECT_EQ(k.stops, std::vector<StopReason>{StopReason::Drift});
  EXPECT_EQ(k.keeper.kind(), Placement::Stale);
  EXPECT_EQ(k.said(), (std::vector<std::string>{"1.0 mm", "drifted 5.0 cm", "stale"}));
  EXPECT_EQ(k.keeper.worldInputRefusal(),
            "the registration is stale (drifted 5.0 cm): accept a new registration, or place the "
            "robot by hand, before headset input moves the real robot");
}

/// A guard alone beside a keeper: who controls and the held frame are plain values.
struct GuardAlone {
  ManualSessionClock clock;
  SessionEvents events{clock};
  PlacementKeeper keeper{events, [] { return true; }, [](StopReason) {}};
  std::optional<InputId> controller;
  int held_frame = -1;
  int end_holds = 0;
  SessionGuard guard{SessionGuardContext{
      events, keeper, [this] { return controller; }, [this] { return held_frame; },
      [this] { ++end_holds; }, OperatorProtectionSettings{}, std::make_shared<ClearanceFeed>()}};
};

TEST(SessionGuardAlone, TheOperatorIsPosedInTheBaseFrameOnlyOnceTheRobotIsPlaced) {
  GuardAlone g;
  const Eigen::Vector3d head_world(0.8, 0.3, 1.7), hand_world(0.6, -0.2, 1.1);
  g.guard.trackOperator(OperatorPart::Head, head_world);
  EXPECT_FALSE(g.guard.operatorObstacles().any());
  std::vector<SessionEvent> said = g.events.take();
  ASSERT_EQ(said.size(), 1u);
  EXPECT_EQ(said[0].kind, SessionEvent::Kind::OperatorUnprotected);
  g.guard.trackOperator(OperatorPart::Head, head_world);
  EXPECT_TRUE(g.events.take().empty());  // said once until the robot is placed

  const Eigen::Isometry3d T_world_base =
      Eigen::Translation3d(0.5, -0.1, 0.2) * Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ());
  g.keeper.placeManually(T_world_base);
  g.controller = kHeadset1;
  g.held_frame = 4;
  g.guard.trackOperator(OperatorPart::LeftHand, hand_world);
  const OperatorObstacles& posed = g.guard.operatorObstacles();
  // Independently: p_base = R^T (p_world - t).
  const Eigen::Matrix3d R = T_world_base.linear();
  const Eigen::Vector3d t = T_world_base.translation();
  ASSERT_TRUE(posed.head && posed.left_hand);
  EXPECT_LT((*posed.head - R.transpose() * (head_world - t)).norm(), 1e-12);
  EXPECT_LT((*posed.left_hand - R.transpose() * (hand_world - t)).norm(), 1e-12);
  EXPECT_EQ(posed.exempt_frame, 4);  // the headset's held link
  EXPECT_EQ(posed.band.stop_m, OperatorProtectionSettings{}.guidance.stop_m);
  // Silent for longer than stale_s: the head leaves.
  g.clock.advance(OperatorProtectionSettings{}.stale_s + 0.01);
  g.guard.trackOperator(OperatorPart::LeftHand, hand_world);
  EXPECT_FALSE(g.guard.operatorObstacles().head);
  EXPECT_TRUE(g.guard.operatorObstacles().left_hand);
  // Nobody guides from a headset: the remote band, nothing exempt.
  g.controller.reset();
  g.guard.updateOperator();
  EXPECT_EQ(g.guard.operatorObstacles().band.stop_m, OperatorProtectionSettings{}.remote.stop_m);
  EXPECT_EQ(g.guard.operatorObstacles().exempt_frame, -1);
}

TEST(SessionGuardAlone, AMotionHoldEndsTheHoldOnceAndNamesItsReason) {
  GuardAlone g;
  g.guard.holdMotion("the collision world is being built");
  g.guard.holdMotion("still being built");
  EXPECT_EQ(g.end_holds, 1);  // a hold already refused is not stopped again
  EXPECT_EQ(g.guard.motionHold(), "still being built");
  g.guard.releaseMotionHold();
  EXPECT_EQ(g.guard.motionHold(), "");
  g.guard.holdMotion("again");
  EXPECT_EQ(g.end_holds, 2);
}

/// A robot link whose state the test sets; it records the operator's limits it is given.
class FakeLink final : public RobotLink {
 public:
  Result<void> connect() override { return ok(); }
  void disconnect() override {}
  bool setTarget(const JointVector&) override { return true; }
  void requestStop() override {}
  void setVelocityScale(double scale) override { velocity_scale = scale; }
  void setTcpSpeedCap(double cap_mps) override { tcp_cap_mps = cap_mps; }
  bool latestState(RobotState& out) const override {
    if (!reported) return false;
    out.valid = true;
    out.stamp_s = 1.0;
    out.position = position;
    out.commanded = commanded;
    out.velocity = velocity;
    return true;
  }
  LinkStatus status() const override { return {state, moving, ""}; }
  LinkStatistics statistics() const override { return {}; }

  LinkState state = LinkState::Connected;
  bool reported = false;
  bool moving = false;
  JointVector position = JointVector::Zero(6), commanded = JointVector::Zero(6),
              velocity = JointVector::Zero(6);
  double velocity_scale = -1.0, tcp_cap_mps = -1.0;  ///< -1: never given
};

/// The link part alone: the test fills the slot as the Session would; the guidance is a vector.
struct LinkAlone {
  LinkSlot slot;
  std::vector<JointVector> guidance_resets;
  SessionLink link{
      SessionLinkContext{slot, []() -> const KinematicModel& { return test::kr5().kinematics; },
                         [this](const JointVector& q) { guidance_resets.push_back(q); }, 0.25}};

  FakeLink& attachFake() {
    slot.link = std::make_unique<FakeLink>();
    return static_cast<FakeLink&>(*slot.link);
  }
};

TEST(SessionLinkAlone, ReportsTheLinkAsInputsSeeItAndGivesTheOperatorsLimitsToIt) {
  LinkAlone l;
  EXPECT_FALSE(l.link.hasLink());
  EXPECT_EQ(l.link.robotLinkState(), LinkState::Disconnected);
  EXPECT_EQ(l.link.motionState(), MotionState::Idle);
  EXPECT_TRUE(l.link.settled());
  EXPECT_FALSE(l.link.awaitingJoints());
  EXPECT_FALSE(l.link.syncGuidanceToRobot());
  EXPECT_EQ(l.link.tcpSpeedCap(), 0.25);
  // Out-of-range values are ignored; the rest is kept for the next link.
  l.link.setVelocityScale(0.0);
  l.link.setVelocityScale(1.5);
  EXPECT_EQ(l.link.velocityScale(), 1.0);
  l.link.setVelocityScale(0.5);
  l.link.setTcpSpeedCap(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(l.link.tcpSpeedCap(), 0.25);
  EXPECT_EQ(l.link.velocityScale(), 0.5);

  FakeLink& fake = l.attachFake();
  EXPECT_EQ(l.link.get(), &fake);
  EXPECT_EQ(l.link.robotLinkState(), LinkState::Waiting);  // up, no joints reported yet
  EXPECT_TRUE(l.link.awaitingJoints());
  l.link.setVelocityScale(0.3);
  l.link.setTcpSpeedCap(0.1);
  EXPECT_EQ(fake.velocity_scale, 0.3);
  EXPECT_EQ(fake.tcp_cap_mps, 0.1);

  fake.reported = true;
  EXPECT_EQ(l.link.robotLinkState(), LinkState::Connected);
  EXPECT_TRUE(l.link.settled());
  fake.position[2] = 2e-4;  // |q - q_cmd| above 1e-4: not resting on the setpoint
  EXPECT_FALSE(l.link.settled());
  fake.position[2] = 0.0;
  fake.velocity[1] = 2e-3;  // |q̇| above 1e-3
  EXPECT_FALSE(l.link.settled());
  fake.velocity[1] = 0.0;
  fake.moving = true;
  EXPECT_FALSE(l.link.settled());
  EXPECT_EQ(l.link.motionState(), MotionState::Moving);
  l.slot.stopping = true;  // the Session asked for a stop
  EXPECT_EQ(l.link.motionState(), MotionState::Stopping);
  fake.state = LinkState::Lost;
  EXPECT_EQ(l.link.motionState(), MotionState::Fault);
  EXPECT_EQ(l.link.robotLinkState(), LinkState::Lost);
  l.slot.epoch = 3;
  EXPECT_EQ(l.link.robotEpoch(), 3u);
}

TEST(SessionLinkAlone, SyncsTheGuidanceToTheSetpointWithinTheLimitsAndRecordsTheRobot) {
  LinkAlone l;
  FakeLink& fake = l.attachFake();
  fake.reported = true;
  const KinematicModel& kr5 = test::kr5().kinematics;
  fake.commanded = 0.5 * (kr5.lower + kr5.upper);
  fake.commanded[0] = kr5.upper[0] + 0.3;  // a setpoint past a limit reaches the guidance clamped
  fake.position = fake.commanded + JointVector::Constant(6, 0.01);  // the lagging measurement
  ASSERT_TRUE(l.link.syncGuidanceToRobot());
  ASSERT_EQ(l.guidance_resets.size(), 1u);
  JointVector expected = fake.commanded;
  expected[0] = kr5.upper[0];
  EXPECT_EQ(l.guidance_resets[0], expected);

  RecorderSettings no_period;
  no_period.period_s = 0.0;
  EXPECT_EQ(test::errorText(l.link.startRecording(no_period)), "period_s = 0 must be positive");
  EXPECT_FALSE(l.link.recording());
  EXPECT_EQ(l.link.recordedWaypoints(), 0u);
  ASSERT_EQ(test::errorText(l.link.startRecording(RecorderSettings{})), "");
  EXPECT_TRUE(l.link.recording());
  EXPECT_EQ(l.link.recordedWaypoints(), 1u);  // the robot where the recording starts
  const std::optional<Trajectory> taught = l.link.stopRecording();
  ASSERT_TRUE(taught);
  ASSERT_FALSE(taught->waypoints.empty());
  EXPECT_EQ(taught->waypoints.front().q, fake.commanded);
  EXPECT_EQ(taught->waypoints.front().measured, fake.position);
  EXPECT_FALSE(l.link.recording());
  EXPECT_FALSE(l.link.stopRecording());
}

/// The arbiter alone: the hold is the test's (as the Session's), its stop a counted function.
struct ControlAlone {
  ManualSessionClock clock;
  SessionEvents events{clock};
  ControlState state;
  std::vector<StopReason> hold_ends;
  FakeLink fake;
  RobotLink* link = nullptr;
  Result<void> ready = ok();
  int syncs = 0;
  MotionLimits limits = MotionLimits::fromModel(test::kr5().kinematics, MotionSettings{});
  std::shared_ptr<ClearanceFeed> clearance = std::make_shared<ClearanceFeed>();
  SessionControl control{
      SessionControlContext{state, events,
                            [this](StopReason reason) {
                              hold_ends.push_back(reason);
                              state.holding = false;
                            },
                            [this] { return link; }, [this] { return ready; }, [this] { ++syncs; },
                            [this]() -> const MotionLimits& { return limits; }, clearance}};

  /// Each event as "<kind> <origin>" (control events name their input).
  std::vector<std::string> said() {
    std::vector<std::string> out;
    for (const SessionEvent& e : events.take()) {
      const bool acquired = e.kind == SessionEvent::Kind::ControlAcquired;
      out.push_back(std::string(acquired ? "acquired " : "released ") +
                    (e.origin ? e.origin->name() : "-"));
    }
    return out;
  }
};

TEST(SessionControlAlone, OneControllerAtATimeAndItsReleaseEndsItsHold) {
  ControlAlone c;
  const InputId mouse{InputKind::Mouse, 0};
  ASSERT_EQ(test::errorText(c.control.acquireControl(mouse, /*persistent=*/false)), "");
  const Result<void> refused = c.control.acquireControl(kHeadset1, /*persistent=*/true);
  EXPECT_EQ(test::errorText(refused), "mouse has control");
  EXPECT_EQ(refused.error().kind, ErrorKind::Refused);
  EXPECT_EQ(c.control.controller(), mouse);
  EXPECT_TRUE(c.control.controls(mouse));
  c.state.holding = true;               // the Session admitted the mouse's hold
  c.control.releaseControl(kHeadset1);  // not the controller: nothing happens
  EXPECT_TRUE(c.hold_ends.empty());
  c.control.releaseControl(mouse, StopReason::TrackingLost);
  EXPECT_EQ(c.hold_ends, std::vector<StopReason>{StopReason::TrackingLost});
  EXPECT_FALSE(c.control.controller());
  EXPECT_FALSE(c.control.holding());
  EXPECT_EQ(c.said(), (std::vector<std::string>{"acquired mouse", "released mouse"}));
}

TEST(SessionControlAlone, AReplayStartsOnlyWithALinkNoHoldARobotReadyAndNobodyInControl) {
  ControlAlone c;
  Result<RobotLink*> replay = c.control.beginReplay();
  EXPECT_EQ(test::errorText(replay), "there is no robot link");
  EXPECT_EQ(replay.error().kind, ErrorKind::Unavailable);
  c.link = &c.fake;
  ASSERT_TRUE(c.control.acquireControl(kHeadset1, /*persistent=*/true));
  c.state.holding = true;
  EXPECT_EQ(test::errorText(c.control.beginReplay()), "headset 1 holds the robot");
  c.state.holding = false;
  c.ready = fail(ErrorKind::Unavailable, "", "the robot link is waiting: not yet");
  EXPECT_EQ(test::errorText(c.control.beginReplay()), "the robot link is waiting: not yet");
  c.ready = ok();
  EXPECT_EQ(test::errorText(c.control.beginReplay()), "headset 1 has control");
  c.control.releaseControl(kHeadset1);
  c.said();

  replay = c.control.beginReplay();
  ASSERT_EQ(test::errorText(replay), "");
  EXPECT_EQ(*replay, &c.fake);
  EXPECT_EQ(c.control.controller(), kReplayInput);
  EXPECT_TRUE(c.state.persistent);  // kept between the replay's phases
  EXPECT_EQ(c.syncs, 0);
  c.control.endReplay();
  EXPECT_FALSE(c.control.controller());
  EXPECT_EQ(c.syncs, 1);  // the guidance takes the robot's setpoint
  c.control.endReplay();  // not the replay's control any more: nothing
  EXPECT_EQ(c.syncs, 1);
  EXPECT_EQ(c.said(), (std::vector<std::string>{"acquired replay", "released replay"}));
  EXPECT_TRUE(c.hold_ends.empty());
}

TEST(SessionControlAlone, ReplaysStartFromTheLimitsOfTheRobotNowAndTheCollisionFeed) {
  ControlAlone c;
  const double margin = RetimeSettings{}.transition_margin;
  const ReplaySettings before = c.control.replaySettings();
  EXPECT_EQ(before.clearance, c.clearance);
  EXPECT_EQ(before.path_rates.acceleration, pathStreamRates(c.limits, margin).acceleration);
  EXPECT_EQ(before.path_rates.jerk, pathStreamRates(c.limits, margin).jerk);
  c.limits.max_jerk *= 0.5;  // another robot, or other fractions: read when asked
  c.limits.max_acceleration *= 0.5;
  const ReplaySettings after = c.control.replaySettings();
  EXPECT_EQ(after.path_rates.jerk, pathStreamRates(c.limits, margin).jerk);
  EXPECT_LT(after.path_rates.jerk, before.path_rates.jerk);
}

}  // namespace
}  // namespace hg
