#pragma once
/// `handguide-cli serve`'s options, parsed and checked before anything starts.

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "app/server/headset_server.hpp"
#include "core/guidance/hand_track.hpp"
#include "core/session/link_factory.hpp"
#include "core/session/session.hpp"

namespace hg::cli {

struct HeadsetOptions {
  server::HeadsetServerSettings server;
  std::filesystem::path token_file;
  bool probe_latency = false;
};

struct ServeOptions {
  SessionSettings session;
  LinkSpec robot;
  Eigen::VectorXd sim_start;                    ///< --joints; empty: the simulator's default
  std::vector<HandTrackFrame> track;            ///< --track, base frame
  std::vector<int> track_frames;                ///< per track frame: the named link, -1: zones
  std::optional<Eigen::Isometry3d> world_base;  ///< --world-base x,y,z,yaw_deg
  /// --cell's accepted registration (restored as accepted, quality text beside it).
  std::optional<Eigen::Isometry3d> accepted_registration;
  std::string registration_quality;
  std::string cell_file;                   ///< --cell FILE
  std::optional<HeadsetOptions> headset;   ///< --headset [ADDR:]PORT --token-file FILE
  std::optional<double> duration_s;        ///< --duration
  double wait_s = 30.0;                    ///< --wait-s
  std::optional<RecorderSettings> record;  ///< --record FILE
  std::string record_file;
  std::optional<std::string> ros_master;  ///< --ros [MASTER_URI]: "" for ROS_MASTER_URI
  std::string rosbag_file;                ///< --rosbag FILE (with --ros)
  std::string scan_file;  ///< --scan FILE: the collision world's scene (world frame), also
                          ///< published on the ROS node's scan topic
  bool collision = true;  ///< --collision on|off (only with --scan)
  std::optional<std::string> robot_description;  ///< --robot-description PARAM: MODEL from ROS
};

/// Parses argv; throws UsageError naming the option on bad input.
ServeOptions parseServeOptions(const std::vector<std::string>& argv);
/// Resolves the track's link names and the --joints size against the loaded model.
void resolveTrackLinks(ServeOptions& options, const KinematicModel& kinematics);
/// The text of `serve --help`.
std::string serveHelp();

/// "x,y,z,yaw_deg" → T_world_base (yaw about world z). Throws UsageError naming `option`.
Eigen::Isometry3d worldBaseOption(const std::string& text, const std::string& option);

}  // namespace hg::cli
