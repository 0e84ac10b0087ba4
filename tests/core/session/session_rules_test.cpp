// The session's safety rules on a stepped clock and a stepped simulated KR 5 (no sleeps): one
// controller, enabling, smooth stops for every cause, registration first, the recorder tap and
// the settle test. A fake link stands in for a real robot where the rule depends on it.
#include <gtest/gtest.h>

#include <cmath>

#include "core/link/simulated_link.hpp"
#include "core/session/link_factory.hpp"
#include "core/session/session.hpp"
#include "tests/support/error_text.hpp"
#include "tests/support/placements.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/test_paths.hpp"

namespace hg {
namespace {

constexpr double kCycle = 0.004;
const InputId kMouse{InputKind::Mouse, 0};
const InputId kHeadset1{InputKind::Headset, 1};
const InputId kHeadset2{InputKind::Headset, 2};

JointVector home() { return test::kr5Home(); }

/// A robot link that is not simulated: records what the session asks of it, and lets the test
/// set its state (Connected, Lost, …).
class FakeRealLink final : public RobotLink {
 public:
  Result<void> connect() override { return ok(); }
  void disconnect() override {}
  bool setTarget(const JointVector& target) override {
    ++targets;
    last_target = target;
    return true;
  }
  void requestStop() override { ++stops; }
  void setVelocityScale(double) override {}
  void setTcpSpeedCap(double) override {}
  bool latestState(RobotState& out) const override {
    if (!reported) return false;
    out.valid = true;
    out.position = out.commanded = joints;
    out.velocity = JointVector::Zero(6);
    return true;
  }
  LinkStatus status() const override { return {state, moving, ""}; }
  LinkStatistics statistics() const override { return {}; }

  LinkState state = LinkState::Connected;
  bool reported = true;  ///< false: the controller has not sent its first state
  JointVector joints = home();
  bool moving = false;
  int targets = 0, stops = 0;
  JointVector last_target;
};

class SessionRules : public ::testing::Test {
 protected:
  void SetUp() override {
    SessionSettings settings;
    settings.model_file = test::kr5Urdf();
    settings.clock = &clock;
    session = std::make_unique<Session>(settings);
  }

  /// Attaches the stepped simulated KR 5 at home.
  SimulatedLink& attachSimulated() {
    SimulatedLinkSettings s;
    s.real_time = false;
    s.initial_joints = home();
    auto link = std::make_unique<SimulatedLink>(session->robot().kinematics(), s);
    SimulatedLink& ref = *link;
    EXPECT_EQ(test::errorText(session->attachLink(std::move(link))), "");
    sim = &ref;
    advance(0.02);
    session->link().syncGuidanceToRobot();
    return ref;
  }

  FakeRealLink& attachFake() {
    auto link = std::make_unique<FakeRealLink>();
    FakeRealLink& ref = *link;
    EXPECT_EQ(test::errorText(session->attachLink(std::move(link))), "");
    fake = &ref;
    return ref;
  }

  /// Advances the clock and the simulator by `seconds`, ticking the session every cycle.
  void advance(double seconds) {
    const int cycles = static_cast<int>(std::lround(seconds / kCycle));
    for (int i = 0; i < cycles; ++i) {
      clock.advance(kCycle);
      if (sim) sim->step();
      session->tick();
    }
  }

  /// A point on link_3's surface region at the current targets (base frame).
  Eigen::Vector3d onLink3() const {
    const auto& kin = session->robot().kinematics();
    return session->guidance().kinematics().T_base_link[kin.frameIndex("link_3")] *
           Eigen::Vector3d(0.2, 0.05, 0.1);
  }

  /// Sends `frames` held frames at 60 Hz from `who` moving 2 mm per frame along +z, stepping
  /// the robot in between. Returns the last outcome.
  SessionInput pushUp(InputId who, int frames, bool world = false) {
    const int link3 = session->robot().kinematics().frameIndex("link_3");
    Eigen::Vector3d hand = onLink3();
    SessionInput out;
    for (int i = 0; i < frames; ++i) {
      hand.z() += 0.002;
      const HandFrame f{clock.now_s(), hand, true, link3};
      out = world ? session->handFrameInWorld(who, f) : session->handFrameInBase(who, f);
      advance(1.0 / 60.0);
    }
    last_hand = hand;
    return out;
  }

  bool hasStop(const std::vector<SessionEvent>& events, StopReason reason) const {
    for (const auto& e : events)
      if (e.kind == SessionEvent::Kind::Stopped && e.reason == reason) return true;
    return false;
  }

  ManualSessionClock clock;
  std::unique_ptr<Session> session;
  SimulatedLink* sim = nullptr;
  FakeRealLink* fake = nullptr;
  Eigen::Vector3d last_hand = Eigen::Vector3d::Zero();
};

TEST_F(SessionRules, HeldFramesFromTheControllerMoveTheRobot) {
  attachSimulated();
  const JointVector before = session->guidance().joints();
  const SessionInput out = pushUp(kMouse, 20);
  EXPECT_FALSE(out.refused);
  EXPECT_GT((session->guidance().joints() - before).norm(), 1e-3);
  ASSERT_TRUE(session->control().controller());
  EXPECT_EQ(*session->control().controller(), kMouse);  // transient control while holding
  EXPECT_EQ(session->link().motionState(), MotionState::Moving);
}

TEST_F(SessionRules, FramesWithoutHoldNeverMoveAnything) {
  attachSimulated();
  const JointVector before = session->guidance().joints();
  const int link3 = session->robot().kinematics().frameIndex("link_3");
  Eigen::Vector3d hand = onLink3();
  for (int i = 0; i < 60; ++i) {
    hand.z() += 0.003;
    session->handFrameInBase(kMouse, {clock.now_s(), hand, false, link3});
    advance(1.0 / 60.0);
  }
  EXPECT_EQ(session->guidance().joints(), before);
  EXPECT_FALSE(session->control().controller());
  EXPECT_EQ(session->link().motionState(), MotionState::Idle);
}

TEST_F(SessionRules, OneControllerTheOthersObserve) {
  attachSimulated();
  ASSERT_TRUE(session->control().acquireControl(kHeadset1, /*persistent=*/true));
  std::string why = test::errorText(session->control().acquireControl(kHeadset2, true));
  EXPECT_EQ(why, "headset 1 has control");
  const JointVector before = session->guidance().joints();
  const SessionInput refused = pushUp(kMouse, 5);
  EXPECT_TRUE(refused.refused);
  EXPECT_EQ(refused.why, "headset 1 has control; mouse observes");
  EXPECT_EQ(session->guidance().joints(), before);
  EXPECT_EQ(session->counters().refused_frames, 5u);
  // The controller moves it; once it lets go of control, the mouse may.
  EXPECT_FALSE(pushUp(kHeadset1, 5).refused);
  session->control().releaseControl(kHeadset1);
  EXPECT_FALSE(session->control().controller());
  EXPECT_FALSE(pushUp(kMouse, 5).refused);
}

TEST_F(SessionRules, ReleaseBringsTheRobotToASmoothStopShortOfTheTarget) {
  SimulatedLink& link = attachSimulated();
  pushUp(kMouse, 30);
  session->handFrameInBase(kMouse, {clock.now_s(), last_hand, false, -1});
  EXPECT_TRUE(hasStop(session->takeEvents(), StopReason::Released));
  EXPECT_EQ(session->link().motionState(), MotionState::Stopping);
  EXPECT_FALSE(session->control().controller());  // the mouse gave control back
  double t = 0;
  while (!session->link().settled() && t < 5.0) {
    advance(kCycle);
    t += kCycle;
  }
  EXPECT_TRUE(session->link().settled());
  EXPECT_LT(t, 1.0);
  EXPECT_EQ(session->link().motionState(), MotionState::Idle);
  const LinkStatistics stats = link.statistics();
  const MotionLimits limits =
      MotionLimits::fromModel(session->robot().kinematics(), MotionSettings{});
  EXPECT_LE(stats.peak_acceleration_rad_s2, limits.max_acceleration.maxCoeff() * (1 + 1e-9));
  EXPECT_EQ(session->counters().releases, 1u);
}

TEST_F(SessionRules, StreamingInputSilentForTheTimeoutIsLostTracking) {
  attachSimulated();
  ASSERT_TRUE(session->control().acquireControl(kHeadset1, true));
  const int link3 = session->robot().kinematics().frameIndex("link_3");
  Eigen::Vector3d hand = onLink3();
  for (int i = 0; i < 20; ++i) {
    hand.z() += 0.002;
    session->handFrameInBase(kHeadset1, {clock.now_s(), hand, true, link3});
    advance(0.012);
  }
  session->takeEvents();
  advance(0.084);  // 12 + 84 = 96 ms of silence: still holding
  EXPECT_TRUE(session->control().holding());
  EXPECT_FALSE(hasStop(session->takeEvents(), StopReason::TrackingLost));
  advance(0.008);  // past 100 ms
  EXPECT_FALSE(session->control().holding());
  EXPECT_TRUE(hasStop(session->takeEvents(), StopReason::TrackingLost));
  EXPECT_EQ(session->counters().input_losses, 1u);
  // A headset keeps control through lost tracking; the next hold starts from the robot.
  ASSERT_TRUE(session->control().controller());
  EXPECT_EQ(*session->control().controller(), kHeadset1);
}

TEST_F(SessionRules, ALateTickGivesQueuedInputOneMoreTurnButNoMore) {
  attachSimulated();
  ASSERT_TRUE(session->control().acquireControl(kHeadset1, true));
  const int link3 = session->robot().kinematics().frameIndex("link_3");
  Eigen::Vector3d hand = onLink3();
  for (int i = 0; i < 10; ++i) {
    hand.z() += 0.002;
    session->handFrameInBase(kHeadset1, {clock.now_s(), hand, true, link3});
    advance(0.012);
  }
  // The driver was not scheduled for 150 ms; the headset's next frame waits in its socket.
  clock.advance(0.15);
  session->tick();
  EXPECT_TRUE(session->control().holding());
  session->handFrameInBase(kHeadset1, {clock.now_s(), hand, true, link3});
  advance(0.012);
  EXPECT_TRUE(session->control().holding());
  EXPECT_EQ(session->counters().input_losses, 0u);
  // A driver that is late twice running still stops the robot.
  clock.advance(0.15);
  session->tick();
  EXPECT_TRUE(session->control().holding());
  clock.advance(0.15);
  session->tick();
  EXPECT_FALSE(session->control().holding());
  EXPECT_EQ(session->counters().input_losses, 1u);
}

TEST_F(SessionRules, TheMouseHasNoWatchdog) {
  attachSimulated();
  pushUp(kMouse, 5);
  advance(1.0);  // a mouse held still sends nothing
  EXPECT_TRUE(session->control().holding());
}

TEST_F(SessionRules, ALostConnectionStopsAndGivesControlBack) {
  attachSimulated();
  ASSERT_TRUE(session->control().acquireControl(kHeadset1, true));
  pushUp(kHeadset1, 10);
  session->release(kHeadset1, StopReason::ConnectionLost);
  EXPECT_TRUE(hasStop(session->takeEvents(), StopReason::ConnectionLost));
  EXPECT_FALSE(session->control().controller());
  EXPECT_EQ(session->link().motionState(), MotionState::Stopping);
}

TEST_F(SessionRules, EventsNameTheInputThatCausedThem) {
  attachSimulated();
  session->takeEvents();
  ASSERT_TRUE(session->control().acquireControl(kHeadset1, /*persistent=*/true));
  pushUp(kHeadset1, 5);
  session->release(kHeadset1, StopReason::ConnectionLost);
  session->stop();  // nobody holds: a stop no input caused
  session->placement().placeManually(Eigen::Isometry3d::Identity());
  std::vector<std::pair<SessionEvent::Kind, std::optional<InputId>>> seen;
  for (const SessionEvent& e : session->takeEvents())
    if (e.kind != SessionEvent::Kind::RobotLinkChanged) seen.emplace_back(e.kind, e.origin);
  using Kind = SessionEvent::Kind;
  const std::vector<std::pair<Kind, std::optional<InputId>>> expected{
      {Kind::ControlAcquired, kHeadset1},
      {Kind::Stopped, kHeadset1},
      {Kind::ControlReleased, kHeadset1},
      {Kind::Stopped, std::nullopt},
      {Kind::PlacementChanged, std::nullopt}};
  EXPECT_EQ(seen, expected);
}

TEST_F(SessionRules, ALostRobotLinkStopsAndRefusesHolds) {
  FakeRealLink& link = attachFake();
  session->placement().placeManually(Eigen::Isometry3d::Identity());
  pushUp(kMouse, 3);
  const int stops_before = link.stops;
  link.state = LinkState::Lost;
  advance(kCycle);
  EXPECT_GT(link.stops, stops_before);
  const auto events = session->takeEvents();
  EXPECT_TRUE(hasStop(events, StopReason::RobotLinkLost));
  EXPECT_EQ(session->counters().link_losses, 1u);
  EXPECT_EQ(session->link().motionState(), MotionState::Fault);
  const SessionInput refused = pushUp(kMouse, 1);
  EXPECT_TRUE(refused.refused);
  EXPECT_EQ(refused.why, "the robot link is lost");
}

TEST_F(SessionRules, HoldsWaitForTheRobotsFirstStateAndStartFromIt) {
  auto link = std::make_unique<FakeRealLink>();
  FakeRealLink& fake_link = *link;
  fake_link.state = LinkState::Waiting;
  fake_link.reported = false;
  ASSERT_EQ(test::errorText(session->attachLink(std::move(link))), "");
  session->placement().placeManually(Eigen::Isometry3d::Identity());
  const SessionInput refused = pushUp(kMouse, 3);
  EXPECT_TRUE(refused.refused);
  EXPECT_EQ(refused.why, "the robot link is waiting: the robot has not reported its joints yet");
  EXPECT_EQ(fake_link.targets, 0);
  EXPECT_EQ(session->counters().refused_frames, 3u);
  // Nor a joint command: the controller would drop it and the next hold start from q.
  std::string why = test::errorText(session->commandJoints(home()));
  EXPECT_NE(why, "");
  EXPECT_EQ(why, "the robot link is waiting: the robot has not reported its joints yet");
  EXPECT_EQ(fake_link.targets, 0);
  // A link that says Connected a cycle before its first state is still waiting to inputs.
  fake_link.state = LinkState::Connected;
  EXPECT_EQ(session->link().robotLinkState(), LinkState::Waiting);
  // The controller answers with the robot somewhere other than the guidance's start.
  JointVector reported = home();
  reported[0] = 0.3;
  reported[2] = 1.2;
  fake_link.joints = reported;
  fake_link.reported = true;
  EXPECT_EQ(session->link().robotLinkState(), LinkState::Connected);
  advance(kCycle);
  pushUp(kMouse, 1);
  EXPECT_LT((session->guidance().joints() - reported).norm(), 1e-12);
  session->release(kMouse);
  pushUp(kMouse, 5);
  EXPECT_GT(fake_link.targets, 0);
  EXPECT_GT((fake_link.last_target - reported).norm(), 1e-4);
  EXPECT_LT((fake_link.last_target - reported).norm(), 0.05) << fake_link.last_target.transpose();
}

TEST_F(SessionRules, AReplayHasControlUntilItEnds) {
  attachSimulated();
  std::string why;
  ASSERT_EQ(test::errorText(session->control().beginReplay()), "");
  EXPECT_EQ(session->control().controller(), kReplayInput);
  const SessionInput mouse = pushUp(kMouse, 2);
  EXPECT_TRUE(mouse.refused);
  EXPECT_EQ(mouse.why, "replay has control; mouse observes");
  why = test::errorText(session->commandJoints(home()));
  EXPECT_NE(why, "");
  EXPECT_EQ(why, "replay has control");
  why = test::errorText(session->control().acquireControl(kHeadset1, /*persistent=*/true));
  EXPECT_EQ(why, "replay has control");
  session->control().endReplay();
  EXPECT_FALSE(session->control().controller().has_value());
  EXPECT_FALSE(pushUp(kMouse, 2).refused);
  // While an input holds, a replay cannot start; once it lets go, it can.
  EXPECT_EQ(test::errorText(session->control().beginReplay()), "mouse holds the robot");
  session->release(kMouse);
  EXPECT_EQ(test::errorText(session->control().beginReplay()), "");
  // endReplay gives back only the replay's own control: a headset's stays.
  session->control().endReplay();
  ASSERT_TRUE(session->control().acquireControl(kHeadset1, /*persistent=*/true));
  EXPECT_EQ(test::errorText(session->control().beginReplay()), "headset 1 has control");
  session->control().endReplay();
  EXPECT_EQ(session->control().controller(), kHeadset1);
  // Detaching the link ends a replay's control with it (the replay streamed through it).
  session->control().releaseControl(kHeadset1);
  ASSERT_EQ(test::errorText(session->control().beginReplay()), "");
  session->detachLink();
  EXPECT_FALSE(session->control().controller().has_value());
}

TEST_F(SessionRules, StopHaltsAndTheNextHoldStartsFromTheRobot) {
  attachSimulated();
  pushUp(kMouse, 30);
  const JointVector targets = session->guidance().joints();
  session->stop();
  EXPECT_TRUE(hasStop(session->takeEvents(), StopReason::StopCommand));
  advance(1.0);
  RobotState state;
  ASSERT_TRUE(session->link().robotState(state));
  EXPECT_GT((state.position - targets).norm(), 1e-4);  // it stopped short
  pushUp(kMouse, 1);
  // The first held frame of the new hold re-synchronised the targets on the stopped robot.
  EXPECT_LT((session->guidance().joints() - state.commanded).norm(), 0.05);
}

TEST_F(SessionRules, HeadsetInputNeedsARegistrationOrManualPlacementForARealRobot) {
  FakeRealLink& link = attachFake();
  ASSERT_TRUE(session->control().acquireControl(kHeadset1, true));
  const SessionInput refused = pushUp(kHeadset1, 3, /*world=*/true);
  EXPECT_TRUE(refused.refused);
  EXPECT_NE(refused.why.find("accept a registration, or place the robot by hand"),
            std::string::npos);
  EXPECT_EQ(link.targets, 0);
  const SessionDrag drag = session->dragInWorld(kHeadset1, Eigen::Isometry3d::Identity(), true);
  EXPECT_TRUE(drag.refused);
  // Manual placement unlocks it; a registration does too.
  session->placement().placeManually(Eigen::Isometry3d::Identity());
  EXPECT_FALSE(pushUp(kHeadset1, 3, true).refused);
  EXPECT_GT(link.targets, 0);
  session->placement().setT_world_base(Eigen::Translation3d(1, 0, 0) *
                                       Eigen::Isometry3d::Identity());
  EXPECT_EQ(session->placement().kind(), Placement::None);
  EXPECT_TRUE(pushUp(kHeadset1, 1, true).refused);
  session->placement().acceptRegistration(
      test::registrationAt(Eigen::Isometry3d::Identity(), "rms 7.9 mm"));
  EXPECT_EQ(session->placement().kind(), Placement::Registered);
  EXPECT_FALSE(pushUp(kHeadset1, 1, true).refused);
}

TEST_F(SessionRules, EveryPlacementChangeIsAnEventForEveryDriver) {
  session->takeEvents();
  auto placementEvents = [&] {
    std::vector<std::string> out;
    for (const SessionEvent& e : session->takeEvents())
      if (e.kind == SessionEvent::Kind::PlacementChanged) out.push_back(e.message);
    return out;
  };
  const Eigen::Isometry3d there(Eigen::Translation3d(1, 0, 0));
  session->placement().acceptRegistration(test::registrationAt(there, "rms 7.9 mm"));
  session->placement().acceptRegistration(
      test::registrationAt(there,
                           "rms 7.1 mm"));  // a new accept, though at the same place
  EXPECT_EQ(placementEvents(), (std::vector<std::string>{"accepted", "accepted"}));
  session->placement().setT_world_base(
      there);  // where it already is: nothing changes, nothing is said
  EXPECT_TRUE(placementEvents().empty());
  EXPECT_EQ(session->placement().kind(), Placement::Registered);
  session->placement().setT_world_base(Eigen::Isometry3d::Identity());
  session->placement().placeManually(there);
  EXPECT_EQ(placementEvents(), (std::vector<std::string>{"none", "manual"}));
  EXPECT_EQ(session->placement().generation(), 4u);  // one per change, whoever reads the events
}

TEST_F(SessionRules, MouseAndJointCommandsNeedNoRegistration) {
  FakeRealLink& link = attachFake();
  EXPECT_FALSE(pushUp(kMouse, 3).refused);
  session->handFrameInBase(kMouse, {clock.now_s(), last_hand, false, -1});
  JointVector q = home();
  q[0] = 0.3;
  std::string why;
  EXPECT_EQ(test::errorText(session->commandJoints(q)), "");
  EXPECT_EQ(link.last_target, q);
}

TEST_F(SessionRules, TheSimulatedRobotNeedsNoRegistration) {
  attachSimulated();
  ASSERT_TRUE(session->control().acquireControl(kHeadset1, true));
  EXPECT_FALSE(pushUp(kHeadset1, 3, true).refused);
}

TEST_F(SessionRules, WorldFramesAreTakenIntoTheBaseFrame) {
  attachSimulated();
  // The same motion in a world where the base stands 1 m away and turned 90° gives the same
  // targets as the base-frame motion.
  const Eigen::Isometry3d T_world_base =
      Eigen::Translation3d(1.0, 0.5, 0.2) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  session->placement().placeManually(T_world_base);
  const int link3 = session->robot().kinematics().frameIndex("link_3");
  const JointVector start = session->guidance().joints();
  Eigen::Vector3d hand = onLink3();
  for (int i = 0; i < 10; ++i) {
    hand.z() += 0.002;
    session->handFrameInWorld(kMouse, {i / 60.0, T_world_base * hand, true, link3});
  }
  const JointVector via_world = session->guidance().joints();
  session->handFrameInBase(kMouse, {1.0, hand, false, link3});
  session->guidance().reset(start);
  hand = onLink3();
  for (int i = 0; i < 10; ++i) {
    hand.z() += 0.002;
    session->handFrameInBase(kMouse, {2 + i / 60.0, hand, true, link3});
  }
  EXPECT_LT((session->guidance().joints() - via_world).norm(), 1e-12);
}

TEST_F(SessionRules, JointCommandsAreRefusedWhileAnInputHolds) {
  attachSimulated();
  pushUp(kMouse, 3);
  std::string why = test::errorText(session->commandJoints(home()));
  EXPECT_NE(why, "");
  EXPECT_EQ(why, "mouse holds the robot");
  JointVector outside = home();
  outside[1] = 10.0;
  session->handFrameInBase(kMouse, {clock.now_s(), last_hand, false, -1});
  why = test::errorText(session->commandJoints(outside));
  EXPECT_NE(why, "");
  EXPECT_EQ(why, "the joints lie outside the limits");
}

TEST_F(SessionRules, JointCommandsAndReplaysAreRefusedWhileAHeadsetHasControlBetweenPinches) {
  attachSimulated();
  ASSERT_TRUE(session->control().acquireControl(kHeadset1, /*persistent=*/true));
  pushUp(kHeadset1, 3);
  session->handFrameInBase(kHeadset1, {clock.now_s(), last_hand, false, -1});  // lets go
  ASSERT_FALSE(session->control().holding());
  ASSERT_EQ(session->control().controller(), kHeadset1);  // a headset keeps control between pinches
  JointVector q = home();
  q[0] = 0.3;
  std::string why = test::errorText(session->commandJoints(q));
  EXPECT_NE(why, "");
  EXPECT_EQ(why, "headset 1 has control");
  EXPECT_EQ(test::errorText(session->control().beginReplay()), "headset 1 has control");
  EXPECT_EQ(session->control().controller(), kHeadset1);
  session->control().releaseControl(kHeadset1);
  EXPECT_EQ(test::errorText(session->commandJoints(q)), "");
}

TEST_F(SessionRules, AReplayIsRefusedBeforeTheRobotReportedItsJoints) {
  FakeRealLink& link = attachFake();
  link.state = LinkState::Waiting;
  link.reported = false;
  EXPECT_EQ(test::errorText(session->control().beginReplay()),
            "the robot link is waiting: the robot has not reported its joints yet");
  EXPECT_FALSE(session->control().controller().has_value());
  link.state = LinkState::Connected;
  link.reported = true;
  EXPECT_EQ(test::errorText(session->control().beginReplay()), "");
}

TEST_F(SessionRules, ARegistrationRestoredFromACellIsUnverifiedUntilAcceptedAgain) {
  FakeRealLink& link = attachFake();
  const Eigen::Isometry3d T(Eigen::Translation3d(1.0, 0.5, 0.0));
  session->placement().restoreRegistration(test::registrationAt(T, "rms 7.9 mm"));
  EXPECT_EQ(session->placement().kind(), Placement::Unverified);
  EXPECT_EQ(std::string(placementName(session->placement().kind())), "unverified");
  EXPECT_TRUE(session->placement().T_world_base().isApprox(T));  // the hologram stands where it was
  ASSERT_TRUE(session->control().acquireControl(kHeadset1, true));
  const SessionInput refused = pushUp(kHeadset1, 3, /*world=*/true);
  EXPECT_TRUE(refused.refused);
  EXPECT_EQ(refused.why,
            "the registration restored from the cell file is unverified (the headset's world "
            "frame is new every session): register and accept again, or place the robot by "
            "hand, before headset input moves the real robot");
  EXPECT_TRUE(session->dragInWorld(kHeadset1, T, true).refused);
  EXPECT_EQ(link.targets, 0);
  session->placement().acceptRegistration(test::registrationAt(T, "rms 7.1 mm"));
  EXPECT_FALSE(pushUp(kHeadset1, 3, true).refused);
  EXPECT_GT(link.targets, 0);
}

TEST_F(SessionRules, TheLeashKeepsAFastDragWithinAQuarterSecondOfTheRobot) {
  attachSimulated();
  const MotionLimits limits =
      MotionLimits::fromModel(session->robot().kinematics(), session->settings().motion);
  // A fast hand: link_3 pulled 4 cm a frame at 60 Hz (2.4 m/s), far faster than the robot.
  const int link3 = session->robot().kinematics().frameIndex("link_3");
  Eigen::Vector3d hand = onLink3();
  double largest_lead = 0;
  for (int i = 0; i < 40; ++i) {
    hand.y() += 0.04;
    session->handFrameInBase(kMouse, {clock.now_s(), hand, true, link3});
    RobotState state;
    ASSERT_TRUE(session->link().robotState(state));
    const JointVector& target = session->guidance().joints();
    for (int j = 0; j < target.size(); ++j) {
      const double lead = std::abs(target[j] - state.commanded[j]) / limits.max_velocity[j];
      largest_lead = std::max(largest_lead, lead);
      ASSERT_LE(lead, 0.25 + 1e-9) << "joint " << j << " at frame " << i;
    }
    advance(1.0 / 60.0);
  }
  EXPECT_GT(largest_lead, 0.2);  // the leash held the target back
  // Let go at once: the robot stops close to where the hologram (the targets) was let go.
  const JointVector ghost = session->guidance().joints();
  session->handFrameInBase(kMouse, {clock.now_s(), hand, false, link3});
  advance(3.0);
  RobotState rest;
  ASSERT_TRUE(session->link().robotState(rest));
  for (int j = 0; j < ghost.size(); ++j)
    EXPECT_LE(std::abs(rest.position[j] - ghost[j]), 0.25 * limits.max_velocity[j] + 1e-6)
        << "joint " << j;
}

TEST_F(SessionRules, AWorldResetStopsAndRefusesHeadsetInputUntilANewPlacement) {
  FakeRealLink& link = attachFake();
  session->placement().placeManually(Eigen::Isometry3d::Identity());
  ASSERT_TRUE(session->control().acquireControl(kHeadset1, true));
  EXPECT_FALSE(pushUp(kHeadset1, 3, /*world=*/true).refused);
  const int stops = link.stops;
  session->placement().worldReset("the head moved 0.40 m in 0.02 s");
  EXPECT_GT(link.stops, stops);  // a smooth stop
  EXPECT_TRUE(hasStop(session->takeEvents(), StopReason::WorldReset));
  EXPECT_EQ(session->placement().kind(), Placement::Stale);
  EXPECT_EQ(std::string(placementName(session->placement().kind())), "stale");
  const SessionInput refused = pushUp(kHeadset1, 2, true);
  EXPECT_TRUE(refused.refused);
  EXPECT_EQ(refused.why,
            "the headset's world frame was reset (the head moved 0.40 m in 0.02 s): register and "
            "accept again, or place the robot by hand, before headset input moves the real "
            "robot");
  // Mouse and joint commands are not in the headset's frame: they go on.
  session->control().releaseControl(kHeadset1);
  EXPECT_FALSE(pushUp(kMouse, 2).refused);
  session->release(kMouse);
  // A new placement unlocks headset input again; a reset without a placement changes nothing.
  session->placement().placeManually(Eigen::Isometry3d::Identity());
  ASSERT_TRUE(session->control().acquireControl(kHeadset1, true));
  EXPECT_FALSE(pushUp(kHeadset1, 2, true).refused);
  session->placement().setT_world_base(Eigen::Isometry3d(Eigen::Translation3d(1, 0, 0)));
  session->placement().worldReset("again");
  EXPECT_EQ(session->placement().kind(), Placement::None);
}

TEST_F(SessionRules, ADriftBeyondTheBoundStopsAndRefusesHeadsetInputUntilANewAccept) {
  FakeRealLink& link = attachFake();
  // Only an accepted registration is judged by the drift watch.
  session->placement().placeManually(Eigen::Isometry3d::Identity());
  session->placement().noteDrift({0.03, 0.0, true}, "ignored");
  EXPECT_EQ(session->placement().kind(), Placement::Manual);
  EXPECT_FALSE(session->placement().lastDrift());
  session->placement().acceptRegistration(
      test::registrationAt(Eigen::Isometry3d::Identity(), "rms 5.0 mm"));
  ASSERT_TRUE(session->control().acquireControl(kHeadset1, true));
  EXPECT_FALSE(pushUp(kHeadset1, 3, /*world=*/true).refused);
  session->takeEvents();
  // Within the bound: recorded, an event, and the hold goes on.
  const int stops = link.stops;
  session->placement().noteDrift({0.002, 0.001, false},
                                 "the spatial map moved 2 mm / 0.1° under the robot");
  EXPECT_EQ(link.stops, stops);
  EXPECT_TRUE(session->control().holding());
  ASSERT_TRUE(session->placement().lastDrift());
  EXPECT_DOUBLE_EQ(session->placement().lastDrift()->translation_m, 0.002);
  auto events = session->takeEvents();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, SessionEvent::Kind::DriftChecked);
  EXPECT_FALSE(hasStop(events, StopReason::Drift));
  EXPECT_FALSE(pushUp(kHeadset1, 2, true).refused);
  // Beyond: a smooth stop with its own reason, the placement stale, headset input refused.
  const std::string moved = "the spatial map moved 31 mm / 0.4° under the robot: register again";
  session->placement().noteDrift({0.031, 0.007, true}, moved);
  EXPECT_GT(link.stops, stops);
  events = session->takeEvents();
  EXPECT_TRUE(hasStop(events, StopReason::Drift));
  EXPECT_EQ(std::string(stopReasonName(StopReason::Drift)), "drift");
  EXPECT_EQ(session->placement().kind(), Placement::Stale);
  EXPECT_EQ(session->placement().staleCause(), StaleCause::Drift);
  EXPECT_EQ(session->counters().drift_stops, 1u);
  EXPECT_EQ(session->counters().world_resets, 0u);
  const SessionInput refused = pushUp(kHeadset1, 2, true);
  EXPECT_TRUE(refused.refused);
  EXPECT_EQ(refused.why, "the registration is stale (" + moved +
                             "): accept a new registration, or place the robot by hand, before "
                             "headset input moves the real robot");
  // A new accept unlocks headset input and starts without a drift figure.
  session->placement().acceptRegistration(
      test::registrationAt(Eigen::Isometry3d::Identity(), "rms 4.0 mm"));
  EXPECT_FALSE(session->placement().lastDrift());
  EXPECT_FALSE(pushUp(kHeadset1, 2, true).refused);
}

TEST_F(SessionRules, TheRecorderTapRecordsTheMotion) {
  attachSimulated();
  RecorderSettings settings;
  settings.period_s = 0.05;
  ASSERT_EQ(test::errorText(session->link().startRecording(settings)), "");
  pushUp(kMouse, 60);  // 1 s
  const auto taught = session->link().stopRecording();
  ASSERT_TRUE(taught);
  EXPECT_GE(taught->size(), 18u);
  EXPECT_LE(taught->size(), 23u);
  EXPECT_FALSE(session->link().recording());
}

TEST(LinkFactory, ParsesSpecsAndNamesBadOnes) {
  EXPECT_EQ(parseLinkSpec("sim").kind, LinkSpec::Kind::Simulated);
  const LinkSpec rsi = parseLinkSpec("rsi::49152");
  EXPECT_EQ(rsi.kind, LinkSpec::Kind::Rsi);
  EXPECT_EQ(rsi.host, "0.0.0.0");
  EXPECT_EQ(rsi.port, 49152);
  EXPECT_EQ(rsi.describe(), "KUKA RSI 0.0.0.0:49152");
  const LinkSpec ros = parseLinkSpec("ros");
  EXPECT_EQ(ros.kind, LinkSpec::Kind::Ros);
  EXPECT_EQ(ros.describe(), "ROS /position_trajectory_controller/command (trajectory)");
  try {
    parseLinkSpec("ros:1");
    FAIL();
  } catch (const LinkSpecError& e) {
    EXPECT_STREQ(e.what(), "--robot must be sim, rsi:HOST:PORT or ros, got 'ros:1'");
  }
  try {
    parseLinkSpec("rsi:127.0.0.1:70000");
    FAIL();
  } catch (const LinkSpecError& e) {
    EXPECT_STREQ(e.what(), "--robot rsi: port '70000' must be 0..65535");
  }
  EXPECT_STREQ(linkStateName(LinkState::Lost), "lost");
}

TEST(LinkFactory, RosNeedsTheBridgeToRegisterItsMaker) {
  // Core has no ROS: without ros_bridge's maker (this test program has none) the kind is refused.
  const auto& kr5 = test::kr5();
  try {
    makeRobotLink(parseLinkSpec("ros"), kr5.kinematics, MotionSettings{});
    FAIL();
  } catch (const LinkSpecError& e) {
    EXPECT_STREQ(e.what(),
                 "--robot ros: this build of HandGuide has no ROS support (built without "
                 "HG_WITH_ROS)");
  }
}

}  // namespace
}  // namespace hg
