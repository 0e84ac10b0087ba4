// Active zones: one hull per link, inflation, overlap resolution and hold hysteresis.
#include <gtest/gtest.h>

#include "core/guidance/active_zones.hpp"
#include "core/guidance/guidance_engine.hpp"
#include "tests/support/robots.hpp"

namespace hg {
namespace {

struct Kr5Zones : ::testing::Test {
  const test::TestRobot& robot = test::kr5();
  const KinematicModel& kin = robot.kinematics;
  KinematicData data{kin};
  ActiveZones zones{robot.model, kin, 1.0};
  void pose(const JointVector& q) { forwardKinematics(kin, data, q); }
  static JointVector home() { return test::kr5Home(); }
};

TEST_F(Kr5Zones, EveryLinkWithGeometryHasAClosedHull) {
  EXPECT_EQ(zones.zones().size(), 7u);  // base_link and link_1..link_6; flange/tool0 have none
  for (const auto& zone : zones.zones()) {
    EXPECT_GE(zone.planes.size(), 4u);
    // The centroid is inside, every hull vertex on or inside every plane.
    for (const auto& plane : zone.planes) {
      EXPECT_LT(plane.head<3>().dot(zone.centroid) + plane[3], 0.0);
      for (const auto& v : zone.hull.vertices)
        EXPECT_LE(plane.head<3>().dot(v.cast<double>()) + plane[3], 1e-6);
    }
  }
  EXPECT_EQ(zones.zoneOf(kin.frameIndex("tool0")), nullptr);
}

TEST_F(Kr5Zones, HandInsideOneZone) {
  pose(home());
  // The centre of the upper arm's hull.
  const int link_2 = kin.frameIndex("link_2");
  const Eigen::Vector3d middle = data.T_base_link[link_2] * zones.zoneOf(link_2)->centroid;
  const auto hit = zones.hitTest(data, middle);
  ASSERT_GE(hit.frame, 0);
  EXPECT_EQ(kin.link_names[hit.frame], "link_2");
  EXPECT_LT(hit.hull_distance_m, 0.0);
}

TEST_F(Kr5Zones, HandOutsideAllZones) {
  pose(home());
  EXPECT_EQ(zones.hitTest(data, Eigen::Vector3d(-1.0, 1.0, 2.0)).frame, -1);
  EXPECT_EQ(zones.hitTest(data, Eigen::Vector3d(0.0, 0.0, -0.2)).frame, -1);
}

TEST_F(Kr5Zones, InflationGrowsTheZone) {
  pose(home());
  // Just outside the flange disk along the tool axis.
  const Eigen::Vector3d outside =
      data.T_base_link[kin.frameIndex("tool0")] * Eigen::Vector3d(0, 0, 0.03);
  zones.setZoneFactor(1.0);
  const int before = zones.hitTest(data, outside).frame;
  zones.setZoneFactor(3.0);
  const int after = zones.hitTest(data, outside).frame;
  EXPECT_NE(before, kin.frameIndex("link_6"));
  EXPECT_EQ(after, kin.frameIndex("link_6"));
}

TEST_F(Kr5Zones, OverlapPicksTheNearestUninflatedHull) {
  pose(home());
  zones.setZoneFactor(2.5);  // large zones overlap around the elbow
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  int overlaps = 0;
  for (int c = 0; c < 2000; ++c) {
    const Eigen::Vector3d hand =
        data.joint_origins.col(2) + Eigen::Vector3d(u(rng), u(rng), u(rng));
    const ZoneHit hit = zones.hitTest(data, hand);
    if (hit.frame < 0) continue;
    int inside = 0;
    for (const auto& zone : zones.zones()) {
      const double d = zones.hullDistance(data, zone.frame, hand);
      // Is it inside this inflated zone? Check with the factor applied to a lone zone set.
      const Eigen::Vector3d p = data.T_base_link[zone.frame].inverse() * hand;
      const Eigen::Vector3d shrunk = zone.centroid + (p - zone.centroid) / 2.5;
      bool in = true;
      for (const auto& plane : zone.planes) in = in && plane.head<3>().dot(shrunk) + plane[3] <= 0;
      if (!in) continue;
      ++inside;
      EXPECT_GE(d, hit.hull_distance_m - 1e-12) << "a nearer zone lost";
    }
    if (inside >= 2) ++overlaps;
  }
  EXPECT_GT(overlaps, 50);
}

TEST(GuidanceEngineHold, HysteresisKeepsTheLinkUntilRelease) {
  const auto& robot = test::kr5();
  GuidanceSettings settings;
  settings.zone_factor = 1.0;
  settings.filter.max_jump_m = std::numeric_limits<double>::infinity();
  GuidanceEngine engine(robot.model, robot.kinematics, settings);
  engine.reset(test::kr5Home());
  const auto& data = engine.kinematics();
  const int link_2 = robot.kinematics.frameIndex("link_2");
  const Eigen::Vector3d upper_arm =
      data.T_base_link[link_2] * engine.zones().zoneOf(link_2)->centroid;

  auto out = engine.processHand({0.00, upper_arm, true, -1});
  EXPECT_EQ(out.held_frame, link_2);
  EXPECT_FALSE(out.moved);  // the first held frame only starts the hold
  // Pull the hand far outside every zone: still held (hysteresis), and the arm follows.
  Eigen::Vector3d hand = upper_arm;
  for (int t = 1; t <= 50; ++t) {
    hand += Eigen::Vector3d(0, 0.01, 0);
    out = engine.processHand({0.01 * t, hand, true, -1});
    EXPECT_EQ(out.held_frame, link_2) << t;
  }
  EXPECT_NE(engine.joints()[0], test::kr5Home()[0]);
  // Release, then hold again out in free space: nothing is held, nothing moves.
  out = engine.processHand({0.6, hand, false, -1});
  EXPECT_EQ(out.held_frame, -1);
  const JointVector after_release = engine.joints();
  out = engine.processHand({0.7, Eigen::Vector3d(-2, 2, 2), true, -1});
  EXPECT_EQ(out.held_frame, -1);
  EXPECT_EQ(engine.joints(), after_release);
}

}  // namespace
}  // namespace hg
