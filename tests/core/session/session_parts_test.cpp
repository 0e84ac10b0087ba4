// The Session's parts built alone, without a Session: the event queue, the placement keeper and
// the guard, each given only what it needs (a clock, the queue, plain functions for the rest).
// The stops they ask for, the events they say and the operator they pose are checked against
// the rules in session.hpp and an independent transform of the tracked points.
#include <gtest/gtest.h>

#include "core/motion/clearance_feed.hpp"
#include "core/session/placement_keeper.hpp"
#include "core/session/session_events.hpp"
#include "core/session/session_guard.hpp"
#include "tests/support/placements.hpp"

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

}  // namespace
}  // namespace hg
