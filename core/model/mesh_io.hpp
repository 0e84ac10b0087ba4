#pragma once
/// Reading triangle meshes (STL, COLLADA, OBJ, PLY, ...) through assimp.

#include <Eigen/Core>
#include <filesystem>

#include "core/model/triangle_mesh.hpp"

namespace hg {

struct MeshLoadSettings {
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();  ///< the URDF's per-axis scale
  bool join_identical_vertices = true;  ///< weld equal vertices (assimp's JoinIdenticalVertices);
                                        ///< the scan readers (core/registration) never do
  bool use_cache = true;  ///< parse once, then read the parsed mesh from the disk cache
                          ///< (mesh_cache.hpp) until the file changes
};

/// Loads every mesh in `file`, merged into one, in metres. COLLADA units are honoured and the
/// COLLADA up-axis is ignored (as robotics loaders do). A file parsed before (and unchanged since)
/// comes from the mesh cache. Throws LoadError naming the file when it
/// is missing, unreadable, corrupt or truncated.
TriangleMesh loadMesh(const std::filesystem::path& file, const MeshLoadSettings& settings = {});

}  // namespace hg
