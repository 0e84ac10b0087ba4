// Session::switchRobot() between the bundled KR 5 and the 7-joint test arm (tests/data/robots):
// the events it says, exactly; the session afterwards as a new one would be (no link, nobody in
// control, no placement, guidance for the new chain); the collision world rebuilt for the new
// chain against a brute-force distance, a build for the old robot never installed; a refused
// switch changes nothing.
#include <gtest/gtest.h>

#include "core/collision/collision_monitor.hpp"
#include "core/link/simulated_link.hpp"
#include "core/session/session_runner.hpp"
#include "core/trajectory/recorder.hpp"
#include "tests/support/brute_distance.hpp"
#include "tests/support/error_text.hpp"
#include "tests/support/placements.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/test_paths.hpp"

namespace hg {
namespace {

constexpr double kCycle = 0.004;
const InputId kMouse{InputKind::Mouse, 0};
const InputId kHeadset1{InputKind::Headset, 1};

std::filesystem::path sevenDofUrdf() { return test::dataDir() / "robots" / "seven_dof.urdf"; }

SessionSettings settingsFor(const std::filesystem::path& model, const SessionClock* clock) {
  SessionSettings settings;
  settings.model_file = model;
  settings.clock = clock;
  return settings;
}

std::shared_ptr<const SessionRobot> load(const std::filesystem::path& model) {
  Result<std::shared_ptr<const SessionRobot>> robot = loadSessionRobot(settingsFor(model, nullptr));
  EXPECT_TRUE(robot) << robot.error().text();
  return robot ? *robot : nullptr;
}

struct Said {
  SessionEvent::Kind kind;
  std::string message;
  std::optional<InputId> origin;
  bool operator==(const Said&) const = default;
};

std::vector<Said> said(const std::vector<SessionEvent>& events) {
  std::vector<Said> out;
  for (const SessionEvent& e : events) out.push_back({e.kind, e.message, e.origin});
  return out;
}

/// The moving links' collision geometry of `robot` at q (base frame), the reference the
/// collision world's scene distance is checked against.
test::BruteMesh posedMovingLinks(const SessionRobot& robot, const Eigen::VectorXd& q) {
  const KinematicModel& kin = robot.kinematics();
  KinematicData data(kin);
  forwardKinematics(kin, data, q);
  test::BruteMesh out;
  for (const Link& link : robot.model().links) {
    const int frame = kin.frameIndex(link.name);
    bool moves = false;
    for (int i = 0; frame >= 0 && i < kin.dof(); ++i) moves = moves || kin.moves[i][frame];
    if (!moves) continue;
    for (const LinkGeometry& part : link.collisions) {
      const test::BruteMesh posed =
          test::bruteMesh(part.mesh, data.T_base_link[frame] * part.T_link_geometry);
      out.triangles.insert(out.triangles.end(), posed.triangles.begin(), posed.triangles.end());
      out.centres.insert(out.centres.end(), posed.centres.begin(), posed.centres.end());
      out.radii.insert(out.radii.end(), posed.radii.begin(), posed.radii.end());
    }
  }
  return out;
}

class SwitchRobot : public ::testing::Test {
 protected:
  void SetUp() override {
    kr5 = load(test::kr5Urdf());
    seven = load(sevenDofUrdf());
    ASSERT_TRUE(kr5 && seven);
    session = std::make_unique<Session>(kr5, settingsFor(test::kr5Urdf(), &clock));
  }

  /// A stepped simulated robot for the session's robot, at `start`.
  SimulatedLink& attachSimulated(const JointVector& start) {
    SimulatedLinkSettings s;
    s.real_time = false;
    s.initial_joints = start;
    auto link = std::make_unique<SimulatedLink>(session->robot().kinematics(), s);
    sim = link.get();
    EXPECT_EQ(test::errorText(session->attachLink(std::move(link))), "");
    advance(0.02);
    session->link().syncGuidanceToRobot();
    return *sim;
  }

  void advance(double seconds) {
    for (long i = std::lround(seconds / kCycle); i > 0; --i) {
      clock.advance(kCycle);
      if (sim) sim->step();
      session->tick();
    }
  }

  /// Held mouse frames pushing the KR 5's link_3 up by 2 mm a frame at 60 Hz.
  void pushLink3Up(int frames) {
    const int link3 = session->robot().kinematics().frameIndex("link_3");
    Eigen::Vector3d hand =
        session->guidance().kinematics().T_base_link[link3] * Eigen::Vector3d(0.2, 0.05, 0.1);
    for (int i = 0; i < frames; ++i) {
      hand.z() += 0.002;
      ASSERT_FALSE(session->handFrameInBase(kMouse, {clock.now_s(), hand, true, link3}).refused);
      advance(1.0 / 60.0);
    }
  }

  ManualSessionClock clock;
  std::shared_ptr<const SessionRobot> kr5, seven;
  std::unique_ptr<Session> session;
  SimulatedLink* sim = nullptr;
};

TEST_F(SwitchRobot, AGuidedRobotStopsHandsBackDetachesAndTheSessionStartsAfresh) {
  attachSimulated(test::kr5Home());
  session->placement().acceptRegistration(
      test::registrationAt(Eigen::Isometry3d(Eigen::Translation3d(1, 2, 0)), "rms 4.0 mm",
                           {-1, -1, 10.0, 0.01 * 180.0 / M_PI}));  // 0.01 m, 0.01 rad
  pushLink3Up(10);
  ASSERT_TRUE(session->control().holding());
  session->takeEvents();

  sim = nullptr;  // the session drops it
  ASSERT_TRUE(session->switchRobot(seven));
  const std::vector<Said> expected = {
      {SessionEvent::Kind::Stopped, "stop", std::nullopt},
      {SessionEvent::Kind::ControlReleased, "mouse", kMouse},
      {SessionEvent::Kind::RobotLinkChanged, "disconnected: the robot was switched", std::nullopt},
      {SessionEvent::Kind::PlacementChanged, "none", std::nullopt},
      {SessionEvent::Kind::RobotChanged, "seven_dof_test_arm (7 joints)", std::nullopt}};
  EXPECT_EQ(said(session->takeEvents()), expected);

  EXPECT_EQ(&session->robot(), seven.get());
  EXPECT_EQ(session->settings().model_file, sevenDofUrdf());
  EXPECT_EQ(session->settings().tip_link, "tcp");
  EXPECT_FALSE(session->link().hasLink());
  EXPECT_EQ(session->link().robotLinkState(), LinkState::Disconnected);
  EXPECT_FALSE(session->control().controller());
  EXPECT_FALSE(session->control().holding());
  EXPECT_EQ(session->placement().kind(), Placement::None);
  EXPECT_TRUE(session->placement().T_world_base().isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_EQ(session->placement().bound(), PlacementBound{});
  EXPECT_EQ(session->placement().registrationQuality(), "");
  EXPECT_EQ(session->guard().collision(), nullptr);
  EXPECT_EQ(session->guidance().joints().size(), 7);

  // The new chain is driven: a 7-joint command reaches a robot of 7 joints within its limits.
  attachSimulated(JointVector::Zero(7));
  JointVector q(7);
  q << 0.4, -0.3, 0.2, 0.5, -0.2, 0.3, 0.1;
  ASSERT_TRUE(seven->kinematics().withinLimits(q));
  ASSERT_EQ(test::errorText(session->commandJoints(q)), "");
  advance(4.0);
  RobotState state;
  ASSERT_TRUE(session->link().robotState(state));
  EXPECT_LT((state.position - q).cwiseAbs().maxCoeff(), 1e-4);
  const Result<void> six = session->commandJoints(test::kr5Home());  // not this robot's
  ASSERT_FALSE(six);
  EXPECT_EQ(six.error().kind, ErrorKind::InvalidArgument);
  EXPECT_EQ(six.error().text(), "the joints lie outside the limits");

  // And back: the KR 5 again, with its home pose.
  sim = nullptr;
  ASSERT_TRUE(session->switchRobot(kr5));
  EXPECT_EQ(session->robot().kinematics().dof(), 6);
  attachSimulated(test::kr5Home());
  EXPECT_EQ(test::errorText(session->commandJoints(test::kr5Home())), "");
}

TEST_F(SwitchRobot, AHeadsetsControlIsGivenBackAndNothingElseIsSaidWithoutALink) {
  ASSERT_TRUE(session->control().acquireControl(kHeadset1, /*persistent=*/true));
  session->takeEvents();
  ASSERT_TRUE(session->switchRobot(seven));
  const std::vector<Said> expected = {
      {SessionEvent::Kind::ControlReleased, "headset 1", kHeadset1},
      {SessionEvent::Kind::RobotChanged, "seven_dof_test_arm (7 joints)", std::nullopt}};
  EXPECT_EQ(said(session->takeEvents()), expected);
  EXPECT_FALSE(session->control().controller());
}

TEST_F(SwitchRobot, ARefusedSwitchLeavesEverythingAsItWas) {
  attachSimulated(test::kr5Home());
  const Eigen::Isometry3d place(Eigen::Translation3d(1, 2, 0));
  session->placement().placeManually(place);
  ASSERT_EQ(test::errorText(session->link().startRecording(RecorderSettings{})), "");
  session->takeEvents();
  const std::uint64_t generation = session->placement().generation();

  const auto expectUnchanged = [&] {
    EXPECT_EQ(&session->robot(), kr5.get());
    EXPECT_EQ(session->settings().model_file, test::kr5Urdf());
    EXPECT_EQ(session->link().get(), sim);
    EXPECT_EQ(session->placement().kind(), Placement::Manual);
    EXPECT_TRUE(session->placement().T_world_base().isApprox(place));
    EXPECT_EQ(session->placement().generation(), generation);
    EXPECT_EQ(session->guidance().joints().size(), 6);
    EXPECT_TRUE(session->takeEvents().empty());
  };

  Result<void> refused = session->switchRobot(seven);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().kind, ErrorKind::Refused);
  EXPECT_EQ(refused.error().text(),
            "robot: a recording is running: stop it before switching the robot (its waypoints "
            "are the current robot's joints)");
  expectUnchanged();
  EXPECT_TRUE(session->link().recording());
  ASSERT_TRUE(session->link().stopRecording());

  ASSERT_EQ(test::errorText(session->control().beginReplay()), "");
  session->takeEvents();
  refused = session->switchRobot(seven);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().text(),
            "robot: a replay has control: end it before switching the robot");
  expectUnchanged();
  EXPECT_TRUE(session->control().controller() == kReplayInput);
  const Result<void> joints = session->commandJoints(test::kr5Home());
  ASSERT_FALSE(joints);
  EXPECT_EQ(joints.error().kind, ErrorKind::Refused);
  EXPECT_EQ(joints.error().text(), "replay has control");
  session->control().endReplay();
  session->takeEvents();

  refused = session->switchRobot(nullptr);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().kind, ErrorKind::InvalidArgument);
  EXPECT_EQ(refused.error().text(), "robot: there is no robot to switch to");
  expectUnchanged();
}

TEST(SwitchRobotLoad, AModelThatCannotBeLoadedIsAnErrorNamingTheFile) {
  const std::filesystem::path missing = test::dataDir() / "robots" / "no_such_robot.urdf";
  const Result<std::shared_ptr<const SessionRobot>> robot =
      loadSessionRobot(settingsFor(missing, nullptr));
  ASSERT_FALSE(robot);
  EXPECT_EQ(robot.error().kind, ErrorKind::Parse);
  EXPECT_EQ(robot.error().where, missing.string());
  SessionSettings bad_tip = settingsFor(sevenDofUrdf(), nullptr);
  bad_tip.tip_link = "link_6";  // the KR 5's, not this arm's
  const Result<std::shared_ptr<const SessionRobot>> no_tip = loadSessionRobot(bad_tip);
  ASSERT_FALSE(no_tip);
  EXPECT_EQ(no_tip.error().where, sevenDofUrdf().string());
}

/// A table of points (2 cm grid) at height z, in the frame it is given in.
std::vector<Eigen::Vector3f> table(double z) {
  std::vector<Eigen::Vector3f> points;
  for (double x = 0.2; x <= 1.0; x += 0.02)
    for (double y = -0.3; y <= 0.3; y += 0.02)
      points.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  return points;
}

TEST_F(SwitchRobot, TheCollisionWorldIsRebuiltForTheNewChainAndAnOldBuildNeverInstalled) {
  CollisionWorldSettings scene_settings;
  scene_settings.cache_dir = std::filesystem::temp_directory_path() / "hg_switch_robot_test_cache";
  scene_settings.scan_field.resolution_m = 0.0;  // no per-cycle field: the world alone
  SessionRunner runner(*session, scene_settings);
  session->guard().setCollisionEnabled(false);  // the test queries the world itself
  const auto settle = [&runner] {
    runner.scene().update();
    runner.scene().finishBuild();
    runner.scene().update();
  };
  const std::vector<Eigen::Vector3f> world_table = table(0.9);
  runner.scene().setScan(world_table);
  attachSimulated(test::kr5Home());
  const Eigen::Isometry3d place(Eigen::Translation3d(0.0, 0.0, -0.1));
  session->placement().placeManually(place);
  settle();
  ASSERT_EQ(runner.scene().status(), CollisionScene::Status::InPlace);
  ASSERT_NE(session->guard().collision(), nullptr);

  // A build for the KR 5 under way when the robot is switched: it never guards the new robot.
  session->placement().placeManually(Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, -0.2)));
  runner.scene().update();
  ASSERT_EQ(runner.scene().status(), CollisionScene::Status::Building);
  sim = nullptr;
  ASSERT_TRUE(session->switchRobot(seven));
  settle();
  EXPECT_EQ(runner.scene().status(), CollisionScene::Status::WaitingForPlace);
  EXPECT_EQ(session->guard().collision(), nullptr);

  attachSimulated(JointVector::Zero(7));
  session->placement().placeManually(place);
  settle();
  ASSERT_EQ(runner.scene().status(), CollisionScene::Status::InPlace);
  ASSERT_NE(session->guard().collision(), nullptr);
  const CollisionWorld& world = session->guard().collision()->world();
  std::vector<std::string> links;
  for (int i = 0; i < world.linkObjects(); ++i) links.push_back(world.objectName(i));
  const std::vector<std::string> arm_links = {"world_base", "l1", "l2", "l3",
                                              "l4",         "l5", "l6", "l7"};
  EXPECT_EQ(links, arm_links);
  std::vector<test::V3> table_base;
  for (const Eigen::Vector3f& p : world_table)
    table_base.push_back(place.inverse() * p.cast<double>());
  const Eigen::VectorXd zeros = Eigen::VectorXd::Zero(7);
  auto& queried = const_cast<CollisionWorld&>(world);
  EXPECT_NEAR(queried.query(zeros).scene_m,
              test::pointsDistance(table_base, posedMovingLinks(*seven, zeros)), 2e-3);
}

}  // namespace
}  // namespace hg
