#pragma once
/// What a headset needs to draw the robot: the URDF with every mesh URI rewritten to a URL on
/// the workstation's server, and the files behind those URLs. The server serves
/// `<mesh_base_url>/<k>/<file name>` from `files[k]`; nothing else on disk is reachable.

#include <filesystem>
#include <string>
#include <vector>

#include "core/model/model_loader.hpp"
#include "core/model/robot_model.hpp"

namespace hg::headset {

struct RobotAssets {
  std::string urdf;                          ///< mesh URIs → `<mesh_base_url>/<k>/<name>`
  std::vector<std::filesystem::path> files;  ///< k → the mesh file on disk
  std::vector<std::string> names;            ///< k → the file name in the URL
};

/// Rewrites the model's URDF (xacro expanded) for `mesh_base_url` (e.g.
/// "http://127.0.0.1:8765/robot/meshes"). Throws LoadError when the URDF cannot be read.
RobotAssets buildRobotAssets(const RobotModel& model, const std::filesystem::path& model_file,
                             const ModelLoadSettings& settings, const std::string& mesh_base_url);

/// The file behind `<k>/<name>`, or empty when the path names none of the assets.
std::filesystem::path assetFile(const RobotAssets& assets, const std::string& relative_path);

}  // namespace hg::headset
