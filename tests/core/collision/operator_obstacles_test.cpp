// The operator's shapes in the collision world against brute force: head and hand spheres (the
// point-to-mesh distance less the radius), the body capsule (segment-to-mesh less the radius),
// moved between queries; the guided link's exemption; the snapshot slots the operator keeps
// among many scene pairs; the stop's wording.
#include <gtest/gtest.h>

#include <random>

#include "core/collision/collision_world.hpp"
#include "tests/support/brute_distance.hpp"
#include "tests/support/registration_truth.hpp"
#include "tests/support/robots.hpp"

namespace hg {
namespace {

CollisionWorldSettings testSettings() {
  CollisionWorldSettings s;
  s.cache_dir = std::filesystem::temp_directory_path() / "hg_collision_test_cache";
  return s;
}

test::BruteMesh posedLink(const CollisionWorld& world, int object, const Eigen::VectorXd& q) {
  const KinematicModel& kin = test::kr5().kinematics;
  KinematicData data(kin);
  forwardKinematics(kin, data, q);
  return test::bruteMesh(world.linkMesh(object), data.T_base_link[world.linkFrame(object)]);
}

/// Segment to mesh, brute force: the least of the endpoints' point–triangle distances and the
/// segment's distances to every edge (exact when the segment pierces no triangle).
double segmentToMesh(const test::V3& a, const test::V3& b, const test::BruteMesh& mesh) {
  double best = test::pointsDistance({a, b}, mesh);
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      best = std::min(best, test::segmentDistance(a, b, t[k], t[(k + 1) % 3]));
  return best;
}

const PairClearance* pairOf(const ClearanceReport& report, int a, int b) {
  for (const PairClearance& p : report.pairs)
    if (p.object_a == a && p.object_b == b) return &p;
  return nullptr;
}

TEST(OperatorObstacles, DistancesToTheHeadBodyAndHandsMatchBruteForceAsTheyMove) {
  CollisionWorld world(test::kr5().model, test::kr5().kinematics, testSettings());
  const int head = world.scanObject() + 1, body = head + 1, left = head + 2;
  EXPECT_EQ(world.objectName(head), "operator's head");
  EXPECT_EQ(world.objectName(body), "operator's body");
  EXPECT_EQ(world.objectName(left), "operator's left hand");
  EXPECT_TRUE(world.isOperatorObject(body));
  EXPECT_FALSE(world.isOperatorObject(world.scanObject()));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> around(-1.2, 1.2), height(1.0, 1.9);
  const int cases = test::caseCount(6);
  int compared = 0;
  for (int c = 0; c < cases; ++c) {
    const Eigen::VectorXd q = test::randomJoints(test::kr5().kinematics, rng);
    OperatorObstacles op;
    op.head = Eigen::Vector3d(around(rng), around(rng), height(rng));
    op.body_top = *op.head - Eigen::Vector3d(0, 0, op.head_radius_m + op.body_radius_m);
    op.body_bottom = Eigen::Vector3d(op.head->x(), op.head->y(), op.body_radius_m);
    op.left_hand = Eigen::Vector3d(around(rng), around(rng), height(rng) - 0.5);
    world.setOperator(op);  // the same world, moved each case
    const ClearanceReport report = world.query(q);
    for (int link = 0; link < world.linkObjects(); ++link) {
      const PairClearance* to_head = pairOf(report, link, head);
      if (!to_head) continue;  // a link fixed to the base
      const test::BruteMesh mesh = posedLink(world, link, q);
      const double brute_head = test::pointsDistance({*op.head}, mesh) - op.head_radius_m;
      const double brute_hand = test::pointsDistance({*op.left_hand}, mesh) - op.hand_radius_m;
      const double brute_body =
          segmentToMesh(*op.body_top, *op.body_bottom, mesh) - op.body_radius_m;
      if (brute_head > 1e-3) {
        EXPECT_NEAR(to_head->distance_m, brute_head, 1e-3) << world.objectName(link);
        ++compared;
      }
      if (brute_hand > 1e-3) {
        EXPECT_NEAR(pairOf(report, link, left)->distance_m, brute_hand, 1e-3);
        ++compared;
      }
      if (brute_body > 1e-3) {
        EXPECT_NEAR(pairOf(report, link, body)->distance_m, brute_body, 1e-3);
        ++compared;
      }
      EXPECT_EQ(to_head->stop_m, op.band.stop_m);
      EXPECT_EQ(to_head->slow_down_m, op.band.slow_down_m);
      EXPECT_EQ(pairOf(report, link, head + 3), nullptr) << "no right hand was given";
    }
  }
  EXPECT_GT(compared, 10);
  world.setOperator({});
  EXPECT_EQ(world.query(test::homePose()).operator_m, std::numeric_limits<double>::infinity());
}

TEST(OperatorObstacles, TheGradientOfEachOperatorPairMatchesFiniteDifferences) {
  CollisionWorld world(test::kr5().model, test::kr5().kinematics, testSettings());
  const KinematicModel& kin = test::kr5().kinematics;
  std::mt19937 rng(3);
  OperatorObstacles op;
  op.head = Eigen::Vector3d(0.7, -0.4, 1.3);
  op.body_top = Eigen::Vector3d(0.7, -0.4, 0.95);
  op.body_bottom = Eigen::Vector3d(0.7, -0.4, 0.2);
  op.right_hand = Eigen::Vector3d(0.9, 0.3, 0.9);
  world.setOperator(op);
  int compared = 0;
  for (int c = 0; c < test::caseCount(4); ++c) {
    const Eigen::VectorXd q = test::randomJoints(kin, rng, 0.2);
    const ClearanceReport report = world.query(q);
    for (const PairClearance& pair : report.pairs) {
      if (!world.isOperatorObject(pair.object_b) || pair.distance_m < 0.02) continue;
      const double h = 1e-5;
      for (int i = 0; i < kin.dof(); ++i) {
        Eigen::VectorXd qp = q, qm = q;
        qp[i] += h;
        qm[i] -= h;
        const double fd = (world.distance(qp, pair.object_a, pair.object_b) -
                           world.distance(qm, pair.object_a, pair.object_b)) /
                          (2 * h);
        EXPECT_NEAR(pair.gradient[i], fd, 2e-3)
            << world.objectName(pair.object_a) << "-" << world.objectName(pair.object_b)
            << " joint " << i << " case " << c;
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, 10);
}

TEST(OperatorObstacles, TheGuidedLinkIsNotCheckedAgainstTheOperator) {
  CollisionWorld world(test::kr5().model, test::kr5().kinematics, testSettings());
  OperatorObstacles op;
  op.head = Eigen::Vector3d(0.6, 0.0, 1.3);
  op.exempt_frame = test::kr5().kinematics.frameIndex("link_3");
  world.setOperator(op);
  const ClearanceReport report = world.query(test::homePose());
  int head_pairs = 0;
  for (const PairClearance& p : report.pairs) {
    if (!world.isOperatorObject(p.object_b)) continue;
    ++head_pairs;
    EXPECT_NE(world.objectName(p.object_a), "link_3");
  }
  EXPECT_GT(head_pairs, 0);
}

TEST(OperatorObstacles, TheSnapshotKeepsTheOperatorsPairsAmongManyCloserScenePairs) {
  CollisionWorld world(test::kr5().model, test::kr5().kinematics, testSettings());
  const Eigen::VectorXd q = test::homePose();
  // A box 4 cm beside every moving link, and a second one 6 cm on the other side: more scene
  // pairs within their slow-down distance than the snapshot holds, all closer to their stop
  // than the operator's head 0.8 m away (0.3 m from its 0.5 m stop).
  KinematicData data(test::kr5().kinematics);
  forwardKinematics(test::kr5().kinematics, data, q);
  int boxes = 0;
  for (int link = 0; link < world.linkObjects(); ++link) {
    const test::BruteMesh mesh = posedLink(world, link, q);
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
    for (const auto& t : mesh.triangles)
      for (const auto& v : t) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      }
    if (hi.z() < 0.4) continue;  // the base
    for (const double side : {-1.0, 1.0}) {
      CollisionBox box;
      box.size_m = Eigen::Vector3d(0.01, 0.01, 0.01);
      const double y = side < 0 ? lo.y() - 0.045 : hi.y() + 0.065;
      box.T_base_box.translation() =
          Eigen::Vector3d(0.5 * (lo.x() + hi.x()), y, 0.5 * (lo.z() + hi.z()));
      world.addBox(box);
      ++boxes;
    }
  }
  ASSERT_GE(boxes, 8);
  OperatorObstacles op;
  op.head = Eigen::Vector3d(-0.9, 0.0, 1.2);
  world.setOperator(op);
  const ClearanceReport report = world.query(q);
  int scene_within = 0;
  for (const PairClearance& p : report.pairs)
    if (!p.self && !world.isOperatorObject(p.object_b) && p.distance_m <= 0.15) ++scene_within;
  ASSERT_GT(scene_within, ClearanceSnapshot::kMaxPairs);
  ASSERT_LT(report.operator_m, op.band.slow_down_m);
  const ClearanceSnapshot s = world.snapshot(report, q);
  ASSERT_EQ(s.count, ClearanceSnapshot::kMaxPairs);
  int operator_pairs = 0;
  for (int k = 0; k < s.count; ++k) {
    if (world.isOperatorObject(s.pairs[k].object_b)) {
      ++operator_pairs;
      EXPECT_EQ(s.pairs[k].slow_down_m, op.band.slow_down_m);
    }
    if (k > 0) {  // closest to its stop first
      EXPECT_LE(s.pairs[k - 1].distance_m - s.pairs[k - 1].stop_m,
                s.pairs[k].distance_m - s.pairs[k].stop_m);
    }
  }
  EXPECT_GE(operator_pairs, 1);
  EXPECT_LE(operator_pairs, CollisionWorld::kOperatorSlots);
  // The operator's closest pair is among them.
  double closest_kept = INFINITY;
  for (int k = 0; k < s.count; ++k)
    if (world.isOperatorObject(s.pairs[k].object_b))
      closest_kept = std::min(closest_kept, s.pairs[k].distance_m);
  EXPECT_DOUBLE_EQ(closest_kept, report.operator_m);
}

TEST(OperatorObstacles, AStopNamesTheLinkTheDistanceAndThePart) {
  const CollisionWorld world(test::kr5().model, test::kr5().kinematics, testSettings());
  const int link4 = 4;
  ASSERT_EQ(world.objectName(link4), "link_4");
  EXPECT_EQ(describeStop(world, link4, world.scanObject() + 1, 0.4812),
            "stopped: link_4 0.48 m from the operator's head");
  EXPECT_EQ(describeStop(world, link4, world.scanObject() + 4, 0.097),
            "stopped: link_4 0.10 m from the operator's right hand");
  EXPECT_EQ(describeStop(world, link4, world.scanObject(), 0.02),
            "blocked by collision: link_4 \u2194 scan, 2.0 cm");
}

}  // namespace
}  // namespace hg
