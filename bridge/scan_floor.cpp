#include "bridge/scan_floor.hpp"

#include <cmath>

#include "core/registration/cloud_ops.hpp"

namespace hg {
namespace {

constexpr std::size_t kSamples = 20000;
constexpr double kMaxTiltCos = 0.906;  // cos 25°

}  // namespace

std::optional<Eigen::Vector4d> findScanFloor(const ScanData& scan) {
  if (scan.points.size() < 500) return std::nullopt;
  PointCloud cloud;
  const std::size_t stride = std::max<std::size_t>(1, scan.points.size() / kSamples);
  for (std::size_t i = 0; i < scan.points.size(); i += stride)
    cloud.points.push_back(scan.points[i]);
  PlaneRemovalSettings settings;
  settings.min_points = cloud.size() / 20;
  settings.max_planes = 3;
  const PlaneRemovalResult planes = removeLargePlanes(cloud, settings);
  std::optional<Eigen::Vector4d> best;
  std::size_t best_inliers = 0;
  for (std::size_t k = 0; k < planes.planes.size(); ++k) {
    Eigen::Vector4d plane = planes.planes[k];
    if (std::abs(plane.z()) < kMaxTiltCos) continue;
    if (plane.z() < 0) plane = -plane;
    if (planes.inliers[k] > best_inliers) {
      best = plane;
      best_inliers = planes.inliers[k];
    }
  }
  return best;
}

Eigen::Isometry3d floorFrame(const Eigen::Vector4d& plane, const Eigen::Vector3d& near) {
  const Eigen::Vector3d n = plane.head<3>().normalized();
  const double d = plane[3] / plane.head<3>().norm();
  // The vertical line through `near` meets the plane where n·(x, y, z) + d = 0.
  Eigen::Vector3d origin = near;
  origin.z() = -(n.x() * near.x() + n.y() * near.y() + d) / n.z();
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - n * n.x();
  x.normalize();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = n.cross(x);
  T.linear().col(2) = n;
  T.translation() = origin;
  return T;
}

}  // namespace hg
