// The motion layer with the collision worker on the demo cell (the demo scan registered at its
// true pose): no generator limit breaks while the speed is scaled, no link comes within its stop
// distance — checked by brute force on the posed collision meshes against the raw scan points —
// and backing out is free.
#include <gtest/gtest.h>

#include <random>

#include "core/collision/collision_monitor.hpp"
#include "core/motion/motion_controller.hpp"
#include "core/registration/robot_surface.hpp"
#include "core/registration/scan_io.hpp"
#include "tests/support/demo_cell.hpp"
#include "tests/support/registration_truth.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/test_paths.hpp"

namespace hg {
namespace {

using test::bruteClearance;
using test::demoCell;

/// A controller with the collision worker run synchronously every 5 cycles (50 Hz).
struct GuardedArm {
  /// The demo scan at its true place, or `scan_base` (base frame) with `world_settings`.
  explicit GuardedArm(const std::vector<Eigen::Vector3f>& scan_base = demoCell().points,
                      CollisionWorldSettings world_settings = {}) {
    world_settings.cache_dir = std::filesystem::temp_directory_path() / "hg_collision_test_cache";
    auto world =
        std::make_unique<CollisionWorld>(test::kr5().model, test::kr5().kinematics, world_settings);
    world->setScan(scan_base, test::homePose());
    settings.clearance = feed;
    monitor = std::make_unique<CollisionMonitor>(std::move(world), feed);
    limits = MotionLimits::fromModel(test::kr5().kinematics, settings);
    controller = std::make_unique<MotionController>(test::kr5().kinematics, limits, settings);
    controller->reset(test::homePose());
    monitor->updateNow();
  }

  /// One cycle, checking every generator limit; the worker every 5th.
  void step() {
    const JointVector v0 = controller->velocity(), a0 = controller->acceleration();
    controller->step();
    ++cycles;
    const JointVector& q = controller->position();
    const JointVector& v = controller->velocity();
    const JointVector& a = controller->acceleration();
    for (int i = 0; i < q.size(); ++i) {
      ASSERT_GE(q[i], limits.lower[i] - 1e-9);
      ASSERT_LE(q[i], limits.upper[i] + 1e-9);
      ASSERT_LE(std::abs(v[i]), limits.max_velocity[i] * (1 + 1e-9)) << "joint " << i;
      ASSERT_LE(std::abs(a[i]), limits.max_acceleration[i] * (1 + 1e-9)) << "joint " << i;
      ASSERT_LE(std::abs(a[i] - a0[i]), limits.max_jerk[i] * settings.cycle_s * (1 + 1e-9) + 1e-12)
          << "joint " << i;
    }
    (void)v0;
    if (cycles % 5 == 0) {
      monitor->updateNow();
      const ClearanceReport report = monitor->latest();
      min_scene = std::min(min_scene, report.scene_m);
      min_self = std::min(min_self, report.self_m);
    }
  }

  /// Steps until the generator rests (reached or blocked) or `max_cycles` pass.
  void run(int max_cycles) {
    for (int k = 0; k < max_cycles; ++k) {
      step();
      if (::testing::Test::HasFatalFailure()) return;
      if (controller->velocity().cwiseAbs().maxCoeff() < 1e-9 && k > 10) return;
    }
  }

  std::shared_ptr<ClearanceFeed> feed = std::make_shared<ClearanceFeed>();
  MotionSettings settings;
  MotionLimits limits;
  std::unique_ptr<CollisionMonitor> monitor;
  std::unique_ptr<MotionController> controller;
  long cycles = 0;
  double min_scene = INFINITY, min_self = INFINITY;
};

TEST(GuardedMotion, PushingTheForearmIntoTheTableStopsShortAndBackingOutIsFree) {
  GuardedArm arm;
  // Over the table (+y in the base frame): the arm swung by −90°.
  Eigen::VectorXd over = test::homePose();
  over[0] = -M_PI / 2;
  arm.controller->setTarget(over);
  arm.run(5000);
  ASSERT_FALSE(HasFatalFailure());
  ASSERT_LT((Eigen::VectorXd(arm.controller->position()) - over).cwiseAbs().maxCoeff(), 1e-5)
      << describePair(arm.monitor->world(), arm.feed->lastStop().object_a,
                      arm.feed->lastStop().object_b, arm.feed->lastStop().distance_m);
  const std::uint64_t stops_before = arm.feed->stops();
  // Down into the table top (0.75 m high): A2 forward lowers the wrist to 0.67 m.
  Eigen::VectorXd into = over;
  into[1] = -1.0;
  arm.controller->setTarget(into);
  std::vector<Eigen::VectorXd> path;
  for (int k = 0; k < 6000; ++k) {
    arm.step();
    ASSERT_FALSE(HasFatalFailure());
    if (k % 250 == 0) path.push_back(arm.controller->position());
  }
  const Eigen::VectorXd stopped = arm.controller->position();
  EXPECT_GT((stopped - into).cwiseAbs().maxCoeff(), 0.02) << "it must not reach the target";
  EXPECT_GT(arm.feed->stops(), stops_before);
  const ClearanceVerdict blocked = arm.feed->lastStop();
  EXPECT_EQ(arm.monitor->world().objectName(blocked.object_b), "scan");
  const double clearance = bruteClearance(stopped);
  EXPECT_GE(clearance, 0.02);
  EXPECT_LT(clearance, 0.05) << "it should slow down, not stop far away";
  for (const Eigen::VectorXd& q : path) EXPECT_GE(bruteClearance(q), 0.02);
  EXPECT_GE(arm.min_scene, 0.02);
  // Backing out: straight back up, at full speed again.
  arm.controller->setTarget(over);
  arm.run(5000);
  ASSERT_FALSE(HasFatalFailure());
  EXPECT_LT((Eigen::VectorXd(arm.controller->position()) - over).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_DOUBLE_EQ(arm.feed->readVerdict().scale, 1.0);
}

/// The demo scan as a registration off by (t, θ) would place it for an arm pushed down onto
/// the table top: lowered by t and turned by θ about the base's x axis the way that sinks the
/// table (a turn by θ about x lifts points at +y by θ·y), so the arm believes the table top
/// lower than it is by t + θ·|y|.
std::vector<Eigen::Vector3f> misplacedScan(double t_m, double theta_rad) {
  double table_y = 0.0;  // which side of the base the table top (0.75 m) lies on
  for (const Eigen::Vector3d& p : demoCell().obstacles)
    if (std::abs(p.z() - 0.75) < 0.05) table_y += p.y();
  Eigen::Isometry3f error = Eigen::Isometry3f::Identity();
  error.translation() = Eigen::Vector3f(0.0f, 0.0f, static_cast<float>(-t_m));
  error.linear() = Eigen::AngleAxisf(static_cast<float>(-std::copysign(theta_rad, table_y)),
                                     Eigen::Vector3f::UnitX())
                       .toRotationMatrix();
  std::vector<Eigen::Vector3f> out;
  for (const Eigen::Vector3f& p : demoCell().points) out.push_back(error * p);
  return out;
}

/// Pushes the forearm down onto the table (as the test above) and returns where it stopped.
Eigen::VectorXd pushOntoTheTable(GuardedArm& arm) {
  Eigen::VectorXd over = test::homePose();
  over[0] = -M_PI / 2;
  arm.controller->setTarget(over);
  arm.run(5000);
  Eigen::VectorXd into = over;
  into[1] = -1.0;
  arm.controller->setTarget(into);
  for (int k = 0; k < 6000 && !::testing::Test::HasFatalFailure(); ++k) arm.step();
  return arm.controller->position();
}

// Issue #27: a registration off by its 95 % bound, towards the table, still stops the arm 2 cm
// from the true table (brute force against the scan at its true place); without the bound in
// the stop distance the same misplaced scan lets it come closer than 2 cm.
TEST(GuardedMotion, ARegistrationOffByItsBoundStillStopsTwoCentimetresFromTheTrueTable) {
  const double bound_m = 0.015, bound_rad = 0.6 * M_PI / 180.0;  // a realistic-scan bound
  const std::vector<Eigen::Vector3f> misplaced = misplacedScan(bound_m, bound_rad);
  CollisionWorldSettings with_bound;
  with_bound.scan_bound_m = bound_m;
  with_bound.scan_bound_rad = bound_rad;
  GuardedArm guarded(misplaced, with_bound);
  const Eigen::VectorXd stopped = pushOntoTheTable(guarded);
  ASSERT_FALSE(HasFatalFailure());
  EXPECT_EQ(guarded.monitor->world().objectName(guarded.feed->lastStop().object_b), "scan");
  const double clearance = bruteClearance(stopped);
  EXPECT_GE(clearance, 0.02);
  EXPECT_LT(clearance, 0.02 + bound_m + 1.5 * bound_rad + 0.03) << "it should not stop far away";

  GuardedArm unguarded(misplaced);  // the bound ignored
  const double ignored = bruteClearance(pushOntoTheTable(unguarded));
  ASSERT_FALSE(HasFatalFailure());
  EXPECT_LT(ignored, 0.02) << "without the bound the misplaced scan eats the margin";
  EXPECT_LT(ignored, clearance - bound_m);
  RecordProperty("clearance_with_bound_mm", std::to_string(1000.0 * clearance));
  RecordProperty("clearance_bound_ignored_mm", std::to_string(1000.0 * ignored));
}

TEST(GuardedMotion, NoLimitBreaksAndNoPairComesWithinItsStopDistanceOverRandomTargets) {
  GuardedArm arm;
  std::mt19937 rng(11);
  const int cases = test::caseCount(6);
  int blocked_cases = 0;
  for (int c = 0; c < cases; ++c) {
    const std::uint64_t stops = arm.feed->stops();
    arm.controller->setTarget(test::randomJoints(test::kr5().kinematics, rng));
    arm.run(3000);
    ASSERT_FALSE(HasFatalFailure());
    if (arm.feed->stops() > stops) ++blocked_cases;
  }
  EXPECT_GE(arm.min_scene, 0.02 - 1e-4);
  EXPECT_GE(arm.min_self, 0.01 - 1e-4);
  RecordProperty("blocked_cases", blocked_cases);
}

}  // namespace
}  // namespace hg
