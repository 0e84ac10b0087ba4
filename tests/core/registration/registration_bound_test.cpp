// The 95 % bound's parts (core/registration/registration_bound.hpp) against hand-computed
// figures: a mesh's resolution is its median edge near the robot, a cloud has none; the bound
// inflates σ by the mesh's resolution over the scan spacing and adds, on a mesh, a systematic
// term, the map's bend and a least rotation in quadrature. Its calibration is the bench's
// (tests/bench/RESULTS.md).
#include <gtest/gtest.h>

#include <cmath>

#include "core/registration/registration_bound.hpp"

namespace hg {
namespace {

/// A flat grid of `n`×`n` squares of edge `edge_m`, two triangles each, from the origin.
Scan gridMesh(int n, float edge_m) {
  Scan scan;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) scan.mesh.vertices.emplace_back(edge_m * i, edge_m * j, 0.0f);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const auto a = static_cast<std::uint32_t>(i * (n + 1) + j);
      const auto b = a + static_cast<std::uint32_t>(n + 1);
      scan.mesh.triangles.emplace_back(a, b, a + 1);
      scan.mesh.triangles.emplace_back(a + 1, b, b + 1);
    }
  return scan;
}

TEST(RegistrationBound, AMeshsResolutionIsItsMedianEdgeNearTheRobot) {
  const Scan grid = gridMesh(50, 0.03f);  // per triangle two 3 cm sides and a 4.2 cm diagonal
  EXPECT_NEAR(meshResolution(grid, Eigen::Vector3d(0.75, 0.75, 0), 0.5), 0.03, 1e-6);
  EXPECT_EQ(meshResolution(grid, Eigen::Vector3d(10, 10, 0), 0.5), 0.0);  // no triangle there
  Scan cloud;
  cloud.cloud.points = {Eigen::Vector3f::Zero(), Eigen::Vector3f::Ones()};
  EXPECT_EQ(meshResolution(cloud, Eigen::Vector3d::Zero(), 5.0), 0.0);
}

TEST(RegistrationBound, InflatesSigmaByTheResolutionOverTheSpacingAndAddsTheMeshsOwnError) {
  // A cloud: independent points, no fused map's terms (even with a bend); the factors 6.5, 5.5.
  const RegistrationBound cloud = registrationBound(1.0, 0.1, 0.012, 0.0, 1.4, 0.002);
  EXPECT_NEAR(cloud.mm, 6.5, 1e-12);
  EXPECT_NEAR(cloud.deg, 0.55, 1e-12);
  // A 3 cm mesh sampled 1.5 cm apart, planes bent by 2 mm RMS: σ × 2; 0.08 × 30 mm, 7 × 2 mm
  // and the least 3 mm; 0.675 × 0.03 / 1.4 rad and the least 0.2°.
  const RegistrationBound mesh = registrationBound(1.0, 0.1, 0.015, 0.03, 1.4, 0.002);
  EXPECT_NEAR(mesh.mm, std::sqrt(13.0 * 13.0 + 2.4 * 2.4 + 14.0 * 14.0 + 3.0 * 3.0), 1e-9);
  const double turn_deg = 0.675 * 0.03 / 1.4 * 180.0 / M_PI;
  EXPECT_NEAR(mesh.deg, std::sqrt(1.1 * 1.1 + turn_deg * turn_deg + 0.2 * 0.2), 1e-9);
  // A mesh finer than the spacing inflates nothing; unbent planes add nothing.
  EXPECT_NEAR(registrationBound(1.0, 0.1, 0.02, 0.01, 1.4, 0.0).mm,
              std::sqrt(6.5 * 6.5 + 0.8 * 0.8 + 3.0 * 3.0), 1e-9);
}

}  // namespace
}  // namespace hg
