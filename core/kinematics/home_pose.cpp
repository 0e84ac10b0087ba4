#include "core/kinematics/home_pose.hpp"

namespace hg {

bool namedJoints(const RobotModel& model, const KinematicModel& kinematics, const std::string& name,
                 Eigen::VectorXd& q) {
  for (const NamedPose& pose : model.named_poses) {
    if (pose.name != name) continue;
    q = Eigen::VectorXd::Zero(kinematics.dof());
    for (const auto& [joint, value] : pose.joints)
      for (int i = 0; i < kinematics.dof(); ++i)
        if (kinematics.joint_names[i] == joint) q[i] = value;
    q = kinematics.clampToLimits(q);
    return true;
  }
  return false;
}

HomePose homePose(const RobotModel& model, const KinematicModel& kinematics) {
  HomePose home;
  if (namedJoints(model, kinematics, "home", home.q)) {
    home.from_srdf = true;
    home.source = "home in " + model.semantic_file.filename().string();
    return home;
  }
  home.q = kinematics.clampToLimits(Eigen::VectorXd::Zero(kinematics.dof()));
  home.source = model.semantic_file.empty()
                    ? "no SRDF beside the model: home is every joint at zero, within its limits"
                    : model.semantic_file.filename().string() +
                          " has no group state \"home\": home is every joint at zero, within its "
                          "limits";
  return home;
}

}  // namespace hg
