#pragma once
/// The robot's named poses in the kinematic chain's joint order: the SRDF's group states
/// (core/model/srdf.hpp) read with the model, and the home pose every driver starts from.

#include <string>

#include "core/kinematics/kinematic_model.hpp"

namespace hg {

/// The home pose: the SRDF's group state "home" in the kinematic model's joint order (joints it
/// leaves out at zero, clamped into their limits), or, without one, all zeros clamped into the
/// limits; `from_srdf` says which, `source` says it in words.
struct HomePose {
  Eigen::VectorXd q;
  bool from_srdf = false;
  std::string source;  ///< "home in kr5_arc.srdf", or why there is none
};
HomePose homePose(const RobotModel& model, const KinematicModel& kinematics);

/// The named pose `name` in the kinematic model's joint order (joints it leaves out at zero,
/// clamped); false when the model has no such pose.
bool namedJoints(const RobotModel& model, const KinematicModel& kinematics, const std::string& name,
                 Eigen::VectorXd& q);

}  // namespace hg
