#pragma once
/// The process's one ROS node ("handguide"): roscpp allows one per process, so the RosLink and
/// the RosNode share it. start() initialises roscpp on first use (no SIGINT handler: the
/// program's own handles the signals; rosconsole below warnings is silenced so stdout stays
/// JSON) and checks that the master answers; the last release() shuts roscpp down.
///
/// Threading: start()/release() from the control thread. roscpp runs its own network threads.

#include <string>

namespace hg::ros_bridge {

/// Starts (or joins) the node with the master at `master_uri` (empty: ROS_MASTER_URI). False
/// with `error` when the master does not answer or a different master was already chosen.
bool start(const std::string& master_uri, std::string& error);
/// Ends one start(); the last one shuts the node down (roscpp cannot start again afterwards).
void release();
/// Reads the string parameter `name` (e.g. "robot_description", as ROS tools read the robot's
/// URDF) from the master; false with `error` when it does not answer or the parameter is missing.
bool readParameter(const std::string& master_uri, const std::string& name, std::string& value,
                   std::string& error);
/// The master the node uses (after start()).
std::string masterUri();

/// Registers RosLink as core's maker for `--robot ros` (core/session/link_factory.hpp).
void registerRosLink();

}  // namespace hg::ros_bridge
