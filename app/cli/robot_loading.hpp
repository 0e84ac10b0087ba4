#pragma once
/// Loading MODEL for a command: the shared options --package-path, --arg, --base and --tip.

#include <filesystem>
#include <set>
#include <string>

#include "app/cli/arguments.hpp"
#include "core/kinematics/kinematic_model.hpp"
#include "core/model/chain.hpp"
#include "core/model/model_loader.hpp"
#include "core/model/robot_model.hpp"

namespace hg::cli {

/// Option names every model-taking command accepts.
std::set<std::string> robotOptions();
/// The option help lines that go with robotOptions().
std::string robotOptionsHelp();

struct LoadedRobot {
  RobotModel model;
  Chain chain;
  KinematicModel kinematics;
};

/// The bundled KR 5 arc URDF (the embedded default when MODEL is omitted).
std::filesystem::path bundledKr5();
/// The model file (positional 0, or the bundled KR 5 when absent).
std::filesystem::path modelFile(const Arguments& args);
/// Package paths and xacro arguments from the shared options.
ModelLoadSettings modelLoadSettings(const Arguments& args, bool load_meshes);
/// Loads MODEL (positional 0, or the bundled KR 5 when absent) with the shared options.
LoadedRobot loadRobot(const Arguments& args, bool load_meshes);
/// A joint vector option's text (e.g. --joints): the model's dimension of comma-separated values,
/// or the name of one of the robot's named poses (its SRDF's group states: "home").
Eigen::VectorXd jointsValue(const std::string& text, const std::string& option,
                            const RobotModel& model, const KinematicModel& kinematics);
/// The option `name` parsed by jointsValue(); a usage error when it is missing.
Eigen::VectorXd jointsOption(const Arguments& args, const std::string& name,
                             const RobotModel& model, const KinematicModel& kinematics);

}  // namespace hg::cli
