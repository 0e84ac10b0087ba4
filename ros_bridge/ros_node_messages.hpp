#pragma once
/// The ROS messages the node publishes, built from core types (internal to ros_bridge and its
/// tests: this header includes ROS).

#include <geometry_msgs/TransformStamped.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/PointCloud2.h>
#include <visualization_msgs/MarkerArray.h>

#include <Eigen/Geometry>
#include <vector>

#include "core/guidance/active_zones.hpp"
#include "core/kinematics/kinematic_model.hpp"
#include "core/motion/joint_vector.hpp"

namespace hg::ros_bridge {

/// Joint names and values (velocity when non-empty) stamped `stamp`.
sensor_msgs::JointState jointStateMessage(const KinematicModel& model, const JointVector& q,
                                          const JointVector& velocity, const ros::Time& stamp);

/// world → base (T_world_base), then parent → child for every frame below the base, posed by
/// `data` (forwardKinematics() already run): the tree robot_state_publisher would publish.
std::vector<geometry_msgs::TransformStamped> transformsOf(const KinematicModel& model,
                                                          const KinematicData& data,
                                                          const Eigen::Isometry3d& T_world_base,
                                                          const std::string& world_frame,
                                                          const ros::Time& stamp);

/// An x,y,z float32 cloud in `frame`.
sensor_msgs::PointCloud2 cloudMessage(const std::vector<Eigen::Vector3f>& points,
                                      const std::string& frame, const ros::Time& stamp);

/// One triangle-list marker per active zone in its link's frame; the held one (`held_frame`)
/// opaque orange, the others translucent green.
visualization_msgs::MarkerArray zoneMarkers(const KinematicModel& model, const ActiveZones& zones,
                                            int held_frame, const ros::Time& stamp);

}  // namespace hg::ros_bridge
