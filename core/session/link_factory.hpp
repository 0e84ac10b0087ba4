#pragma once
/// The one place that turns a robot-link spec into a RobotLink, for every driver (`serve`,
/// `trajectory replay`, the desktop app):
/// - `sim`: the simulated KR 5 (real time, or stepped for tests);
/// - `rsi:HOST:PORT`: our KUKA RSI server bound to HOST:PORT (an empty HOST means 0.0.0.0);
/// - `ros`: a ros_control robot through ROS_MASTER_URI. Core has no ROS: the ROS bridge
/// (ros_bridge)
///   registers its maker with registerLinkMaker(), and a program without it reports so.

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

#include "core/kinematics/kinematic_model.hpp"
#include "core/link/robot_link.hpp"
#include "core/motion/motion_types.hpp"

namespace hg {

/// A spec that cannot be parsed; the message names the spec and what is wrong.
class LinkSpecError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Which ros_control controller a ROS robot is commanded through.
enum class RosControllerType {
  Trajectory,  ///< JointTrajectoryController: a one-point trajectory_msgs/JointTrajectory
  Group        ///< JointGroupPositionController: std_msgs/Float64MultiArray
};

struct LinkSpec {
  enum class Kind { Simulated, Rsi, Ros };
  Kind kind = Kind::Simulated;
  std::string host;                 ///< RSI: the address our server binds
  int port = 0;                     ///< RSI: the UDP port
  std::string sen_type = "ImFree";  ///< RSI: the controller's SENTYPE
  double max_correction_deg = 90;   ///< RSI: the AXISCORR window around the start pose, deg
  double cycle_s = 0;  ///< RSI: the controller's cycle (0.004 or 0.012); 0: the motion cycle
  std::string ros_controller =
      "position_trajectory_controller";  ///< ROS: commands on /NAME/command
  RosControllerType ros_controller_type = RosControllerType::Trajectory;  ///< ROS

  /// "simulated robot", "KUKA RSI HOST:PORT" or "ROS /NAME/command (trajectory|group)".
  std::string describe() const;
};

/// Parses "sim", "rsi:HOST:PORT" or "ros". Throws LinkSpecError.
LinkSpec parseLinkSpec(const std::string& text);

/// Splits "HOST:PORT" (an empty HOST gives `default_host`); the port must be 0..65535. Throws
/// LinkSpecError naming `what`.
void splitHostPort(const std::string& text, const std::string& what, std::string& host, int& port,
                   const std::string& default_host = "0.0.0.0");

struct LinkFactoryOptions {
  JointVector sim_start;      ///< the simulated robot's start; empty: zeros clamped into the limits
  bool sim_real_time = true;  ///< false: the simulated robot moves only on step() (tests)
};

/// Builds a link kind that core cannot (ROS); throws LinkSpecError when it cannot.
using LinkMaker = std::function<std::unique_ptr<RobotLink>(
    const LinkSpec& spec, const KinematicModel& model, const MotionSettings& motion)>;
/// Registers the maker for `kind` (call once at program start, before any makeRobotLink()).
void registerLinkMaker(LinkSpec::Kind kind, LinkMaker maker);

struct RsiLinkSettings;
/// The RSI server's settings for an `rsi:` spec with the session's motion settings.
RsiLinkSettings rsiLinkSettings(const LinkSpec& spec, const MotionSettings& motion);

/// Builds the link (not yet connected). The model must outlive it. Throws LinkSpecError for a
/// kind whose maker this program has not registered.
std::unique_ptr<RobotLink> makeRobotLink(const LinkSpec& spec, const KinematicModel& model,
                                         const MotionSettings& motion,
                                         const LinkFactoryOptions& options = {});

/// The state's name in JSON output and the headset protocol ("connected", "lost", ...).
const char* linkStateName(LinkState state);

}  // namespace hg
