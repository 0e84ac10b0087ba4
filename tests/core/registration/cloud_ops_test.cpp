// Cloud preparation and visibility: crop, voxel grid, PCA normals, plane removal, z-buffer.
#include <gtest/gtest.h>

#include "core/model/primitives.hpp"
#include "core/registration/cloud_ops.hpp"
#include "core/registration/depth_image.hpp"
#include "core/registration/kd_tree.hpp"
#include "core/registration/random.hpp"
#include "core/registration/surface_sampling.hpp"

namespace hg {
namespace {

PointCloud noisyFloor(Rng& rng, int n, float z, float sigma) {
  PointCloud cloud;
  for (int i = 0; i < n; ++i)
    cloud.points.emplace_back(static_cast<float>(rng.uniform(-2, 2)),
                              static_cast<float>(rng.uniform(-2, 2)),
                              z + sigma * static_cast<float>(rng.normal()));
  return cloud;
}

TEST(CloudOps, CropAndVoxelGrid) {
  PointCloud cloud;
  cloud.points = {{0, 0, 0}, {0.004f, 0, 0}, {0.5f, 0, 0}, {3, 0, 0}};
  EXPECT_EQ(cropSphere(cloud, Eigen::Vector3d::Zero(), 1.0).size(), 3u);
  const PointCloud grid = voxelDownsample(cloud, 0.01);
  ASSERT_EQ(grid.size(), 3u);
  EXPECT_TRUE(grid.points[0].isApprox(Eigen::Vector3f(0.002f, 0, 0)));  // the centroid
  EXPECT_EQ(voxelDownsample(cloud, 0.0).size(), 4u);
  PointCloud bad = cloud;
  bad.points[2].y() = std::nanf("");
  EXPECT_EQ(firstNonFinite(bad), 2);
  EXPECT_EQ(firstNonFinite(cloud), -1);
}

TEST(CloudOps, NormalsOfAPlaneAndItsPlaneRemoval) {
  Rng rng(2);
  PointCloud cloud = noisyFloor(rng, 4000, -1.5f, 0.005f);
  const KdTree tree(cloud.points);
  NormalSettings settings;
  settings.neighbors = 15;
  settings.viewpoint = Eigen::Vector3d(0, 0, 0);
  const PointCloud with = withNormals(cloud, tree, settings);
  double dot = 0;
  for (const auto& n : with.normals) dot += n.z();
  EXPECT_GT(dot / static_cast<double>(with.size()), 0.97);  // up, towards the viewpoint
  EXPECT_NEAR(medianSpacing(cloud, tree), 0.035, 0.02);
  // A box on the floor survives plane removal; the floor goes.
  PointCloud box = sampleSurface(makeBox(0.3, 0.3, 0.3), {.samples = 600});
  for (auto& p : box.points) cloud.points.push_back(p + Eigen::Vector3f(0, 0, -1.35f));
  PlaneRemovalSettings planes;
  planes.max_planes = 1;
  const PlaneRemovalResult result = removeLargePlanes(cloud, planes);
  ASSERT_EQ(result.planes.size(), 1u);
  EXPECT_NEAR(std::abs(result.planes[0][2]), 1.0, 1e-3);
  EXPECT_NEAR(result.planes[0][3] / result.planes[0][2], 1.5, 0.005);
  EXPECT_GT(result.rest.size(), 450u);
  EXPECT_LT(result.rest.size(), 700u);
  const Eigen::Vector3d eig = covarianceEigenvalues(noisyFloor(rng, 2000, 0.0f, 0.001f));
  EXPECT_LT(std::sqrt(eig[0]), 0.002);
}

TEST(DepthImage, OccludersHidePointsBehindThem) {
  DepthImage depth(DepthCamera::lookAt({0, 0, 0}, {5, 0, 0}, 1.0, 128));
  TriangleMesh wall = makeBox(0.1, 1.0, 1.0);
  for (auto& v : wall.vertices) v += Eigen::Vector3f(2, 0, 0);
  depth.render(wall);
  EXPECT_TRUE(depth.visible({1.95f, 0.1f, 0.1f}, 0.01f));   // on the wall's front face
  EXPECT_FALSE(depth.visible({3.0f, 0.0f, 0.0f}, 0.01f));   // behind it
  EXPECT_TRUE(depth.visible({3.0f, 1.2f, 0.0f}, 0.01f));    // beside it
  EXPECT_FALSE(depth.visible({-1.0f, 0.0f, 0.0f}, 0.01f));  // behind the camera
  CubeDepthImage cube({0, 0, 0}, 128);
  cube.render(wall);
  EXPECT_FALSE(cube.visible({3.0f, 0.0f, 0.0f}, 0.01f));
  EXPECT_TRUE(cube.visible({-3.0f, 0.0f, 0.0f}, 0.01f));
  EXPECT_TRUE(cube.visible({0.0f, 0.0f, 2.0f}, 0.01f));
}

}  // namespace
}  // namespace hg
