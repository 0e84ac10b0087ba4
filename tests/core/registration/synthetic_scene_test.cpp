// Synthetic scans: size, ground truth, viewpoints, the table gap, determinism and the mesh form;
// the realistic variant: a coarse fused mesh, not the model's surface, a tilted or lifted base,
// the dress pack it shows kept for the bench.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "core/registration/kd_tree.hpp"
#include "core/registration/robot_surface.hpp"
#include "core/registration/surface_sampling.hpp"
#include "tests/core/registration/fixtures.hpp"

namespace hg {
namespace {

TEST(SyntheticScene, HasTheRequestedSizeAndAPlausibleGroundTruth) {
  for (int c = 0; c < test::caseCount(4); ++c) {
    SyntheticSceneSettings settings;
    settings.seed = 500 + c;
    settings.points = 12000;
    const SyntheticScene scene =
        makeSyntheticScene(test::kr5().model, test::kr5().kinematics, test::homePose(), settings);
    EXPECT_EQ(scene.cloud.size(), 12000u);
    const Eigen::Isometry3d& T = scene.T_world_base;
    EXPECT_TRUE((T.linear().transpose() * T.linear()).isIdentity(1e-9));
    EXPECT_GT(T.linear()(2, 2), std::cos(settings.max_tilt_rad) - 1e-9);  // upright
    EXPECT_NEAR(T.translation().z(), scene.floor_z_m, 1e-9);
    EXPECT_GE(scene.table_gap_m, settings.table_gap_min_m);
    EXPECT_LE(scene.table_gap_m, settings.table_gap_max_m);
    ASSERT_FALSE(scene.viewpoints.empty());
    ASSERT_LE(scene.viewpoints.size(), 2u);
    for (const auto& eye : scene.viewpoints) {
      const Eigen::Vector3d local = T.inverse() * eye;
      EXPECT_GE(local.head<2>().norm(), 1.5 - 1e-9);
      EXPECT_LE(local.head<2>().norm(), 2.5 + 1e-9);
      EXPECT_GT(local.z(), 1.4);  // standing height
    }
    EXPECT_GT(scene.robot_points, 100u);
    for (const auto& p : scene.cloud.points) ASSERT_TRUE(p.allFinite());
  }
}

TEST(SyntheticScene, RobotPointsLieOnThePosedRobotWithTheRequestedNoise) {
  SyntheticSceneSettings settings;
  settings.seed = 77;
  settings.points = 30000;
  settings.outlier_fraction = 0.0;
  settings.noise_m = 0.0;
  const SyntheticScene clean =
      makeSyntheticScene(test::kr5().model, test::kr5().kinematics, test::homePose(), settings);
  const PointCloud robot = sampleSurface(posedRobotMesh(test::kr5().model, test::kr5().kinematics,
                                                        test::homePose(), RobotGeometry::Visual),
                                         {.samples = 200000});
  const KdTree tree(transformed(robot, clean.T_world_base).points);
  std::size_t on = 0;
  for (const auto& p : clean.cloud.points) on += tree.nearest(p, 0.004f * 0.004f).index >= 0;
  EXPECT_NEAR(static_cast<double>(on), static_cast<double>(clean.robot_points),
              0.05 * static_cast<double>(clean.robot_points));
  // With noise: the same scene, points moved by about the noise.
  settings.noise_m = 0.008;
  const SyntheticScene noisy =
      makeSyntheticScene(test::kr5().model, test::kr5().kinematics, test::homePose(), settings);
  double sum = 0;
  for (std::size_t i = 0; i < noisy.cloud.size(); ++i)
    sum += (noisy.cloud.points[i] - clean.cloud.points[i]).squaredNorm();
  EXPECT_NEAR(std::sqrt(sum / (3.0 * static_cast<double>(noisy.cloud.size()))), 0.008, 0.0005);
}

TEST(SyntheticScene, SameSeedSameScanAndMeshesToo) {
  SyntheticSceneSettings settings;
  settings.seed = 3;
  settings.points = 5000;
  const auto& robot = test::kr5();
  const SyntheticScene a =
      makeSyntheticScene(robot.model, robot.kinematics, test::homePose(), settings);
  const SyntheticScene b =
      makeSyntheticScene(robot.model, robot.kinematics, test::homePose(), settings);
  ASSERT_EQ(a.cloud.size(), b.cloud.size());
  for (std::size_t i = 0; i < a.cloud.size(); ++i) ASSERT_EQ(a.cloud.points[i], b.cloud.points[i]);
  EXPECT_TRUE(a.T_world_base.isApprox(b.T_world_base, 0.0));
  settings.mesh = true;
  const SyntheticScene mesh =
      makeSyntheticScene(robot.model, robot.kinematics, test::homePose(), settings);
  EXPECT_GT(mesh.mesh.vertices.size(), 2500u);
  EXPECT_LT(mesh.mesh.vertices.size(), 20000u);
  EXPECT_GT(mesh.mesh.triangles.size(), mesh.mesh.vertices.size() / 2);
}

/// The realistic variant of `seed`, made once per seed.
const SyntheticScene& realisticScene(std::uint64_t seed) {
  static std::map<std::uint64_t, SyntheticScene> cache;
  auto it = cache.find(seed);
  if (it == cache.end())
    it = cache
             .emplace(seed, makeSyntheticScene(test::kr5().model, test::kr5().kinematics,
                                               test::homePose(), realisticSceneSettings(seed)))
             .first;
  return it->second;
}

TEST(SyntheticScene, RealisticVariantIsACoarseFusedMeshNotTheModelsSurface) {
  for (std::uint64_t seed : {11u, 12u}) {
    const SyntheticSceneSettings settings = realisticSceneSettings(seed);
    EXPECT_GE(settings.fusion_voxel_m, 0.02);
    EXPECT_LE(settings.fusion_voxel_m, 0.05);
    EXPECT_GE(settings.outlier_fraction, 0.02);
    EXPECT_LE(settings.outlier_fraction, 0.15);
    EXPECT_LE(settings.warp_m, 0.02);
    const SyntheticScene& scene = realisticScene(seed);
    ASSERT_FALSE(scene.mesh.empty());
    EXPECT_EQ(scene.cloud.size(), settings.points);
    // Coarse triangles: the median edge is a good part of a voxel, not the model's fine facets.
    std::vector<float> edges;
    for (const auto& t : scene.mesh.triangles)
      edges.push_back((scene.mesh.vertices[t[0]] - scene.mesh.vertices[t[1]]).norm());
    std::nth_element(edges.begin(), edges.begin() + edges.size() / 2, edges.end());
    EXPECT_GT(edges[edges.size() / 2], 0.3 * settings.fusion_voxel_m);
    // The robot is there, but not sampled from the model's mesh: a fused re-tessellation, few
    // scan points lie within 2 mm of the model's surface.
    const PointCloud visual =
        sampleSurface(posedRobotMesh(test::kr5().model, test::kr5().kinematics, test::homePose(),
                                     RobotGeometry::Visual),
                      {.samples = 200000});
    const KdTree tree(transformed(visual, scene.T_world_base).points);
    std::size_t exact = 0;
    for (const auto& p : scene.cloud.points) exact += tree.nearest(p, 0.002f * 0.002f).index >= 0;
    EXPECT_GT(scene.robot_points, 100u);
    EXPECT_LT(static_cast<double>(exact), 0.3 * static_cast<double>(scene.robot_points));
    // The base is not level with the floor (tilt up to 2°, never more).
    const double tilt = std::acos(std::clamp(scene.T_world_base.linear()(2, 2), -1.0, 1.0));
    EXPECT_LE(tilt, settings.base_tilt_rad + settings.max_tilt_rad + 1e-9);
    EXPECT_GE(tilt, settings.base_tilt_rad - settings.max_tilt_rad - 1e-9);
    // The warp moves the best rigid explanation of the robot by less than its amplitude.
    const Eigen::Vector3d moved =
        scene.T_world_base_warped.translation() - scene.T_world_base.translation();
    EXPECT_LE(moved.norm(), settings.warp_m + 0.01);  // + the fit's lever arm over the robot
  }
}

TEST(SyntheticScene, RealisticPlinthLiftsTheBaseAndTheSameSeedGivesTheSameMesh) {
  const SyntheticSceneSettings settings = realisticSceneSettings(12);
  ASSERT_GT(settings.plinth_height_m, 0.0);
  const SyntheticScene& scene = realisticScene(12);
  EXPECT_GT(scene.T_world_base.translation().z() - scene.floor_z_m,
            settings.plinth_height_m - 1e-6);
  const SyntheticScene again =
      makeSyntheticScene(test::kr5().model, test::kr5().kinematics, test::homePose(), settings);
  ASSERT_EQ(again.mesh.vertices.size(), scene.mesh.vertices.size());
  for (std::size_t i = 0; i < again.mesh.vertices.size(); i += 97)
    ASSERT_EQ(again.mesh.vertices[i], scene.mesh.vertices[i]);
}

TEST(SyntheticScene, RealisticDressPackIsKeptBesideTheArmWhereTheScanShowsIt) {
  // Seed 11 has a dress pack, seed 12 none (realisticSceneSettings: every other seed).
  ASSERT_TRUE(realisticSceneSettings(11).cables);
  ASSERT_FALSE(realisticSceneSettings(12).cables);
  const SyntheticScene& with = realisticScene(11);
  const SyntheticScene& without = realisticScene(12);
  ASSERT_FALSE(with.dress_pack.empty());
  EXPECT_TRUE(without.dress_pack.empty());
  // Beside the arm (the hoses run 15–19.5 cm off its axis), not on its surface.
  const PointCloud visual = sampleSurface(posedRobotMesh(test::kr5().model, test::kr5().kinematics,
                                                         test::homePose(), RobotGeometry::Visual),
                                          {.samples = 100000});
  const KdTree robot(visual.points);
  for (std::size_t i = 0; i < with.dress_pack.vertices.size(); i += 7)
    ASSERT_GE(robot.nearest(with.dress_pack.vertices[i], 0.3f * 0.3f).index, 0) << i;
  // The scan shows it: scan points within a voxel of the hoses and 5 cm off the robot, many
  // more than where the same hoses would lie in the scan without them.
  const PointCloud hoses = sampleSurface(with.dress_pack, {.samples = 20000});
  const float voxel = static_cast<float>(realisticSceneSettings(11).fusion_voxel_m);
  auto onHoses = [&](const SyntheticScene& scene) {
    const KdTree hose_tree(transformed(hoses, scene.T_world_base).points);
    const KdTree robot_world(transformed(visual, scene.T_world_base).points);
    std::size_t n = 0;
    for (const auto& p : scene.cloud.points)
      n += hose_tree.nearest(p, voxel * voxel).index >= 0 &&
           robot_world.nearest(p, 0.05f * 0.05f).index < 0;
    return n;
  };
  EXPECT_GT(onHoses(with), 5 * onHoses(without) + 20);
}

TEST(SyntheticScene, RejectsAWrongJointCount) {
  EXPECT_THROW(
      makeSyntheticScene(test::kr5().model, test::kr5().kinematics, Eigen::VectorXd(3), {}),
      std::invalid_argument);
}

}  // namespace
}  // namespace hg
