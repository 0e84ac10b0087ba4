// How far a fused map bends (core/registration/map_bend.hpp) against planes made with a known
// bend: a flat noisy floor shows none, a floor bent by a known height field shows the RMS of
// that field's departure from its best plane (computed here on its own), a wall counts alike,
// and planes too small or too far away do not count.
#include <gtest/gtest.h>

#include <cmath>

#include "core/registration/map_bend.hpp"
#include "core/registration/random.hpp"

namespace hg {
namespace {

/// A 3 m square floor at z = 0 around the origin, 2 cm apart, with `noise_m` normal noise and the
/// height `bend(x, y)` added.
template <typename Bend>
PointCloud floorCloud(double noise_m, Bend bend) {
  PointCloud cloud;
  Rng rng(7);
  for (double x = -1.5; x <= 1.5; x += 0.02)
    for (double y = -1.5; y <= 1.5; y += 0.02)
      cloud.points.emplace_back(static_cast<float>(x), static_cast<float>(y),
                                static_cast<float>(bend(x, y) + noise_m * rng.normal()));
  return cloud;
}

const std::vector<Eigen::Vector4d> kFloor = {Eigen::Vector4d(0, 0, 1, 0)};

TEST(MapBend, AFlatNoisyFloorShowsNoBend) {
  const PointCloud cloud = floorCloud(0.005, [](double, double) { return 0.0; });
  EXPECT_LT(mapBend(cloud, kFloor, Eigen::Vector3d::Zero(), 2.0), 0.0003);
}

TEST(MapBend, ABentFloorShowsTheRmsOfItsDepartureFromItsBestPlane) {
  // A bowl h = a·(x² + y²) over the disc of radius R: its best plane is the mean height
  // a·R²/2, the RMS departure a·R²/sqrt(12) (the variance of r² over a disc is R⁴/12).
  const double a = 0.008, R = 1.4;
  const PointCloud cloud =
      floorCloud(0.005, [a](double x, double y) { return a * (x * x + y * y); });
  const double expected = a * R * R / std::sqrt(12.0);
  EXPECT_NEAR(mapBend(cloud, kFloor, Eigen::Vector3d::Zero(), R), expected, 0.1 * expected);
  // A tilt is no bend.
  const PointCloud tilted =
      floorCloud(0.005, [](double x, double y) { return 0.01 * x - 0.005 * y; });
  EXPECT_LT(mapBend(tilted, kFloor, Eigen::Vector3d::Zero(), R), 0.0003);
}

TEST(MapBend, AWallCountsAsTheFloorAndSmallOrFarPlanesDoNot) {
  const double a = 0.008, R = 1.4;
  PointCloud wall = floorCloud(0.0, [a](double x, double y) { return a * (x * x + y * y); });
  for (auto& p : wall.points) p = Eigen::Vector3f(p.z() + 2.0f, p.x(), p.y());  // x = 2 + h
  const std::vector<Eigen::Vector4d> wall_plane = {Eigen::Vector4d(1, 0, 0, -2)};
  const double expected = a * R * R / std::sqrt(12.0);
  EXPECT_NEAR(mapBend(wall, wall_plane, Eigen::Vector3d(2, 0, 0), R), expected, 0.1 * expected);
  // Within 0.4 m of the centre the wall spans less than 1 m: it does not count.
  EXPECT_EQ(mapBend(wall, wall_plane, Eigen::Vector3d(2, 0, 0), 0.4), 0.0);
  // No plane point within the radius.
  EXPECT_EQ(mapBend(wall, wall_plane, Eigen::Vector3d(-5, 0, 0), 2.0), 0.0);
}

}  // namespace
}  // namespace hg
