// The collision world against brute force: self distances over random configurations, the
// distance gradient against finite differences, the robot's own points in the demo scan, the
// self-pair matrix and its cache.
#include "core/collision/collision_world.hpp"

#include <gtest/gtest.h>

#include <random>

#include "core/collision/allowed_pairs.hpp"
#include "core/registration/scan_io.hpp"
#include "tests/support/demo_cell.hpp"
#include "tests/support/registration_truth.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/test_paths.hpp"

namespace hg {
namespace {

std::filesystem::path cacheDir() {
  return std::filesystem::temp_directory_path() / "hg_collision_test_cache";
}

CollisionWorldSettings testSettings() {
  CollisionWorldSettings s;
  s.cache_dir = cacheDir();
  return s;
}

/// Link object `object`'s geometry posed at q, for brute force.
test::BruteMesh posedLink(const CollisionWorld& world, int object, const Eigen::VectorXd& q) {
  const KinematicModel& kin = test::kr5().kinematics;
  KinematicData data(kin);
  forwardKinematics(kin, data, q);
  return test::bruteMesh(world.linkMesh(object), data.T_base_link[world.linkFrame(object)]);
}

TEST(CollisionWorld, SelfPairsSkipAdjacentLinksAndComeFromTheCacheTheSecondTime) {
  std::filesystem::remove_all(cacheDir());
  const CollisionWorld first(test::kr5().model, test::kr5().kinematics, testSettings());
  EXPECT_EQ(first.selfPairSource(), "computed");
  ASSERT_FALSE(first.selfPairs().empty());
  for (const auto& [a, b] : first.selfPairs()) {
    const std::string pair = first.objectName(a) + "-" + first.objectName(b);
    EXPECT_NE(pair, "base_link-link_1");
    EXPECT_NE(pair, "link_1-link_2");
    EXPECT_NE(pair, "link_2-link_3");
    EXPECT_NE(pair, "link_3-link_4");
    EXPECT_NE(pair, "link_4-link_5");
    EXPECT_NE(pair, "link_5-link_6");
  }
  const CollisionWorld second(test::kr5().model, test::kr5().kinematics, testSettings());
  EXPECT_EQ(second.selfPairSource(), "cache");
  EXPECT_EQ(second.selfPairs(), first.selfPairs());
}

TEST(CollisionWorld, SelfDistancesMatchBruteForceMeshDistancesToOneMillimetre) {
  CollisionWorld world(test::kr5().model, test::kr5().kinematics, testSettings());
  std::mt19937 rng(5);
  const int cases = test::caseCount(6);
  int compared = 0;
  for (int c = 0; c < cases; ++c) {
    const Eigen::VectorXd q = test::randomJoints(test::kr5().kinematics, rng);
    const ClearanceReport report = world.query(q);
    double brute_min = INFINITY;
    for (const auto& [a, b] : world.selfPairs()) {
      const double brute = test::meshDistance(posedLink(world, a, q), posedLink(world, b, q));
      brute_min = std::min(brute_min, brute);
      if (brute < 1e-6) continue;  // intersecting: the brute force is a bound only
      EXPECT_NEAR(world.distance(q, a, b), brute, 1e-3)
          << world.objectName(a) << "-" << world.objectName(b) << " case " << c;
      ++compared;
    }
    if (brute_min > 1e-6) {
      EXPECT_NEAR(report.self_m, brute_min, 1e-3) << "case " << c;
    }
  }
  EXPECT_GT(compared, 0);
}

TEST(CollisionWorld, TheRobotsOwnPointsLeaveTheDemoScanAndTheTableStays) {
  CollisionWorld world(test::kr5().model, test::kr5().kinematics, testSettings());
  const std::vector<Eigen::Vector3f> points = test::demoCell().points;
  const std::size_t own = world.setScan(points, test::homePose());
  // The README: 985 of the 30,000 points lie on the robot (8 mm noise, 2 % outliers).
  EXPECT_GE(own, 940u);
  EXPECT_LE(own, 1060u);
  // The rest minus the isolated points (the 2 % outliers float alone; sparse far walls lose a
  // few more).
  EXPECT_LT(world.scanPoints() + own, points.size() * 99 / 100);
  EXPECT_GT(world.scanPoints() + own, points.size() * 90 / 100);
  // At home nothing of the cell is within the slow-down distance.
  const ClearanceReport report = world.query(test::homePose());
  ASSERT_NE(report.closest(), nullptr);
  EXPECT_GT(report.scene_m, world.settings().clearance.slow_down_m) << describePair(
      world, report.closest()->object_a, report.closest()->object_b, report.scene_m);
}

TEST(CollisionWorld, SceneDistanceAndGradientMatchBruteForceAndFiniteDifferences) {
  CollisionWorldSettings settings = testSettings();
  settings.outlier_min_neighbours = 0;  // every raw point off the robot counts
  CollisionWorld world(test::kr5().model, test::kr5().kinematics, settings);
  std::vector<Eigen::Vector3f> points = test::demoCell().points;
  world.setScan(points, test::homePose());
  // The forearm swung over the table (+y) and lowered towards it.
  Eigen::VectorXd q = test::homePose();
  q[0] = M_PI / 2;
  q[1] = -1.2;
  const ClearanceReport report = world.query(q);
  const PairClearance* closest = report.closest();
  ASSERT_NE(closest, nullptr);
  ASSERT_FALSE(closest->self);
  ASSERT_LT(closest->distance_m, 0.3);
  // Brute force over the kept points (those the world holds: not within 4 cm of the robot at
  // home) against the posed link.
  const KinematicModel& kin = test::kr5().kinematics;
  KinematicData home(kin);
  forwardKinematics(kin, home, test::homePose());
  std::vector<test::V3> kept;
  std::vector<test::BruteMesh> home_links;
  for (int o = 0; o < world.linkObjects(); ++o)
    home_links.push_back(test::bruteMesh(world.linkMesh(o), home.T_base_link[world.linkFrame(o)]));
  for (const auto& p : points) {
    const test::V3 pd = p.cast<double>();
    bool own = false;
    for (const auto& link : home_links)
      if (test::pointsDistance({pd}, link) < world.settings().own_points_margin_m) own = true;
    if (!own) kept.push_back(pd);
  }
  const double brute = test::pointsDistance(kept, posedLink(world, closest->object_a, q));
  EXPECT_NEAR(closest->distance_m, brute, 1e-3);
  // ∂d/∂q by central differences (the closest feature stays the same for small steps).
  const double h = 1e-4;
  for (int i = 0; i < kin.dof(); ++i) {
    Eigen::VectorXd qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    const double fd = (world.distance(qp, closest->object_a, closest->object_b) -
                       world.distance(qm, closest->object_a, closest->object_b)) /
                      (2 * h);
    EXPECT_NEAR(closest->gradient[i], fd, 2e-2) << "joint " << i;
  }
}

TEST(CollisionWorld, OutlierRemovalDropsIsolatedPointsOnly) {
  CollisionWorldSettings settings = testSettings();
  settings.outlier_min_neighbours = 3;
  CollisionWorld world(test::kr5().model, test::kr5().kinematics, settings);
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) points.emplace_back(1.0f + 0.01f * i, 0.01f * j, 0.0f);  // a patch
  points.emplace_back(0.5f, 0.5f, 1.5f);  // a speck in the air
  EXPECT_EQ(world.setScan(points, test::homePose()), 0u);
  EXPECT_EQ(world.scanPoints(), 400u);
}

TEST(CollisionWorld, BoxesAreNamedAndDescribedInCentimetres) {
  CollisionWorld world(test::kr5().model, test::kr5().kinematics, testSettings());
  CollisionBox box;
  box.name = "fixture";
  box.size_m = {0.2, 0.2, 0.2};
  box.T_base_box.translation() = Eigen::Vector3d(0.8, 0.0, 0.7);
  const int index = world.addBox(box);
  EXPECT_EQ(world.objectName(index), "fixture");
  const ClearanceReport report = world.query(test::homePose());
  ASSERT_NE(report.closest(), nullptr);
  EXPECT_EQ(world.objectName(report.closest()->object_b), "fixture");
  EXPECT_EQ(describePair(world, 3, world.scanObject(), 0.018), "link_3 \u2194 scan, 1.8 cm");
}

TEST(AllowedPairs, NeverAndAlwaysTouchingPairsAreDroppedAdjacentOnesAreNeverSampled) {
  PairSampling sampling;
  sampling.objects = 4;
  sampling.adjacent = {{0, 1}};
  sampling.samples = 10;
  int current = 0;
  sampling.pose = [&current](int s) { current = s; };
  sampling.touching = [&current](int a, int b) {
    EXPECT_FALSE(a == 0 && b == 1);
    if (a == 0 && b == 2) return true;          // always
    if (a == 1 && b == 3) return current == 4;  // sometimes
    return false;                               // never
  };
  const auto pairs = sampleAllowedPairs(sampling);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0], std::make_pair(1, 3));
}

}  // namespace
}  // namespace hg
