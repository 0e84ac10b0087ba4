#include "core/model/robot_model.hpp"

namespace hg {

int RobotModel::linkIndex(const std::string& link_name) const {
  for (std::size_t i = 0; i < links.size(); ++i)
    if (links[i].name == link_name) return static_cast<int>(i);
  return -1;
}

int RobotModel::jointIndex(const std::string& joint_name) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == joint_name) return static_cast<int>(i);
  return -1;
}

int RobotModel::parentJoint(int link) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].child_link == link) return static_cast<int>(i);
  return -1;
}

}  // namespace hg
