#pragma once
/// `handguide-cli serve`'s options, parsed and checked before anything starts.

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "core/guidance/hand_track.hpp"
#include "core/session/session_setup.hpp"
#include "server/headset_server.hpp"

namespace hg::cli {

struct HeadsetOptions {
  server::HeadsetServerSettings server;
  std::filesystem::path token_file;
  bool probe_latency = false;
};

struct ServeOptions {
  /// The model, session settings, --robot, --joints (link.sim_start, once resolved),
  /// --world-base, --cell's registration (restored unverified), --scan and --collision.
  SessionSetup setup;
  std::string joints;                      ///< --joints: values or a named pose, unresolved
  std::vector<HandTrackFrame> track;       ///< --track, base frame
  std::vector<int> track_frames;           ///< per track frame: the named link, -1: zones
  std::string cell_file;                   ///< --cell FILE
  std::optional<HeadsetOptions> headset;   ///< --headset [ADDR:]PORT --token-file FILE
  std::optional<double> duration_s;        ///< --duration
  double wait_s = 30.0;                    ///< --wait-s
  std::optional<RecorderSettings> record;  ///< --record FILE
  std::string record_file;
  std::optional<std::string> ros_master;         ///< --ros [MASTER_URI]: "" for ROS_MASTER_URI
  std::string rosbag_file;                       ///< --rosbag FILE (with --ros)
  std::optional<std::string> robot_description;  ///< --robot-description PARAM: MODEL from ROS
};

/// Parses argv; throws UsageError naming the option on bad input.
ServeOptions parseServeOptions(const std::vector<std::string>& argv);
/// What needs the loaded model: the track's link names (as frame indices) and --joints (values
/// or a named pose, within the limits). Throws UsageError naming the option.
void resolveAgainstModel(ServeOptions& options, const RobotModel& model,
                         const KinematicModel& kinematics);
/// The text of `serve --help`.
std::string serveHelp();

/// "x,y,z,yaw_deg" → T_world_base (yaw about world z). Throws UsageError naming `option`.
Eigen::Isometry3d worldBaseOption(const std::string& text, const std::string& option);

}  // namespace hg::cli
