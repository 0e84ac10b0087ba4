#pragma once
/// Reading and writing headset scans: spatial meshes (PLY, OBJ, STL — ASCII and binary) and point
/// clouds (PLY, PCD — ascii, binary and binary_compressed). Own readers: a 1-million-triangle
/// binary mesh loads in well under a second, and every damaged file gets a message naming it.

#include <filesystem>

#include "core/model/triangle_mesh.hpp"
#include "core/registration/point_cloud.hpp"

namespace hg {

/// What a scan file holds: a mesh when it has faces, otherwise a cloud.
struct Scan {
  std::filesystem::path file;
  TriangleMesh mesh;  ///< world frame, metres (empty for clouds)
  PointCloud cloud;   ///< world frame, metres (empty for meshes; normals when the file has them)

  bool isMesh() const { return !mesh.triangles.empty(); }
  /// Points (clouds) or vertices (meshes).
  std::size_t pointCount() const { return isMesh() ? mesh.vertices.size() : cloud.size(); }
};

/// Loads a .ply, .obj, .stl or .pcd file. Throws LoadError naming the file and the problem when
/// it is missing, empty, truncated or corrupt. PCD points marked invalid (NaN, in clouds that are
/// not "dense") are dropped, as PCL does; anything else is kept as written.
Scan loadScan(const std::filesystem::path& file);

/// How saveCloud() and saveMesh() write.
struct ScanSaveSettings {
  bool binary = true;  ///< binary PLY/PCD/STL; false: ASCII
};

/// Writes a cloud as .ply or .pcd (normals included when present). Throws LoadError on failure.
void saveCloud(const std::filesystem::path& file, const PointCloud& cloud,
               const ScanSaveSettings& settings = {});
/// Writes a mesh as .ply, .obj or .stl. Throws LoadError on failure.
void saveMesh(const std::filesystem::path& file, const TriangleMesh& mesh,
              const ScanSaveSettings& settings = {});

}  // namespace hg
