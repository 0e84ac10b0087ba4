#include "widgets/viewport/mesh_lod.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace hg {
namespace {

using Triangle = Eigen::Matrix<std::uint32_t, 3, 1>;

ScanData clusterOnce(const ScanData& scan, const Eigen::Vector3f& origin, float cell) {
  std::unordered_map<std::uint64_t, std::uint32_t> cells;
  cells.reserve(scan.points.size() / 4);
  std::vector<std::uint32_t> cluster_of(scan.points.size());
  std::vector<Eigen::Vector3d> sum;
  std::vector<Eigen::Vector4d> color_sum;
  std::vector<std::uint32_t> count;
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const Eigen::Vector3f c = ((scan.points[i] - origin) / cell).array().floor();
    const std::uint64_t key = (static_cast<std::uint64_t>(c.x()) & 0x1fffff) |
                              ((static_cast<std::uint64_t>(c.y()) & 0x1fffff) << 21) |
                              ((static_cast<std::uint64_t>(c.z()) & 0x1fffff) << 42);
    auto [it, inserted] = cells.try_emplace(key, static_cast<std::uint32_t>(sum.size()));
    if (inserted) {
      sum.emplace_back(Eigen::Vector3d::Zero());
      color_sum.emplace_back(Eigen::Vector4d::Zero());
      count.push_back(0);
    }
    const std::uint32_t k = it->second;
    cluster_of[i] = k;
    sum[k] += scan.points[i].cast<double>();
    if (i < scan.colors.size()) color_sum[k] += scan.colors[i].cast<double>();
    ++count[k];
  }
  ScanData out;
  out.file = scan.file;
  out.points.resize(sum.size());
  out.colors.resize(sum.size());
  for (std::size_t k = 0; k < sum.size(); ++k) {
    out.points[k] = (sum[k] / count[k]).cast<float>();
    out.colors[k] = (color_sum[k] / count[k]).cast<float>();
  }
  out.triangles.reserve(scan.triangles.size() / 4);
  for (const Triangle& t : scan.triangles) {
    const Triangle r(cluster_of[t[0]], cluster_of[t[1]], cluster_of[t[2]]);
    if (r[0] != r[1] && r[1] != r[2] && r[0] != r[2]) out.triangles.push_back(r);
  }
  return out;
}

}  // namespace

ScanData clusterVertices(const ScanData& scan, std::size_t max_triangles, double* cell_m) {
  if (cell_m) *cell_m = 0.0;
  if (!scan.isMesh() || scan.triangles.size() <= max_triangles || max_triangles == 0) return scan;
  Eigen::AlignedBox3f box;
  for (const Eigen::Vector3f& p : scan.points) box.extend(p);
  // A surface of area A meshed with cells of size c has about 2·A/c² triangles; the box's
  // largest face stands in for A as the first guess.
  Eigen::Vector3f size = box.sizes();
  std::sort(size.data(), size.data() + 3);
  const double area = std::max(1e-6, static_cast<double>(size[1]) * size[2]);
  float cell = static_cast<float>(std::sqrt(2.0 * area / static_cast<double>(max_triangles)));
  for (int attempt = 0; attempt < 20; ++attempt, cell *= 1.5f) {
    ScanData out = clusterOnce(scan, box.min(), cell);
    if (out.triangles.size() <= max_triangles) {
      if (cell_m) *cell_m = cell;
      return out;
    }
  }
  return scan;
}

}  // namespace hg
