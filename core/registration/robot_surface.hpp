#pragma once
/// The robot's surface at given joint values, as one triangle mesh in the base frame.

#include <Eigen/Core>

#include "core/kinematics/kinematic_model.hpp"
#include "core/model/robot_model.hpp"

namespace hg {

/// Which of a link's geometries to use.
enum class RobotGeometry { Visual, Collision };

/// Every link's visual (or collision) geometry posed at `q`, merged, in the chain's base frame.
/// Links off the chain sit at their zero pose.
TriangleMesh posedRobotMesh(const RobotModel& model, const KinematicModel& kinematics,
                            const Eigen::VectorXd& q, RobotGeometry geometry);

}  // namespace hg
