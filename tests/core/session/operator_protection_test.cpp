// Operator protection (core/collision/operator_obstacles.hpp, SessionGuard::trackOperator) on the
// stepped simulated KR 5 and a stepped clock, against brute-force distances from the head
// sphere's centre to the posed collision meshes: a joint command that swings the arm through
// the head stops 0.5 m short of it, resumes once the head moves away or goes silent; while a
// headset guides link_3, the other links stop 0.1 m from the head.
#include <regex>

#include "tests/core/session/operator_fixture.hpp"
#include "tests/support/error_text.hpp"

namespace hg {
namespace {

using namespace operator_test;

// The head stands in the path link_3 (the elbow) sweeps at A1 = 30°; the command swings the
// reaching arm from A1 = −60° to +60°.
// The body is left out here: standing where the elbow passes, 0.5 m from the base column is out
// of reach, and the body would (rightly) hold the arm from the start.
TEST_F(OperatorProtection, ACommandThroughTheHeadStopsHalfAMetreShortAndResumesWhenItMovesAway) {
  const Eigen::Vector3d in_path = inLink3sPath(reachingOut(30 * kDeg));
  ASSERT_LT(headDistance(posedLinks(reachingOut(30 * kDeg)).at("link_3"), in_path), 0.0);
  start(reachingOut(-60 * kDeg), in_path, /*with_body=*/false);
  std::string why;
  ASSERT_EQ(test::errorText(session->commandJoints(reachingOut(60 * kDeg))), "");
  advance(6.0);
  // Stopped short: the arm never came within 0.5 m of the head sphere or the body.
  EXPECT_GE(closest_any, 0.5);
  EXPECT_LT(closest_any, 0.56) << "stopped much earlier than needed";
  EXPECT_LT(a1(), 30 * kDeg);
  const std::vector<std::string> stops = stopMessages();
  ASSERT_EQ(stops.size(), 1u) << "one stop, reported once";
  // "stopped: link_4 0.50 m from the operator's head": the link and the measured distance.
  std::smatch m;
  ASSERT_TRUE(std::regex_match(stops[0], m,
                               std::regex("stopped: (link_[1-6]) (0\\.[0-9]{2}) m from the "
                                          "operator's (head|body)")))
      << stops[0];
  if (m[3] == "head") {
    RobotState state;
    ASSERT_TRUE(session->link().robotState(state));
    EXPECT_NEAR(std::stod(m[2]), headDistance(posedLinks(state.position).at(m[1]), *head), 0.02);
  }
  // The head steps out of the way (3 m behind the robot): the command resumes and finishes.
  head = Eigen::Vector3d(-3.0, 0.0, 1.7);
  advance(10.0);
  EXPECT_NEAR(a1(), 60 * kDeg, 1e-3);
  EXPECT_TRUE(session->link().settled());
}

TEST_F(OperatorProtection, AHeadThatGoesSilentIsDroppedAndTheMotionResumes) {
  start(reachingOut(-60 * kDeg), inLink3sPath(reachingOut(30 * kDeg)), /*with_body=*/false);
  std::string why;
  ASSERT_EQ(test::errorText(session->commandJoints(reachingOut(60 * kDeg))), "");
  advance(6.0);
  const double stopped_at = a1();
  ASSERT_LT(stopped_at, 30 * kDeg);
  ASSERT_TRUE(session->guard().operatorObstacles().head);
  // No head message from now on: still an obstacle for 0.2 s, then dropped.
  head.reset();
  advance(0.16);
  EXPECT_TRUE(session->guard().operatorObstacles().head);
  EXPECT_NEAR(a1(), stopped_at, 1e-6) << "moved while the head was still fresh";
  advance(0.08);
  EXPECT_FALSE(session->guard().operatorObstacles().head);
  advance(10.0);
  EXPECT_NEAR(a1(), 60 * kDeg, 1e-3);
}

TEST_F(OperatorProtection, WhileAHeadsetGuidesLink3TheOtherLinksStopATenthOfAMetreFromTheHead) {
  // The head where the wrist passes when link_3 is pushed round by A1 = −40° (KUKA's A1 turns
  // clockwise seen from above), at the wrist's height: link_3 (guided) is exempt, the wrist
  // is not. The body stands below, 0.8 m out.
  const Eigen::VectorXd there = withA1(-40 * kDeg);
  const auto links_there = posedLinks(there);
  const test::BruteMesh& wrist = links_there.at("link_5");
  Eigen::Vector3d wrist_centre = Eigen::Vector3d::Zero();
  for (const auto& t : wrist.triangles) wrist_centre += t[0] + t[1] + t[2];
  wrist_centre /= 3.0 * static_cast<double>(wrist.triangles.size());
  start(test::homePose(), wrist_centre, /*with_body=*/true);
  ASSERT_TRUE(session->control().acquireControl(kHeadset, /*persistent=*/true));
  const int link3 = session->robot().kinematics().frameIndex("link_3");
  // The hand takes link_3 and pushes it round the base axis at 0.3 m/s, 50 frames a second.
  Eigen::Vector3d hand = link3Centre(test::homePose());
  const double radius = std::hypot(hand.x(), hand.y());
  double angle = std::atan2(hand.y(), hand.x());
  double hand_to_guided = INFINITY;
  for (int frame = 0; frame < 200; ++frame) {
    const HandFrame f{clock.now_s(), hand, true, link3};
    const SessionInput out = session->handFrameInWorld(kHeadset, f);
    ASSERT_FALSE(out.refused) << out.why;
    advance(0.02, "link_3");
    RobotState state;
    ASSERT_TRUE(session->link().robotState(state));
    hand_to_guided = std::min(
        hand_to_guided, test::pointsDistance({hand}, posedLinks(state.position).at("link_3")));
    angle += 0.3 * 0.02 / radius;
    hand.x() = radius * std::cos(angle);
    hand.y() = radius * std::sin(angle);
  }
  EXPECT_LT(hand_to_guided, 0.1) << "the guiding hand is no obstacle to the link it guides";
  EXPECT_LT(a1(), -10 * kDeg) << "the push moved the arm";
  EXPECT_GT(a1(), -40 * kDeg) << "the wrist went through the head";
  EXPECT_GE(closest_other, 0.1);
  EXPECT_LT(closest_other, 0.2) << "stopped with the guidance distances, not the remote ones";
  bool head_stop = false;
  for (const std::string& m : stopMessages())
    head_stop = head_stop || m.find("from the operator's head") != std::string::npos;
  EXPECT_TRUE(head_stop);
}

TEST_F(OperatorProtection, WithoutAPlaceTheOperatorCannotBePosedAndTheSessionSaysSoOnce) {
  makeSession(/*with_body=*/true);
  LinkFactoryOptions options;
  options.sim_start = test::homePose();
  options.sim_real_time = false;
  const Result<RobotLink*> attached = runner->attach(LinkSpec{}, options);
  ASSERT_TRUE(attached) << attached.error().text();
  sim = dynamic_cast<SimulatedLink*>(*attached);
  ASSERT_NE(sim, nullptr);
  for (int i = 0; i < 20; ++i) {
    session->guard().trackOperator(OperatorPart::Head, Eigen::Vector3d(1.0, 0.0, 1.7));
    clock.advance(0.02);
    session->tick();
  }
  int said = 0;
  for (const SessionEvent& e : session->takeEvents())
    if (e.kind == SessionEvent::Kind::OperatorUnprotected) {
      ++said;
      EXPECT_EQ(e.message,
                "the operator is not protected: the robot has no place in the headset's world "
                "yet, so their head and hands cannot be placed around it (accept a registration "
                "or place the robot)");
    }
  EXPECT_EQ(said, 1);
  EXPECT_FALSE(session->guard().operatorObstacles().head);
  // Placed: the head is posed in the base frame (the base 2 m along world x).
  session->placement().placeManually(Eigen::Isometry3d(Eigen::Translation3d(2.0, 0.0, 0.0)));
  session->guard().trackOperator(OperatorPart::Head, Eigen::Vector3d(1.0, 0.0, 1.7));
  ASSERT_TRUE(session->guard().operatorObstacles().head);
  EXPECT_TRUE(session->guard().operatorObstacles().head->isApprox(Eigen::Vector3d(-1.0, 0.0, 1.7)));
  // The body reaches from below the head sphere down to the floor (world z = 0).
  ASSERT_TRUE(session->guard().operatorObstacles().body_bottom);
  EXPECT_NEAR(session->guard().operatorObstacles().body_bottom->z(), 0.2, 1e-12);
  EXPECT_NEAR(session->guard().operatorObstacles().body_top->z(), 1.7 - 0.15 - 0.2, 1e-12);
  // A world reset makes the placement stale: the head leaves, said once more.
  session->placement().worldReset("the head moved 0.6 m in 0.02 s");
  session->guard().trackOperator(OperatorPart::Head, Eigen::Vector3d(1.0, 0.0, 1.7));
  session->tick();
  EXPECT_FALSE(session->guard().operatorObstacles().head);
  said = 0;
  for (const SessionEvent& e : session->takeEvents())
    if (e.kind == SessionEvent::Kind::OperatorUnprotected) {
      ++said;
      EXPECT_NE(e.message.find("world frame was reset"), std::string::npos) << e.message;
    }
  EXPECT_EQ(said, 1);
}

}  // namespace
}  // namespace hg
