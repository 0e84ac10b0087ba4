#pragma once
/// RosLink: HandGuide's motion generator streaming to a ros_control robot (the UR, ABB and KUKA
/// ROS drivers and every ros_control hardware interface take these controllers):
/// - commands on `/NAME/command`, one per cycle: a one-point trajectory_msgs/JointTrajectory
///   (positions and velocities, time_from_start one cycle) for a JointTrajectoryController, or a
///   std_msgs/Float64MultiArray (positions in the model's joint order) for a
///   JointGroupPositionController;
/// - measured joints from sensor_msgs/JointState on `/joint_states`, mapped by joint name (other
///   joints in the message are ignored; a message lacking one of ours is counted bad).
///
/// States: connect() subscribes and advertises → Waiting; the first complete joint state puts
/// the generator at rest there → Connected, and commands flow; no joint state for
/// loss_timeout_s → Lost: the generator brakes to its shortest jerk-limited stop and the link
/// keeps commanding that stop until it rests, then sends nothing; joint states again → a new
/// start at the measured pose → Connected. Targets posted before Connected are dropped.
///
/// Threading (on top of robot_link.hpp and cyclic_link.hpp): the cyclic core's exchange runs on
/// the link's own thread ("hg-ros") on absolute deadlines of motion.cycle_s (cycle_timer.hpp); it
/// takes the joint-state callbacks from its own queue, so no roscpp thread touches the
/// generator. Publishing a ROS message allocates (roscpp does).

#include <memory>
#include <string>

#include "core/kinematics/kinematic_model.hpp"
#include "core/link/cyclic_link.hpp"
#include "core/motion/motion_types.hpp"
#include "core/session/link_factory.hpp"

namespace hg::ros_bridge {

struct RosLinkSettings {
  std::string controller = "position_trajectory_controller";  ///< commands on /NAME/command
  RosControllerType type = RosControllerType::Trajectory;
  std::string joint_states_topic = "/joint_states";
  double loss_timeout_s = 0.1;  ///< joint states stale this long → LinkState::Lost
  MotionSettings motion;        ///< generator limits and cycle (the command rate)
  std::string master_uri;       ///< empty: ROS_MASTER_URI
};

/// Empty when usable; otherwise what is wrong, naming the field and the value.
std::string validateRosLinkSettings(const RosLinkSettings& settings);

class RosLink final : public CyclicLink {
 public:
  /// Throws LoadError on bad settings. The model must outlive the link.
  RosLink(const KinematicModel& model, const RosLinkSettings& settings = {});
  ~RosLink() override;

  /// The topic commands go to ("/NAME/command").
  std::string commandTopic() const;

 private:
  struct Topics;
  /// Joins the ROS node (ros_runtime.hpp), subscribes and advertises (→ Waiting); an Error
  /// (→ Fault) when no master answers.
  Result<void> open() override;
  void close() override;
  /// One cycle on the link's own deadline: joint states in, the start and loss checks, one
  /// generator step, the command out.
  CycleOutcome exchange() override;

  std::unique_ptr<Topics> m_topics;
};

}  // namespace hg::ros_bridge
