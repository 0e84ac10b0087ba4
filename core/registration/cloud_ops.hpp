#pragma once
/// Plain point-cloud preparation steps: finiteness check, crop, voxel grid, normals, spacing.

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/model/triangle_mesh.hpp"
#include "core/registration/point_cloud.hpp"

namespace hg {

class KdTree;

/// Index of the first point (or normal) with a NaN or infinite coordinate, or −1.
long firstNonFinite(const PointCloud& cloud);
/// Points within `radius_m` of `centre` (normals kept).
PointCloud cropSphere(const PointCloud& cloud, const Eigen::Vector3d& centre, double radius_m);
/// Triangles with at least one vertex within `radius_m` of `centre` (vertices re-indexed).
TriangleMesh cropSphere(const TriangleMesh& mesh, const Eigen::Vector3d& centre, double radius_m);
/// One point per occupied voxel of edge `voxel_m`: the centroid (normals averaged). Output order
/// is deterministic (sorted by voxel). `voxel_m` ≤ 0 returns the input.
PointCloud voxelDownsample(const PointCloud& cloud, double voxel_m);

/// How withNormals() estimates normals.
struct NormalSettings {
  int neighbors = 12;                        ///< k of the k-nearest neighbourhood
  std::optional<Eigen::Vector3d> viewpoint;  ///< flip normals to face it (unsigned otherwise)
};

/// The cloud with PCA normals (smallest-eigenvalue direction of each neighbourhood).
PointCloud withNormals(const PointCloud& cloud, const KdTree& tree, const NormalSettings& settings);
/// Median distance from a point to its nearest neighbour, over up to `probes` points, metres.
double medianSpacing(const PointCloud& cloud, const KdTree& tree, int probes = 2000);
/// Which planes removeLargePlanes() takes out.
struct PlaneRemovalSettings {
  double distance_m = 0.02;      ///< plane inlier band, ± metres
  std::size_t min_points = 400;  ///< smaller planes are kept (a robot's faces are small)
  int max_planes = 4;
  int iterations = 300;  ///< RANSAC hypotheses per plane
  std::uint64_t seed = 1;
};

/// The cloud without its large planes, and the planes.
struct PlaneRemovalResult {
  PointCloud rest;                      ///< everything off the removed planes
  std::vector<Eigen::Vector4d> planes;  ///< n·p + d = 0, |n| = 1
  std::vector<std::size_t> inliers;     ///< points removed with each plane
};

/// Removes the large planes (floor, walls, table tops) by repeated RANSAC.
PlaneRemovalResult removeLargePlanes(const PointCloud& cloud, const PlaneRemovalSettings& settings);
/// The least-squares plane through the points within `band_m` of `plane` (n·p + d = 0), with n
/// on the same side as the input's; the input when fewer than 10 points are that close.
Eigen::Vector4d refinePlane(const PointCloud& cloud, const Eigen::Vector4d& plane, double band_m);
/// Eigenvalues of the cloud's covariance, ascending (m²): a planar cloud has λ0 ≈ 0.
Eigen::Vector3d covarianceEigenvalues(const PointCloud& cloud);

}  // namespace hg
