// Synthetic scans: size, ground truth, viewpoints, the table gap, determinism and the mesh form.
#include <gtest/gtest.h>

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

TEST(SyntheticScene, RejectsAWrongJointCount) {
  EXPECT_THROW(
      makeSyntheticScene(test::kr5().model, test::kr5().kinematics, Eigen::VectorXd(3), {}),
      std::invalid_argument);
}

}  // namespace
}  // namespace hg
