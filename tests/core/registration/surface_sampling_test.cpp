// Mesh → cloud: exact counts, points on the surface, area-uniform, outward normals, Poisson-disk
// spreads points out, same seed same samples.
#include <gtest/gtest.h>

#include "core/model/primitives.hpp"
#include "core/registration/kd_tree.hpp"
#include "core/registration/surface_sampling.hpp"

namespace hg {
namespace {

TEST(SurfaceSampling, PointsLieOnTheSurfaceWithOutwardNormals) {
  const TriangleMesh box = makeBox(2.0, 1.0, 0.5);  // centred at the origin
  SurfaceSamplingSettings settings;
  settings.samples = 5000;
  const PointCloud cloud = sampleSurface(box, settings);
  ASSERT_EQ(cloud.size(), 5000u);
  ASSERT_TRUE(cloud.hasNormals());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f p = cloud.points[i].cwiseAbs();
    const float off =
        std::min({std::abs(p.x() - 1.0f), std::abs(p.y() - 0.5f), std::abs(p.z() - 0.25f)});
    EXPECT_LT(off, 1e-5f) << i;
    EXPECT_NEAR(cloud.normals[i].norm(), 1.0f, 1e-5f);
    EXPECT_GT(cloud.normals[i].dot(cloud.points[i]), 0.0f);  // outward
  }
}

TEST(SurfaceSampling, IsAreaUniform) {
  // Two triangles, areas 1 and 3: a quarter of the samples on the first.
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {5, 0, 0}, {8, 0, 0}, {5, 2, 0}};
  mesh.triangles = {{0, 1, 2}, {3, 4, 5}};
  SurfaceSamplingSettings settings;
  settings.samples = 40000;
  const PointCloud cloud = sampleSurface(mesh, settings);
  std::size_t first = 0;
  for (const auto& p : cloud.points) first += p.x() < 2.0f;
  EXPECT_NEAR(static_cast<double>(first) / cloud.size(), 0.25, 0.01);
  // Uniform inside a triangle too: half the first triangle's samples have y < 2·(1 − 1/√2).
  std::size_t low = 0;
  for (const auto& p : cloud.points)
    low += p.x() < 2.0f && p.y() < 2.0f * (1.0f - 1.0f / std::sqrt(2.0f));
  EXPECT_NEAR(static_cast<double>(low) / static_cast<double>(first), 0.5, 0.02);
}

TEST(SurfaceSampling, SameSeedSameSamplesAndPrefixesAreUniform) {
  const TriangleMesh sphere = makeSphere(1.0, 24, 48);
  SurfaceSamplingSettings settings;
  settings.samples = 3000;
  settings.seed = 9;
  const PointCloud a = sampleSurface(sphere, settings), b = sampleSurface(sphere, settings);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a.points[i], b.points[i]);
  settings.seed = 10;
  EXPECT_NE(sampleSurface(sphere, settings).points[0], a.points[0]);
  // The first 300 are spread over the whole sphere (the output is shuffled).
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < 300; ++i) mean += a.points[i].cast<double>();
  EXPECT_LT((mean / 300.0).norm(), 0.15);
}

TEST(SurfaceSampling, PoissonDiskKeepsSamplesApart) {
  const TriangleMesh box = makeBox(1.0, 1.0, 1.0);
  SurfaceSamplingSettings settings;
  settings.samples = 2000;
  auto closest = [](const PointCloud& cloud) {
    const KdTree tree(cloud.points);
    double sum = 0.0, least = 1e9;
    KdTree::Neighbor found[2];
    for (const auto& p : cloud.points) {
      tree.knn(p, 2, found);
      sum += std::sqrt(found[1].distance2);
      least = std::min<double>(least, std::sqrt(found[1].distance2));
    }
    return std::make_pair(sum / static_cast<double>(cloud.size()), least);
  };
  const auto uniform = closest(sampleSurface(box, settings));
  settings.poisson_disk = true;
  const PointCloud blue = sampleSurface(box, settings);
  EXPECT_EQ(blue.size(), 2000u);
  const auto poisson = closest(blue);
  EXPECT_GT(poisson.first, 1.3 * uniform.first);
  EXPECT_GT(poisson.second, 5.0 * uniform.second);
}

TEST(SurfaceSampling, EmptyOrDegenerateMeshesGiveNothing) {
  EXPECT_TRUE(sampleSurface(TriangleMesh{}, {}).empty());
  TriangleMesh flat;
  flat.vertices = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}};
  flat.triangles = {{0, 1, 2}};
  EXPECT_TRUE(sampleSurface(flat, {}).empty());
}

TEST(SurfaceSampling, CancelsThroughTheProgressSink) {
  CancelFlag flag;
  flag.cancel();
  SurfaceSamplingSettings settings;
  settings.samples = 100000;
  EXPECT_TRUE(sampleSurface(makeBox(1, 1, 1), settings, &flag).empty());
}

}  // namespace
}  // namespace hg
