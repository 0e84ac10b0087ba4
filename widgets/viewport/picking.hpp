#pragma once
/// CPU picking: rays against meshes, spheres, rings, segments and planes, and against the posed
/// robot. Distances `t` are along the world ray (metres), whatever scale a mesh is drawn with.

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "core/kinematics/kinematic_model.hpp"
#include "core/model/robot_model.hpp"
#include "widgets/viewport/camera.hpp"

namespace hg {

/// Nearest hit of `ray` with `mesh` drawn at `T_world_mesh` (which may scale), both faces.
std::optional<double> intersectMesh(const Ray& ray, const TriangleMesh& mesh,
                                    const Eigen::Affine3d& T_world_mesh);
/// Nearest hit with a sphere (outside surface).
std::optional<double> intersectSphere(const Ray& ray, const Eigen::Vector3d& center, double radius);
/// Hit with a plane (either side); nullopt when parallel or behind the origin.
std::optional<double> intersectPlane(const Ray& ray, const Eigen::Vector3d& point,
                                     const Eigen::Vector3d& normal);
/// Hit with a circle of `radius` about `axis` through `center`, within `tolerance` of the circle.
std::optional<double> intersectRing(const Ray& ray, const Eigen::Vector3d& center,
                                    const Eigen::Vector3d& axis, double radius, double tolerance);
/// Closest approach of the ray to the segment a–b when it is within `tolerance`: the ray's t.
std::optional<double> intersectSegment(const Ray& ray, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, double tolerance);

struct RobotPick {
  int frame = -1;  ///< kinematic frame of the hit link, -1 for none
  double t = 0.0;  ///< along the ray
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< world frame
};

/// The nearest robot link under the ray. `T_base_link` per kinematic frame; the robot is drawn
/// at `T_world_display` (T_world_base with the display scale).
RobotPick pickRobot(const RobotModel& model, const KinematicModel& kinematics,
                    const std::vector<Eigen::Isometry3d>& T_base_link,
                    const Eigen::Affine3d& T_world_display, const Ray& ray);

}  // namespace hg
