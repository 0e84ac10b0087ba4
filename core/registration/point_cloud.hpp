#pragma once
/// A point cloud as registration uses it: float positions and optional unit normals.

#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

namespace hg {

/// Points and, optionally, one unit normal per point.
struct PointCloud {
  std::vector<Eigen::Vector3f> points;   ///< metres
  std::vector<Eigen::Vector3f> normals;  ///< unit; empty, or one per point

  std::size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
  bool hasNormals() const { return !normals.empty() && normals.size() == points.size(); }
};

/// The cloud mapped by `T` (normals rotated).
PointCloud transformed(const PointCloud& cloud, const Eigen::Isometry3d& T);

}  // namespace hg
