#pragma once
/// Loading a robot model from URDF (through urdfdom) or xacro (through our expander).

#include <filesystem>
#include <map>
#include <string>

#include "core/model/package_resolver.hpp"
#include "core/model/robot_model.hpp"

namespace hg {

struct ModelLoadSettings {
  PackagePathSettings packages;                   ///< where package:// and $(find) look
  std::map<std::string, std::string> xacro_args;  ///< --arg name:=value
  bool load_meshes = true;                        ///< false: kinematics only, geometry left empty
  /// The SRDF with the named poses (srdf.hpp); empty: ROBOT.srdf beside the model, if any.
  std::filesystem::path srdf_file;
};

/// The model's URDF XML: the file as written, or a .xacro expanded. Throws LoadError.
std::string loadRobotXml(const std::filesystem::path& file, const ModelLoadSettings& settings = {});

/// Loads a `.urdf` or `.xacro` file, and the named poses of its SRDF (settings.srdf_file, or
/// the one srdfBeside() finds). Validates the whole description and throws LoadError with the
/// file, the line and the offending element on the first problem.
RobotModel loadRobotModel(const std::filesystem::path& file,
                          const ModelLoadSettings& settings = {});

/// Parses URDF XML text; `origin` names it in messages and anchors relative mesh paths.
RobotModel parseRobotModel(const std::string& urdf_xml, const std::filesystem::path& origin,
                           const ModelLoadSettings& settings = {});

}  // namespace hg
