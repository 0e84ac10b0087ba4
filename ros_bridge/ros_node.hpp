#pragma once
/// HandGuide as a ROS node (`serve --ros [MASTER_URI]`): what RViz, rosbag and a ROS-based
/// headset bridge see. Topics (under the node's name, /handguide):
/// - publishes `joint_states` and `joint_states_commanded` (sensor_msgs/JointState, measured and
///   commanded joints by name), `/tf` (world → base from T_world_base, and every link of the chain
///   from the measured joints, parent → child as robot_state_publisher does), `scan`
///   (sensor_msgs/PointCloud2 in the world frame, latched), `markers`
///   (visualization_msgs/MarkerArray: the active zones, the held link's highlighted) and `status`
///   (std_msgs/String, one JSON object: motion, held_link, controller, robot_link, placement,
///   last_error);
/// - subscribes `left_hand/point` and `right_hand/point` (geometry_msgs/PointStamped: the
///   guidance point, frame_id `world` for the headset's world frame (z up) or the robot's base
///   link for the base frame), `left_hand/hold` and `right_hand/hold` (std_msgs/Bool: the grab),
///   and `stop` (std_msgs/Empty). They drive the session exactly as the headset protocol's hand
///   messages do: the hand that took hold guides until it lets go, a hold false releases, no
///   point for the session's hand timeout (100 ms) while holding is lost tracking, world-frame
///   points move a real robot only after an accepted registration or a manual placement.
/// - `--rosbag FILE`: every message it publishes is also written to FILE (rosbag v2.0).
///
/// Threading: one owner thread (the session's) calls everything; spinOnce() runs the ROS
/// callbacks on that thread, so the session is never touched by roscpp's threads.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "core/session/session.hpp"

namespace hg::ros_bridge {

struct RosNodeSettings {
  std::string master_uri;  ///< empty: ROS_MASTER_URI
  std::string bag_file;    ///< empty: no recording
  std::string world_frame = "world";
  double state_rate_hz = 50.0;   ///< joint states, tf and status
  double marker_rate_hz = 10.0;  ///< active-zone markers
};

struct RosNodeCounters {
  std::uint64_t hand_points = 0;     ///< guidance points received
  std::uint64_t refused_points = 0;  ///< points in an unknown frame, or refused by a rule
  std::uint64_t stops = 0;           ///< stop messages
  std::uint64_t published = 0;       ///< messages published (each also bagged when recording)
};

class RosNode {
 public:
  /// The session must outlive the node.
  RosNode(Session& session, RosNodeSettings settings);
  ~RosNode();
  RosNode(const RosNode&) = delete;
  RosNode& operator=(const RosNode&) = delete;

  /// Joins the ROS node (ros_runtime.hpp), advertises, subscribes and opens the bag; the error
  /// says why not (no master answers, the bag cannot be written).
  Result<void> start();
  /// Owner thread, at ≥ 100 Hz: hand and stop callbacks into the session; publishes at the rates.
  void spinOnce();
  /// The scan to publish (world frame, metres), latched, once per call.
  void setScan(const std::vector<Eigen::Vector3f>& points_world);
  /// The driver passes on the session's events (it owns takeEvents()): refusals and stops
  /// become the status topic's last_error.
  void noteEvents(const std::vector<SessionEvent>& events);
  /// Closes the bag and leaves ROS.
  void stop();

  RosNodeCounters counters() const;
  /// The topic prefix ("/handguide").
  std::string ns() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace hg::ros_bridge
