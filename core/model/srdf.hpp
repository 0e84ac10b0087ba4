#pragma once
/// Named poses from an SRDF, MoveIt's Semantic Robot Description Format: the `<group_state>`
/// elements (`<group_state name="home" group="manipulator"><joint name="joint_a1" value="0"/>…`)
/// beside the URDF. HandGuide reads only the group states; groups, end effectors and disabled
/// collisions are left to MoveIt. The bundled KR 5 ships `kr5_arc.srdf` with `home`, which the
/// app's Home button, the KUKA package's start pose and the demo use (home_pose.hpp).

#include <filesystem>
#include <string>
#include <vector>

#include "core/model/robot_model.hpp"

namespace hg {

/// The group states of SRDF text, each checked against `model`: every joint named must be a
/// movable joint of the model, its value finite and within the joint's limits, no joint twice in
/// one state and no state name twice. Throws LoadError naming `origin`, the line and the element.
std::vector<NamedPose> parseSrdf(const std::string& text, const std::string& origin,
                                 const RobotModel& model);
/// parseSrdf() of a file.
std::vector<NamedPose> loadSrdf(const std::filesystem::path& file, const RobotModel& model);

/// ROBOT.srdf beside ROBOT.urdf, ROBOT.xacro or ROBOT.urdf.xacro (also in the parent folder, as
/// ROS packages keep `urdf/` and `config/` apart: ../config/ROBOT.srdf); empty when none exists.
std::filesystem::path srdfBeside(const std::filesystem::path& model_file);

}  // namespace hg
