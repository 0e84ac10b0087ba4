#include "bridge/scan_data.hpp"

#include <algorithm>

#include "core/registration/scan_io.hpp"

namespace hg {

ScanData loadScanData(const std::filesystem::path& file) {
  Scan scan = loadScan(file);  // reads vertex-only PLY clouds too (assimp's loadMesh does not)
  ScanData data;
  data.file = file;
  if (scan.isMesh()) {
    data.points = std::move(scan.mesh.vertices);
    data.triangles = std::move(scan.mesh.triangles);
  } else {
    data.points = std::move(scan.cloud.points);
  }
  colorByHeight(data);
  return data;
}

void colorByHeight(ScanData& scan) {
  float lo = 0, hi = 1;
  if (!scan.points.empty()) {
    const auto [min_it, max_it] = std::minmax_element(
        scan.points.begin(), scan.points.end(),
        [](const Eigen::Vector3f& a, const Eigen::Vector3f& b) { return a.z() < b.z(); });
    lo = min_it->z();
    hi = std::max(max_it->z(), lo + 1e-3f);
  }
  scan.colors.resize(scan.points.size());
  const Eigen::Vector4f low(0.35f, 0.45f, 0.55f, 1.0f), high(0.78f, 0.84f, 0.88f, 1.0f);
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const float s = (scan.points[i].z() - lo) / (hi - lo);
    scan.colors[i] = low + s * (high - low);
  }
}

}  // namespace hg
