// The collision scene every driver runs (core/session/collision_scene.hpp), against independent
// references: the robot's own points are cut out where the robot *reported* it stands (over RSI,
// a controller stand-in far from zeros), the scan follows every placement change to its true
// place (brute-force point-to-mesh distances), and while a new world is being built a command
// into the table is still stopped short of it.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "core/collision/collision_monitor.hpp"
#include "core/link/rsi_controller_sim.hpp"
#include "core/link/rsi_link.hpp"
#include "core/link/simulated_link.hpp"
#include "core/registration/robot_surface.hpp"
#include "core/session/session_runner.hpp"
#include "tests/support/brute_distance.hpp"
#include "tests/support/demo_cell.hpp"
#include "tests/support/error_text.hpp"
#include "tests/support/placements.hpp"
#include "tests/support/registration_truth.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/test_paths.hpp"

namespace hg {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kDeg = M_PI / 180.0;

/// Without the per-cycle check (resolution 0) unless `cycle_field_m` is given; its link samples
/// 2 cm apart (each sample's radius covers the gap: still a lower bound).
CollisionWorldSettings sceneSettings(bool outliers_off, double cycle_field_m = 0.0) {
  CollisionWorldSettings s;
  s.cache_dir = std::filesystem::temp_directory_path() / "hg_collision_scene_test_cache";
  if (outliers_off) s.outlier_radius_m = 0;  // lone points count: the test places single ones
  s.scan_field.resolution_m = cycle_field_m;
  s.cycle_sample_spacing_m = 0.02;  // the links' samples: 1/16 of the default's work
  return s;
}

SessionSettings kr5Settings(const SessionClock* clock = nullptr) {
  SessionSettings settings;
  settings.model_file = test::kr5Urdf();
  settings.clock = clock;
  return settings;
}

/// Steps the runner every 2 ms until `done` or `seconds` of wall time.
template <typename Done>
bool stepUntil(SessionRunner& runner, double seconds, Done done) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (!done()) {
    if (Clock::now() > end) return false;
    runner.step();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

/// A horizontal table of points (2 cm grid) at height z under the home pose's forearm, in the
/// frame it is given in.
std::vector<Eigen::Vector3f> table(double z) {
  std::vector<Eigen::Vector3f> points;
  for (double x = 0.45; x <= 1.2; x += 0.02)
    for (double y = -0.3; y <= 0.3; y += 0.02)
      points.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  return points;
}

std::vector<test::V3> toBase(const std::vector<Eigen::Vector3f>& world,
                             const Eigen::Isometry3d& T_world_base) {
  std::vector<test::V3> out;
  for (const auto& p : world) out.push_back(T_world_base.inverse() * p.cast<double>());
  return out;
}

TEST(CollisionScene, TheRobotsOwnPointsAreCutAtTheJointsTheRobotReportedOverRsi) {
  const auto& kin = test::kr5().kinematics;
  // The controller stands far from zeros: A1 turned 90°, the arm leaning back.
  Eigen::VectorXd reported(6);
  reported << 90 * kDeg, -120 * kDeg, 100 * kDeg, 0, 60 * kDeg, 0;
  ASSERT_TRUE(kin.withinLimits(reported));
  // The scan: the robot's own surface where it stands (every 7th collision-mesh vertex), and
  // one obstacle point on the robot as it would stand at zeros, far from where it is.
  const TriangleMesh own =
      posedRobotMesh(test::kr5().model, kin, reported, RobotGeometry::Collision);
  std::vector<Eigen::Vector3f> scan;
  for (std::size_t i = 0; i < own.vertices.size(); i += 7) scan.push_back(own.vertices[i]);
  const std::size_t own_points = scan.size();
  const test::BruteMesh at_reported = test::bruteMesh(own);
  const TriangleMesh zero =
      posedRobotMesh(test::kr5().model, kin, kin.clampToLimits(Eigen::VectorXd::Zero(6)),
                     RobotGeometry::Collision);
  std::optional<Eigen::Vector3f> obstacle;
  for (const auto& v : zero.vertices)
    if (v.z() > 0.5 && test::pointsDistance({v.cast<double>()}, at_reported) > 0.3) {
      obstacle = v;
      break;
    }
  ASSERT_TRUE(obstacle) << "no point of the zero pose lies 0.3 m from the reported pose";
  scan.push_back(*obstacle);

  Session session(kr5Settings());
  session.guard().setCollisionEnabled(false);  // the test reads the world; no worker queries it
  SessionRunner runner(session, sceneSettings(/*outliers_off=*/true));
  LinkSpec spec;
  spec.kind = LinkSpec::Kind::Rsi;
  spec.host = "127.0.0.1";
  spec.port = 0;
  const Result<RobotLink*> attached = runner.attach(spec, {});
  ASSERT_TRUE(attached) << attached.error().text();
  RobotLink* link = *attached;
  const int port = dynamic_cast<RsiLink*>(link)->port();
  session.placement().placeManually(Eigen::Isometry3d::Identity());
  runner.scene().setScan(scan);
  runner.step();
  // Before the controller's first packet nothing is cut at a guess.
  EXPECT_EQ(runner.scene().status(), CollisionScene::Status::WaitingForJoints);
  EXPECT_EQ(session.guard().collision(), nullptr);

  RsiControllerSimSettings controller;
  controller.port = port;
  controller.duration_s = 0;  // until stopped
  for (int i = 0; i < 6; ++i) controller.start_axes_rad[i] = reported[i];
  std::atomic<bool> stop{false};
  std::thread robot([&] { (void)runRsiControllerSim(controller, &kin, &stop); });
  const bool in_place = stepUntil(runner, 30.0, [&] {
    return runner.scene().status() == CollisionScene::Status::InPlace ||
           runner.scene().status() == CollisionScene::Status::Failed;
  });
  stop = true;
  robot.join();
  ASSERT_TRUE(in_place);
  const auto report = runner.scene().takeReport();
  ASSERT_TRUE(report && report->ok) << (report ? report->error : "no report");
  EXPECT_EQ(report->scan_points, own_points + 1);
  EXPECT_EQ(report->own_points, own_points);  // every point on the robot where it stands
  ASSERT_NE(session.guard().collision(), nullptr);
  EXPECT_EQ(session.guard().collision()->world().scanPoints(),
            1u);  // the obstacle near zeros stays
  runner.detach();
}

/// The stepped simulated KR 5 at home, placed in a world with a table, on a stepped clock.
class SceneOnTheSimulator : public ::testing::Test {
 protected:
  void SetUp() override { start(0.0); }

  /// The session, runner and robot, the scene's per-cycle field at `cycle_field_m` (0: none).
  void start(double cycle_field_m) {
    sim = nullptr;
    runner.reset();
    session = std::make_unique<Session>(kr5Settings());
    runner = std::make_unique<SessionRunner>(*session,
                                             sceneSettings(/*outliers_off=*/false, cycle_field_m));
    LinkFactoryOptions options;
    options.sim_start = test::homePose();
    options.sim_real_time = false;
    const Result<RobotLink*> attached = runner->attach(LinkSpec{}, options);
    ASSERT_TRUE(attached) << attached.error().text();
    sim = dynamic_cast<SimulatedLink*>(*attached);
    ASSERT_NE(sim, nullptr);
    sim->step();
    session->link().syncGuidanceToRobot();
  }

  /// Installs whatever the scene builds for the session as it stands.
  void settleScene() {
    runner->scene().update();
    runner->scene().finishBuild();
    runner->scene().update();
  }

  /// The scene distance the collision world measures at `q` (worker off: the test queries).
  double worldSceneDistance(const Eigen::VectorXd& q) {
    auto& world = const_cast<CollisionWorld&>(session->guard().collision()->world());
    return world.query(q).scene_m;
  }

  std::unique_ptr<Session> session;
  std::unique_ptr<SessionRunner> runner;
  SimulatedLink* sim = nullptr;
};

TEST_F(SceneOnTheSimulator, TheScanFollowsEveryPlacementChangeToItsTruePlace) {
  session->guard().setCollisionEnabled(false);
  const std::vector<Eigen::Vector3f> world_table = table(0.7);
  runner->scene().setScan(world_table);
  settleScene();
  EXPECT_EQ(runner->scene().status(), CollisionScene::Status::WaitingForPlace);
  EXPECT_EQ(session->guard().collision(), nullptr);

  const test::BruteMesh arm = test::posedMovingLinks(test::homePose());
  const Eigen::Isometry3d places[] = {
      Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, -0.15)),  // the table 0.15 m higher
      Eigen::Translation3d(0.1, 0.05, 0.1) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ())};
  session->placement().placeManually(places[0]);
  settleScene();
  ASSERT_EQ(runner->scene().status(), CollisionScene::Status::InPlace);
  EXPECT_NEAR(worldSceneDistance(test::homePose()),
              test::pointsDistance(toBase(world_table, places[0]), arm), 2e-3);
  // A second place, from an accepted registration: the table moves with it.
  session->placement().acceptRegistration(test::registrationAt(places[1], "rms 7.9 mm"));
  settleScene();
  ASSERT_EQ(runner->scene().status(), CollisionScene::Status::InPlace);
  const double there = test::pointsDistance(toBase(world_table, places[1]), arm);
  EXPECT_NEAR(worldSceneDistance(test::homePose()), there, 2e-3);
  EXPECT_GT(std::abs(there - test::pointsDistance(toBase(world_table, places[0]), arm)), 0.01);
  // Withdrawn: the table leaves the world.
  session->placement().setT_world_base(Eigen::Isometry3d(Eigen::Translation3d(5, 0, 0)));
  EXPECT_EQ(session->placement().kind(), Placement::None);
  settleScene();
  EXPECT_EQ(runner->scene().status(), CollisionScene::Status::WaitingForPlace);
  EXPECT_EQ(session->guard().collision()->world().scanPoints(), 0u);
  EXPECT_EQ(worldSceneDistance(test::homePose()), std::numeric_limits<double>::infinity());
}

/// The stop distance of the closest scan pair at `q`, and what the placement's bound added.
PairClearance closestScanPair(const Session& session, const Eigen::VectorXd& q) {
  auto& world = const_cast<CollisionWorld&>(session.guard().collision()->world());
  for (const PairClearance& pair : world.query(q).pairs)
    if (pair.object_b == world.scanObject()) return pair;
  return {};
}

// Issue #27: an accepted registration's 95 % bound widens the stop against the scan by its
// translation plus its rotation times the distance from the base (the pair's link point, an
// independent figure: its norm in the base frame); a manual or restored placement adds none.
TEST_F(SceneOnTheSimulator, OnlyAnAcceptedRegistrationsBoundWidensTheStopAgainstTheScan) {
  session->guard().setCollisionEnabled(false);
  runner->scene().setScan(table(0.7));
  const Eigen::Isometry3d place(Eigen::Translation3d(0.0, 0.0, -0.15));
  const RegistrationFigures figures{-1, -1, 12.0, 0.5};  // 12 mm, 0.5°
  const PlacementBound bound{0.012, 0.5 * kDeg};
  session->placement().acceptRegistration(test::registrationAt(place, "rms 7.9 mm", figures));
  EXPECT_EQ(session->placement().bound(), bound);
  settleScene();
  ASSERT_EQ(runner->scene().status(), CollisionScene::Status::InPlace);
  const PairClearance accepted = closestScanPair(*session, test::homePose());
  ASSERT_GE(accepted.object_a, 0);
  const double lever = accepted.point_a.norm() + accepted.distance_m;
  EXPECT_NEAR(accepted.bound_m, 0.012 + 0.5 * kDeg * lever, 1e-9);
  EXPECT_NEAR(accepted.stop_m, 0.02 + accepted.bound_m, 1e-9);
  EXPECT_NEAR(accepted.slow_down_m, 0.10 + accepted.bound_m, 1e-9);

  session->placement().restoreRegistration(
      test::registrationAt(place, "rms 7.9 mm", figures));  // unverified: kept, not added
  EXPECT_EQ(session->placement().bound(), bound);
  settleScene();
  EXPECT_EQ(closestScanPair(*session, test::homePose()).bound_m, 0.0);
  EXPECT_EQ(closestScanPair(*session, test::homePose()).stop_m, 0.02);

  session->placement().acceptRegistration(test::registrationAt(place, "rms 7.9 mm", figures));
  settleScene();
  EXPECT_GT(closestScanPair(*session, test::homePose()).bound_m, 0.012);
  session->placement().placeManually(place);  // by hand: no bound
  EXPECT_EQ(session->placement().bound(), PlacementBound{});
  settleScene();
  EXPECT_EQ(closestScanPair(*session, test::homePose()).bound_m, 0.0);
  EXPECT_EQ(closestScanPair(*session, test::homePose()).stop_m, 0.02);
}

TEST_F(SceneOnTheSimulator, ACommandIntoTheTableIsStoppedWhileTheSceneIsRebuilt) {
  const std::vector<Eigen::Vector3f> world_table = table(0.7);
  const Eigen::Isometry3d first(Eigen::Translation3d(0, 0, 0));
  runner->scene().setScan(world_table);
  session->placement().placeManually(first);
  settleScene();  // the worker runs on the first world
  ASSERT_EQ(runner->scene().status(), CollisionScene::Status::InPlace);
  // A new accept 1 mm away starts a rebuild; the runner is not stepped until the arm is done,
  // so the new world stays in the making all along and the first one has to guard.
  session->placement().acceptRegistration(
      test::registrationAt(Eigen::Translation3d(0.001, 0, 0) * first, "rms 7.1 mm"));
  runner->scene().update();
  ASSERT_EQ(runner->scene().status(), CollisionScene::Status::Building);
  Eigen::VectorXd into_table = test::homePose();
  into_table[1] += 60 * kDeg;  // A2 forward: the wrist goes down through the table
  std::string why;
  ASSERT_EQ(test::errorText(session->commandJoints(into_table)), "");
  // Real time for the worker thread: 4 ms steps for up to 6 s.
  for (int k = 0; k < 1500; ++k) {
    sim->step();
    session->tick();
    std::this_thread::sleep_for(std::chrono::milliseconds(4));
  }
  RobotState state;
  ASSERT_TRUE(session->link().robotState(state));
  EXPECT_LT(state.position[1], into_table[1] - 0.05) << "the arm went through the table";
  const double clearance =
      test::pointsDistance(toBase(world_table, first), test::posedMovingLinks(state.position));
  const double stop_m = ClearanceSettings{}.scene_stop_m;
  EXPECT_GT(clearance, stop_m - 3e-3);  // the generator stops at the stop distance
  EXPECT_LT(clearance, ClearanceSettings{}.slow_down_m);
  EXPECT_GT(session->counters().collision_stops, 0u);
  runner->scene().finishBuild();
}

/// How far the per-cycle check may lie below the true distance with the tests' 2 cm link samples:
/// twice the field's half cell diagonal (2 × 8.7 mm) plus a sample's covering radius (≤ 1.8 cm).
constexpr double kCycleSlack = 0.04;

/// The closest link-to-scan distance the per-cycle check in the session measures at `q` (the
/// test thread steps the simulated robot, so it is the check's cycle thread); +inf: no pair.
double cycleCheckDistance(const Session& session, const Eigen::VectorXd& q) {
  const auto check = session.guard().collision()->cycleCheck();
  if (!check) return -1.0;
  CycleClearance out;
  check->measure(q, out);
  double closest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < out.count; ++k) closest = std::min(closest, out.pairs[k].distance_m);
  return closest;
}

// Issue #31: the per-cycle check's field is built beside the world. The world is in, motion
// released and a command admitted while the field is still being built; it joins later, at
// 1 cm, as the scene says, and measures this placement's table (a lower bound of the brute-force
// distance, within kCycleSlack of it).
TEST_F(SceneOnTheSimulator, MotionIsAdmittedOnTheWorldBeforeItsPerCycleCheckJoins) {
  start(0.01);
  const std::vector<Eigen::Vector3f> world_table = table(0.7);
  const Eigen::Isometry3d place(Eigen::Translation3d(0.0, 0.0, -0.22));  // 8 cm under the arm
  runner->scene().setScan(world_table);
  session->placement().placeManually(place);
  runner->step();
  EXPECT_EQ(runner->scene().status(), CollisionScene::Status::Building);
  EXPECT_FALSE(session->guard().motionHold().empty()) << "nothing guards the scan yet";
  // The step that installs the world starts the field; it is looked at from the next step on.
  ASSERT_TRUE(stepUntil(
      *runner, 60.0, [&] { return runner->scene().status() != CollisionScene::Status::Building; }));
  ASSERT_EQ(runner->scene().status(), CollisionScene::Status::InPlace);
  EXPECT_EQ(runner->scene().cycleCheckStatus(), CollisionScene::CycleCheckStatus::Building);
  EXPECT_EQ(session->guard().collision()->cycleCheck(), nullptr);
  EXPECT_EQ(session->guard().motionHold(), "");
  Eigen::VectorXd target = test::homePose();
  target[0] += 10 * kDeg;  // A1: along the table, never nearer it
  std::string why;
  ASSERT_EQ(test::errorText(session->commandJoints(target)), "");
  // It moves on the FCL world alone (the worker's snapshot): 4 ms steps until A1 has turned.
  RobotState state;
  for (int k = 0; k < 1500; ++k) {
    sim->step();
    session->tick();
    ASSERT_TRUE(session->link().robotState(state));
    if (state.position[0] > test::homePose()[0] + 1 * kDeg) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(4));
  }
  EXPECT_GT(state.position[0], test::homePose()[0] + 1 * kDeg) << "motion waited for the field";

  ASSERT_TRUE(stepUntil(*runner, 120.0, [&] {
    return runner->scene().cycleCheckStatus() != CollisionScene::CycleCheckStatus::Building;
  }));
  ASSERT_EQ(runner->scene().cycleCheckStatus(), CollisionScene::CycleCheckStatus::Active);
  const auto report = runner->scene().takeCycleCheckReport();
  ASSERT_TRUE(report && report->ok) << (report ? report->error : "no report");
  EXPECT_EQ(describeCycleCheck(*report), "per-cycle scan check on (1 cm field)");
  EXPECT_FALSE(runner->scene().takeCycleCheckReport()) << "said once";
  RecordProperty("cycle_check_build_s", std::to_string(report->build_s));
  ASSERT_TRUE(session->link().robotState(state));
  const double brute =
      test::pointsDistance(toBase(world_table, place), test::posedMovingLinks(state.position));
  ASSERT_LT(brute, 0.12) << "the table should be within the field's range";
  const double field = cycleCheckDistance(*session, state.position);
  EXPECT_LE(field, brute);
  EXPECT_GT(field, brute - kCycleSlack);
}

// Issue #31: a placement change withdraws the per-cycle check in the runner's next step (the
// previous world guards alone until the new one is in) and a new field comes, of the new
// placement; a field still being built when the place changes again is cancelled for the
// newest one.
TEST_F(SceneOnTheSimulator, APlacementChangeDropsThePerCycleCheckAtOnceAndANewOneComes) {
  start(0.01);
  session->guard().setCollisionEnabled(false);  // the test measures; no worker, no motion
  const std::vector<Eigen::Vector3f> world_table = table(0.7);
  const test::BruteMesh arm = test::posedMovingLinks(test::homePose());
  const Eigen::Isometry3d places[] = {Eigen::Isometry3d(Eigen::Translation3d(0, 0, -0.20)),
                                      Eigen::Isometry3d(Eigen::Translation3d(0, 0, -0.19)),
                                      Eigen::Isometry3d(Eigen::Translation3d(0, 0, -0.25))};
  double brute[3];
  for (int i = 0; i < 3; ++i) {
    brute[i] = test::pointsDistance(toBase(world_table, places[i]), arm);
    ASSERT_LT(brute[i], 0.12) << "place " << i << ": the table should be within range";
  }
  const auto active = [&] {
    return stepUntil(*runner, 120.0, [&] {
      return runner->scene().status() == CollisionScene::Status::InPlace &&
             runner->scene().cycleCheckStatus() != CollisionScene::CycleCheckStatus::Building;
    });
  };
  runner->scene().setScan(world_table);
  session->placement().placeManually(places[0]);
  ASSERT_TRUE(active());
  ASSERT_EQ(runner->scene().cycleCheckStatus(), CollisionScene::CycleCheckStatus::Active);
  const auto first = session->guard().collision()->cycleCheck();
  const double first_field = cycleCheckDistance(*session, test::homePose());
  EXPECT_LE(first_field, brute[0]);
  EXPECT_GT(first_field, brute[0] - kCycleSlack);

  session->placement().placeManually(places[1]);
  runner->step();  // the world for places[1] is being built: the old check is gone already
  EXPECT_EQ(runner->scene().status(), CollisionScene::Status::Building);
  EXPECT_NE(runner->scene().cycleCheckStatus(), CollisionScene::CycleCheckStatus::Active);
  EXPECT_EQ(session->guard().collision()->cycleCheck(), nullptr);
  // Once places[1]'s world is in, its field is being built; the place changes again before it
  // is ready: that build is cancelled and the field that joins is places[2]'s.
  ASSERT_TRUE(stepUntil(
      *runner, 60.0, [&] { return runner->scene().status() == CollisionScene::Status::InPlace; }));
  ASSERT_EQ(runner->scene().cycleCheckStatus(), CollisionScene::CycleCheckStatus::Building);
  session->placement().placeManually(places[2]);
  runner->step();
  EXPECT_EQ(session->guard().collision()->cycleCheck(), nullptr);
  ASSERT_TRUE(active());
  ASSERT_EQ(runner->scene().cycleCheckStatus(), CollisionScene::CycleCheckStatus::Active);
  const auto last = session->guard().collision()->cycleCheck();
  EXPECT_NE(last, first);
  const double last_field = cycleCheckDistance(*session, test::homePose());
  EXPECT_LE(last_field, brute[2]);
  EXPECT_GT(last_field, brute[2] - kCycleSlack);
  EXPECT_GT(first_field, brute[2]) << "the first place's field would not do for the last";
  // Cleared scan: withdrawn at once, before any step.
  runner->scene().clearScan();
  EXPECT_EQ(session->guard().collision()->cycleCheck(), nullptr);
  EXPECT_EQ(runner->scene().cycleCheckStatus(), CollisionScene::CycleCheckStatus::Off);
}

}  // namespace
}  // namespace hg
