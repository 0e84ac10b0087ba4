#pragma once
/// A spatial scan as the viewport draws it: points (or a mesh) in the world frame with one
/// colour per vertex, which registration may later set from the distance to the model.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace hg {

struct ScanData {
  std::filesystem::path file;
  std::vector<Eigen::Vector3f> points;                        ///< world frame, metres
  std::vector<Eigen::Vector4f> colors;                        ///< rgba in [0, 1], one per point
  std::vector<Eigen::Matrix<std::uint32_t, 3, 1>> triangles;  ///< empty for point clouds

  bool empty() const { return points.empty(); }
  bool isMesh() const { return !triangles.empty(); }
};

/// Loads a .ply/.obj/.stl/.pcd scan (meshes or vertex-only point clouds) and colours it by
/// height. Throws LoadError naming the file on failure.
ScanData loadScanData(const std::filesystem::path& file);
/// The default colouring: a neutral blue-grey ramp over the scan's height (world z).
void colorByHeight(ScanData& scan);

}  // namespace hg
