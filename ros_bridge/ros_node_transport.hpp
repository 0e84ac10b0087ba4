#pragma once
/// The ROS side of the RosNode (ros_node.hpp): topics, tf, the bag. Knows ROS, not the Session;
/// ROS-free in this header (C++17, like every file that includes ROS: see CMakeLists.txt).
///
/// Threading: one owner thread calls everything; spinOnce() runs the subscribers' callbacks
/// (the handlers) on that thread.

#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/guidance/active_zones.hpp"
#include "core/kinematics/kinematic_model.hpp"
#include "core/motion/joint_vector.hpp"

namespace hg::ros_bridge {

enum class HandSide { Left = 0, Right = 1 };

/// What the subscribers deliver.
struct NodeHandlers {
  /// A guidance point: the hand, the header stamp (0: none), the point and its frame_id.
  std::function<void(HandSide, double, const Eigen::Vector3d&, const std::string&)> point;
  std::function<void(HandSide, bool)> hold;
  std::function<void()> stop;
};

struct TransportSettings {
  std::string master_uri;  ///< empty: ROS_MASTER_URI
  std::string bag_file;    ///< empty: no recording
  std::string world_frame = "world";
};

class RosNodeTransport {
 public:
  RosNodeTransport();
  ~RosNodeTransport();
  RosNodeTransport(const RosNodeTransport&) = delete;
  RosNodeTransport& operator=(const RosNodeTransport&) = delete;

  /// Joins the ROS node, opens the bag, advertises and subscribes. False with `error`.
  bool start(const TransportSettings& settings, NodeHandlers handlers, std::string& error);
  /// Runs the callbacks that arrived (the handlers).
  void spinOnce();
  /// joint_states (measured q, q̇), joint_states_commanded and /tf from `data` (FK of q done).
  void publishJoints(const KinematicModel& model, const KinematicData& data, const JointVector& q,
                     const JointVector& velocity, const JointVector& commanded,
                     const Eigen::Isometry3d& T_world_base);
  void publishStatus(const std::string& json);
  void publishMarkers(const KinematicModel& model, const ActiveZones& zones, int held_frame);
  void publishScan(const std::vector<Eigen::Vector3f>& points_world);
  /// Closes the bag, leaves ROS.
  void stop();

  std::uint64_t published() const;
  /// The topic prefix ("/handguide").
  std::string ns() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace hg::ros_bridge
