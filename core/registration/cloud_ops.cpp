#include "core/registration/cloud_ops.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "core/registration/kd_tree.hpp"
#include "core/registration/random.hpp"

namespace hg {

long firstNonFinite(const PointCloud& cloud) {
  for (std::size_t i = 0; i < cloud.points.size(); ++i)
    if (!cloud.points[i].allFinite()) return static_cast<long>(i);
  for (std::size_t i = 0; i < cloud.normals.size(); ++i)
    if (!cloud.normals[i].allFinite()) return static_cast<long>(i);
  return -1;
}

PointCloud cropSphere(const PointCloud& cloud, const Eigen::Vector3d& centre, double radius_m) {
  PointCloud out;
  const Eigen::Vector3f c = centre.cast<float>();
  const float r2 = static_cast<float>(radius_m * radius_m);
  const bool normals = cloud.hasNormals();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if ((cloud.points[i] - c).squaredNorm() > r2) continue;
    out.points.push_back(cloud.points[i]);
    if (normals) out.normals.push_back(cloud.normals[i]);
  }
  return out;
}

TriangleMesh cropSphere(const TriangleMesh& mesh, const Eigen::Vector3d& centre, double radius_m) {
  TriangleMesh out;
  const Eigen::Vector3f c = centre.cast<float>();
  const float r2 = static_cast<float>(radius_m * radius_m);
  std::vector<char> inside(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    inside[i] = (mesh.vertices[i] - c).squaredNorm() <= r2;
  std::vector<std::uint32_t> remap(mesh.vertices.size(), UINT32_MAX);
  auto use = [&](std::uint32_t v) {
    if (remap[v] == UINT32_MAX) {
      remap[v] = static_cast<std::uint32_t>(out.vertices.size());
      out.vertices.push_back(mesh.vertices[v]);
    }
    return remap[v];
  };
  for (const auto& t : mesh.triangles) {
    if (!inside[t[0]] && !inside[t[1]] && !inside[t[2]]) continue;
    out.triangles.emplace_back(use(t[0]), use(t[1]), use(t[2]));
  }
  return out;
}

namespace {

using VoxelKey = std::pair<std::uint64_t, std::uint32_t>;  ///< (voxel, point index)

/// Sorts keys given in rising index order by voxel, ties in index order: the order std::sort
/// gives the pairs. A stable least-significant-digit radix sort over the voxel's low `bits`,
/// 11 bits a pass.
void sortByVoxel(std::vector<VoxelKey>& keys, int bits) {
  constexpr int kDigit = 11;
  constexpr std::uint64_t kMask = (1u << kDigit) - 1;
  std::vector<VoxelKey> sorted(keys.size());
  std::vector<std::size_t> start(kMask + 2);
  for (int shift = 0; shift < bits; shift += kDigit) {
    std::fill(start.begin(), start.end(), 0);
    for (const VoxelKey& k : keys) ++start[((k.first >> shift) & kMask) + 1];
    for (std::size_t d = 1; d < start.size(); ++d) start[d] += start[d - 1];
    for (const VoxelKey& k : keys) sorted[start[(k.first >> shift) & kMask]++] = k;
    keys.swap(sorted);
  }
}

/// The bits `v` needs (0 for 0).
int bitWidth(std::uint64_t v) { return static_cast<int>(std::bit_width(v)); }

}  // namespace

PointCloud voxelDownsample(const PointCloud& cloud, double voxel_m) {
  if (!(voxel_m > 0.0) || cloud.empty()) return cloud;
  Eigen::Vector3f lo = cloud.points.front();
  for (const auto& p : cloud.points) lo = lo.cwiseMin(p);
  const float inv = static_cast<float>(1.0 / voxel_m);
  // 21 bits per axis: 2,097,152 voxels along each, far beyond any room at millimetre voxels.
  std::vector<std::uint64_t> cells(3 * cloud.size());
  std::uint64_t most[3] = {0, 0, 0};
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f g = ((cloud.points[i] - lo) * inv).array().floor();
    for (int k = 0; k < 3; ++k) {
      cells[3 * i + k] = static_cast<std::uint64_t>(std::clamp(g[k], 0.0f, 2097151.0f));
      most[k] = std::max(most[k], cells[3 * i + k]);
    }
  }
  // The voxel as (x, y, z) in as few bits as the cloud's extent needs, in the same order.
  const int y_shift = bitWidth(most[2]), x_shift = y_shift + bitWidth(most[1]);
  std::vector<VoxelKey> keys(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i)
    keys[i] = {(cells[3 * i] << x_shift) | (cells[3 * i + 1] << y_shift) | cells[3 * i + 2],
               static_cast<std::uint32_t>(i)};
  sortByVoxel(keys, x_shift + bitWidth(most[0]));
  PointCloud out;
  const bool normals = cloud.hasNormals();
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero(), nsum = Eigen::Vector3d::Zero();
    for (; j < keys.size() && keys[j].first == keys[i].first; ++j) {
      sum += cloud.points[keys[j].second].cast<double>();
      if (normals) {
        // Unsigned normals: align with the run's first before summing.
        Eigen::Vector3d n = cloud.normals[keys[j].second].cast<double>();
        if (j > i && n.dot(cloud.normals[keys[i].second].cast<double>()) < 0.0) n = -n;
        nsum += n;
      }
    }
    out.points.push_back((sum / static_cast<double>(j - i)).cast<float>());
    if (normals) {
      const double len = nsum.norm();
      out.normals.push_back(len > 1e-12 ? (nsum / len).cast<float>()
                                        : cloud.normals[keys[i].second]);
    }
    i = j;
  }
  return out;
}

PointCloud withNormals(const PointCloud& cloud, const KdTree& tree,
                       const NormalSettings& settings) {
  PointCloud out;
  out.points = cloud.points;
  out.normals.resize(cloud.size());
  const int k = std::clamp(settings.neighbors, 3, 64);
  KdTree::Neighbor found[64];
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const int count = tree.knn(cloud.points[i], k, found);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int j = 0; j < count; ++j) mean += cloud.points[found[j].index].cast<double>();
    mean /= std::max(1, count);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (int j = 0; j < count; ++j) {
      const Eigen::Vector3d d = cloud.points[found[j].index].cast<double>() - mean;
      cov += d * d.transpose();
    }
    Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
    if (count >= 3) {
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
      eig.computeDirect(cov);
      n = eig.eigenvectors().col(0);
    }
    if (settings.viewpoint && n.dot(*settings.viewpoint - cloud.points[i].cast<double>()) < 0.0)
      n = -n;
    out.normals[i] = n.cast<float>();
  }
  return out;
}

double medianSpacing(const PointCloud& cloud, const KdTree& tree, int probes) {
  if (cloud.size() < 2) return 0.0;
  const std::size_t step =
      std::max<std::size_t>(1, cloud.size() / static_cast<std::size_t>(probes));
  std::vector<float> d;
  KdTree::Neighbor found[2];
  for (std::size_t i = 0; i < cloud.size(); i += step)
    if (tree.knn(cloud.points[i], 2, found) == 2) d.push_back(std::sqrt(found[1].distance2));
  if (d.empty()) return 0.0;
  std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

PlaneRemovalResult removeLargePlanes(const PointCloud& cloud,
                                     const PlaneRemovalSettings& settings) {
  PlaneRemovalResult result;
  result.rest = cloud;
  Rng rng(settings.seed);
  const float band = static_cast<float>(settings.distance_m);
  for (int plane = 0; plane < settings.max_planes; ++plane) {
    const std::vector<Eigen::Vector3f>& pts = result.rest.points;
    const std::size_t n = pts.size();
    if (n < settings.min_points || n < 3) break;
    // Hypotheses scored on a fixed random subset; the winner counted on everything.
    std::vector<std::size_t> probe;
    for (std::size_t k = 0; k < std::min<std::size_t>(n, 1500); ++k) probe.push_back(rng.below(n));
    Eigen::Vector3f best_n = Eigen::Vector3f::UnitZ();
    float best_d = 0.0f;
    std::size_t best_count = 0;
    for (int it = 0; it < settings.iterations; ++it) {
      const Eigen::Vector3f& a = pts[rng.below(n)];
      const Eigen::Vector3f& b = pts[rng.below(n)];
      const Eigen::Vector3f& c = pts[rng.below(n)];
      Eigen::Vector3f normal = (b - a).cross(c - a);
      const float len = normal.norm();
      if (!(len > 1e-6f)) continue;
      normal /= len;
      const float d = -normal.dot(a);
      std::size_t count = 0;
      for (std::size_t i : probe) count += std::abs(normal.dot(pts[i]) + d) < band;
      if (count > best_count) {
        best_count = count;
        best_n = normal;
        best_d = d;
      }
    }
    // Least-squares refinement on the inliers (RANSAC's three points tilt the plane).
    Eigen::Vector4d fit(best_n.x(), best_n.y(), best_n.z(), best_d);
    for (int pass = 0; pass < 2; ++pass)
      fit = refinePlane(result.rest, fit, 1.5 * settings.distance_m);
    best_n = fit.head<3>().cast<float>();
    best_d = static_cast<float>(fit[3]);
    std::size_t inliers = 0;
    for (const auto& p : pts) inliers += std::abs(best_n.dot(p) + best_d) < band;
    if (inliers < settings.min_points) break;
    PointCloud rest;
    const bool normals = result.rest.hasNormals();
    for (std::size_t i = 0; i < n; ++i) {
      if (std::abs(best_n.dot(pts[i]) + best_d) < band) continue;
      rest.points.push_back(pts[i]);
      if (normals) rest.normals.push_back(result.rest.normals[i]);
    }
    result.planes.emplace_back(best_n.x(), best_n.y(), best_n.z(), best_d);
    result.inliers.push_back(inliers);
    result.rest = std::move(rest);
  }
  return result;
}

Eigen::Vector4d refinePlane(const PointCloud& cloud, const Eigen::Vector4d& plane, double band_m) {
  const Eigen::Vector3d n0 = plane.head<3>();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> near;
  for (const auto& p : cloud.points) {
    const Eigen::Vector3d x = p.cast<double>();
    if (std::abs(n0.dot(x) + plane[3]) >= band_m) continue;
    near.push_back(x);
    mean += x;
  }
  if (near.size() < 10) return plane;
  mean /= static_cast<double>(near.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& x : near) cov += (x - mean) * (x - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(cov);
  Eigen::Vector3d n = eig.eigenvectors().col(0);
  if (n.dot(n0) < 0.0) n = -n;
  return {n.x(), n.y(), n.z(), -n.dot(mean)};
}

Eigen::Vector3d covarianceEigenvalues(const PointCloud& cloud) {
  if (cloud.empty()) return Eigen::Vector3d::Zero();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : cloud.points) mean += p.cast<double>();
  mean /= static_cast<double>(cloud.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : cloud.points) {
    const Eigen::Vector3d d = p.cast<double>() - mean;
    cov += d * d.transpose();
  }
  cov /= static_cast<double>(cloud.size());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(cov);
  return eig.eigenvalues();
}

}  // namespace hg
