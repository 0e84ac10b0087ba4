// The scan's distance field and the check on every controller cycle, on the demo cell (the demo
// scan at its true pose), against independent distances: brute force over the raw points the
// world keeps, and FCL (CollisionWorld::query) on the same poses. Then the motion layer guarded
// by the cycle check alone (no snapshot) drives the forearm into the table at full speed.
#include <gtest/gtest.h>

#include <atomic>
#include <limits>
#include <random>

#include "core/collision/collision_monitor.hpp"
#include "core/collision/scan_cycle_check.hpp"
#include "core/motion/motion_controller.hpp"
#include "core/motion/motion_types.hpp"
#include "tests/support/demo_cell.hpp"

namespace hg {
namespace {

using test::demoCell;

CollisionWorld& demoWorld() {
  static const std::unique_ptr<CollisionWorld> world = [] {
    CollisionWorldSettings settings;
    settings.cache_dir = std::filesystem::temp_directory_path() / "hg_collision_test_cache";
    auto made =
        std::make_unique<CollisionWorld>(test::kr5().model, test::kr5().kinematics, settings);
    made->setScan(demoCell().points, test::homePose());
    return made;
  }();
  return *world;
}

/// The demo world's check on every cycle, at the default 1 cm (built once, blocking).
const std::shared_ptr<ScanCycleCheck>& demoCheckPtr() {
  static const std::shared_ptr<ScanCycleCheck> check =
      buildScanCycleCheck(demoWorld(), test::kr5().kinematics);
  return check;
}

ScanCycleCheck& demoCheck() {
  EXPECT_NE(demoCheckPtr(), nullptr);
  return *demoCheckPtr();
}

double nearestObstacle(const Eigen::Vector3d& p) {
  double best = INFINITY;
  for (const test::V3& o : demoCell().obstacles) best = std::min(best, (o - p).squaredNorm());
  return std::sqrt(best);
}

/// Configurations over the table, most of them within the field's range of it.
std::vector<Eigen::VectorXd> posesOverTheTable(int count) {
  std::mt19937 rng(7);
  std::vector<Eigen::VectorXd> out;
  for (int i = 0; i < count; ++i) {
    Eigen::VectorXd q = test::homePose();
    q[0] = -M_PI / 2 + std::uniform_real_distribution<double>(-0.4, 0.4)(rng);
    q[1] = std::uniform_real_distribution<double>(-1.6, -1.0)(rng);
    q[2] = test::homePose()[2] + std::uniform_real_distribution<double>(-0.3, 0.3)(rng);
    q[3] = std::uniform_real_distribution<double>(-1.0, 1.0)(rng);
    q[4] = std::uniform_real_distribution<double>(-1.2, 1.2)(rng);
    out.push_back(q);
  }
  return out;
}

TEST(ScanDistanceField, StaysWithinItsResolutionOfThePointsAndBelowThem) {
  const ScanDistanceField& field = demoCheck().field();
  const double r = field.settings().resolution_m;
  const ScanDistanceFieldSettings& region = field.settings();
  std::size_t inside = 0;
  for (const test::V3& o : demoCell().obstacles)
    if ((o - region.region_centre).norm() <= region.region_radius_m) ++inside;
  // The world cuts the robot's own points out with FCL, the reference by brute force.
  EXPECT_NEAR(double(field.points()), double(inside), 0.001 * double(inside));
  std::mt19937 rng(11);
  std::uniform_int_distribution<std::size_t> pick(0, demoCell().obstacles.size() - 1);
  std::uniform_real_distribution<double> offset(-0.2, 0.2);
  int near = 0;
  double worst_raw = 0.0, worst_below = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d p =
        demoCell().obstacles[pick(rng)] + Eigen::Vector3d(offset(rng), offset(rng), offset(rng));
    const double truth = nearestObstacle(p);
    if (truth > region.range_m - 2 * r) continue;  // beyond what the field stores
    if ((p - region.region_centre).norm() > region.region_radius_m - region.range_m) continue;
    ++near;
    const double raw = field.rawDistance(p);
    const double conservative = field.distance(p);
    worst_raw = std::max(worst_raw, std::abs(raw - truth));
    worst_below = std::max(worst_below, truth - conservative);
    ASSERT_LE(conservative, truth) << "at " << p.transpose();
    if (truth <= region.exact_band_m) {  // exact centres: within h, and within 2h below
      ASSERT_LE(std::abs(raw - truth), r) << "at " << p.transpose() << ", true " << truth;
      ASSERT_LE(truth - conservative, 2.0 * field.halfDiagonal()) << "at " << p.transpose();
    } else {  // EDT centres: D − h, within 2h of the truth, and another h below
      ASSERT_LE(std::abs(raw - truth), 2.0 * field.halfDiagonal()) << "at " << p.transpose();
      ASSERT_LE(truth - conservative, 3.0 * field.halfDiagonal()) << "at " << p.transpose();
    }
  }
  EXPECT_GT(near, 400);
  RecordProperty("worst_raw_error_mm", std::to_string(worst_raw * 1e3));
  RecordProperty("worst_below_mm", std::to_string(worst_below * 1e3));
}

TEST(ScanDistanceField, FarFromThePointsItIsItsRangeLessHalfACellAndBeyondTheReachZero) {
  const ScanDistanceField& field = demoCheck().field();
  const ScanDistanceFieldSettings& settings = field.settings();
  const double h = field.halfDiagonal();
  // Within the links' reach, over the base, far from every point: range − h less at most h of
  // interpolation (on or off the grid).
  const Eigen::Vector3d over =
      settings.region_centre + Eigen::Vector3d(0.0, 0.0, 0.9 * settings.grid_radius_m);
  ASSERT_GT(nearestObstacle(over), settings.range_m + 0.02);
  EXPECT_LE(field.distance(over), settings.range_m - h);
  EXPECT_GE(field.distance(over), settings.range_m - 2.0 * h);
  // Beyond the reach the grid is cropped (no link goes there): 0, a lower bound of anything.
  const Eigen::Vector3d far = settings.region_centre + Eigen::Vector3d(0.0, 0.0, 5.0);
  ASSERT_GT(nearestObstacle(far), settings.range_m);
  EXPECT_EQ(field.distance(far), 0.0);
  EXPECT_GE(settings.grid_radius_m, 1.5) << "the KR 5 reaches 1.4 m from axis 1";
  EXPECT_LT(settings.grid_radius_m, 1.8);
}

/// The grid cropped to the reach against the grid over every point within reach + range (at
/// 2 cm, 8× cheaper than the default): fewer cells, and wherever a link can be both stay below
/// the brute-force point distance, within 2h of it in the exact band.
TEST(ScanDistanceField, TheGridCroppedToTheReachHasFewerCellsAndStaysAsClose) {
  const ScanDistanceField& cropped = demoCheck().field();
  ScanDistanceFieldSettings settings = cropped.settings();
  settings.resolution_m = 0.02;
  settings.grid_radius_m = std::numeric_limits<double>::infinity();
  const ScanDistanceField whole(demoWorld().scanPointsBase(), settings);
  settings.grid_radius_m = cropped.settings().grid_radius_m;
  const ScanDistanceField crop(demoWorld().scanPointsBase(), settings);
  ASSERT_TRUE(whole.complete());
  ASSERT_TRUE(crop.complete());
  EXPECT_LT(crop.cells().cast<double>().prod(), whole.cells().cast<double>().prod());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int compared = 0, in_band = 0;
  for (int i = 0; i < 4000 && compared < 300; ++i) {
    const Eigen::Vector3d p =
        settings.region_centre +
        settings.grid_radius_m * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    if ((p - settings.region_centre).norm() > settings.grid_radius_m) continue;
    const double truth = nearestObstacle(p);
    if (truth > settings.range_m) continue;
    ++compared;
    // Conservative everywhere (points beyond the box moved onto it only lower D), and where
    // the exact band holds (truth within the band less a cell diagonal) as close as the whole.
    for (const ScanDistanceField* field : {&crop, &whole}) {
      EXPECT_LE(field->distance(p), truth) << "at " << p.transpose();
      if (truth < settings.exact_band_m - 2.0 * field->halfDiagonal()) {
        ++in_band;
        EXPECT_LE(truth - field->distance(p), 2.0 * field->halfDiagonal()) << p.transpose();
      }
    }
  }
  EXPECT_GT(in_band, 40);  // of both fields
  EXPECT_GT(compared, 100);
}

TEST(ScanDistanceField, ACancelledBuildIsIncompleteAndAnswersZeroEverywhere) {
  const std::atomic<bool> cancel{true};
  const ScanDistanceField field(demoWorld().scanPointsBase(), demoCheck().field().settings(),
                                &cancel);
  EXPECT_FALSE(field.complete());
  EXPECT_TRUE(demoCheck().field().complete());
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.0, 0.0, 5.0), Eigen::Vector3d(0.6, 0.0, 1.0),
                                   demoCell().obstacles.front()})
    EXPECT_EQ(field.distance(p), 0.0) << "at " << p.transpose();
  ScanCycleCheckPlan plan = *planScanCycleCheck(demoWorld(), test::kr5().kinematics);
  EXPECT_EQ(buildScanCycleCheck(plan, test::kr5().kinematics, &cancel), nullptr);
}

TEST(ScanCycleCheck, LinkDistancesNeverExceedFclAndStayWithinTheirBoundBelowIt) {
  CollisionWorld& world = demoWorld();
  ScanCycleCheck& check = demoCheck();
  const double r = check.field().settings().resolution_m;
  CycleClearance cycle;
  int compared = 0;
  double worst_over = -INFINITY, worst_error = 0.0;
  for (const Eigen::VectorXd& q : posesOverTheTable(60)) {
    const ClearanceReport report = world.query(q);
    check.measure(q, cycle);
    for (int k = 0; k < cycle.count; ++k) {
      const ClearancePair& fresh = cycle.pairs[k];
      EXPECT_EQ(fresh.object_b, world.scanObject());
      double fcl = INFINITY;
      for (const PairClearance& p : report.pairs)
        if (p.object_a == fresh.object_a && p.object_b == world.scanObject()) fcl = p.distance_m;
      if (!std::isfinite(fcl)) fcl = world.distance(q, fresh.object_a, world.scanObject());
      if (fcl > check.field().settings().range_m - 2 * r) continue;
      ++compared;
      worst_over = std::max(worst_over, fresh.distance_m - fcl);
      worst_error = std::max(worst_error, std::abs(fresh.distance_m - fcl));
      // FCL measures to 0.1 mm triangles, one per point: ≤ the point distance.
      EXPECT_LE(fresh.distance_m, fcl + 2e-4) << world.objectName(fresh.object_a);
      // Near the scan: the field's 2h, and a sample's sphere (a 5 mm cell's diagonal and the
      // dense points' covering radius).
      const double spacing = CollisionWorldSettings{}.cycle_sample_spacing_m;
      if (fcl <= CollisionWorldSettings{}.clearance.slow_down_m) {
        EXPECT_LE(fcl - fresh.distance_m,
                  2 * check.field().halfDiagonal() + std::sqrt(3.0) * spacing + spacing)
            << world.objectName(fresh.object_a);
      }
    }
  }
  EXPECT_GT(compared, 50);
  RecordProperty("worst_over_fcl_mm", std::to_string(worst_over * 1e3));
  RecordProperty("worst_error_mm", std::to_string(worst_error * 1e3));
}

/// Every generator limit at one cycle (the previous acceleration `a0`).
void expectWithinLimits(const MotionController& c, const MotionLimits& limits, double cycle_s,
                        const JointVector& a0) {
  for (int i = 0; i < c.position().size(); ++i) {
    ASSERT_GE(c.position()[i], limits.lower[i] - 1e-9);
    ASSERT_LE(c.position()[i], limits.upper[i] + 1e-9);
    ASSERT_LE(std::abs(c.velocity()[i]), limits.max_velocity[i] * (1 + 1e-9)) << "joint " << i;
    ASSERT_LE(std::abs(c.acceleration()[i]), limits.max_acceleration[i] * (1 + 1e-9));
    ASSERT_LE(std::abs(c.acceleration()[i] - a0[i]),
              limits.max_jerk[i] * cycle_s * (1 + 1e-9) + 1e-12);
  }
}

TEST(ScanCycleCheck, AloneItStopsTheForearmDrivenIntoTheTableAtFullSpeedShortOfTheMargin) {
  // No collision worker, no snapshot: only the check on every cycle guards the motion.
  auto feed = std::make_shared<ClearanceFeed>();
  feed->installCycleCheck(demoCheckPtr());
  MotionSettings settings;
  settings.clearance = feed;
  const MotionLimits limits = MotionLimits::fromModel(test::kr5().kinematics, settings);
  MotionController controller(test::kr5().kinematics, limits, settings);
  Eigen::VectorXd over = test::homePose();
  over[0] = -M_PI / 2;  // over the table (+y in the base frame)
  Eigen::VectorXd start = over;
  start[1] = std::max(-2.3, limits.lower[1] + 0.05);  // A2 far back: a long run up to the table
  controller.reset(start);
  Eigen::VectorXd into = over;
  into[1] = -1.0;  // A2 forward: the wrist down to 0.67 m, into the table top (0.75 m)
  controller.setTarget(into);
  std::vector<Eigen::VectorXd> path;
  double peak_speed = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const JointVector a0 = controller.acceleration();
    controller.step();
    expectWithinLimits(controller, limits, settings.cycle_s, a0);
    ASSERT_FALSE(HasFatalFailure()) << "cycle " << k;
    peak_speed = std::max(peak_speed, std::abs(controller.velocity()[1]) / limits.max_velocity[1]);
    if (k % 20 == 0) path.push_back(controller.position());
  }
  const Eigen::VectorXd stopped = controller.position();
  EXPECT_EQ(controller.velocity().cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT((stopped - into).cwiseAbs().maxCoeff(), 0.05) << "it must not reach the target";
  EXPECT_GE(feed->stops(), 1u);
  EXPECT_EQ(demoWorld().objectName(feed->lastStop().object_b), "scan");
  // Independent distance: the posed collision meshes against the raw points (brute force).
  const double clearance = test::bruteClearance(stopped);
  const double stop = CollisionWorldSettings{}.clearance.scene_stop_m;
  EXPECT_GE(clearance, stop);
  EXPECT_LT(clearance, stop + 0.05) << "it should stop near the table, not far from it";
  for (const Eigen::VectorXd& q : path) EXPECT_GE(test::bruteClearance(q), stop);
  RecordProperty("stopped_clearance_mm", std::to_string(clearance * 1e3));
  RecordProperty("peak_a2_speed_share", std::to_string(peak_speed));
}

}  // namespace
}  // namespace hg
