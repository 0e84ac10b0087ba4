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
};

/// Loads every mesh in `file`, merged into one, in metres. COLLADA units are honoured and the
/// COLLADA up-axis is ignored (as robotics loaders do). Throws LoadError naming the file when it
/// is missing, unreadable, corrupt or truncated.
TriangleMesh loadMesh(const std::filesystem::path& file, const MeshLoadSettings& settings = {});

}  // namespace hg
