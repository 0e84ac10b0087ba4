#include "ros_bridge/ros_runtime.hpp"

#include <ros/console.h>
#include <ros/master.h>
#include <ros/ros.h>

#include <cstdlib>
#include <map>
#include <mutex>

namespace hg::ros_bridge {
namespace {

std::mutex g_mutex;
int g_users = 0;           // guarded by g_mutex
bool g_shut_down = false;  // guarded by g_mutex
std::string g_master;      // guarded by g_mutex

/// roscpp initialised for `master_uri` and the master answering (g_mutex held).
bool initialize(const std::string& master_uri, std::string& error) {
  if (g_shut_down) {
    error = "the ROS node was shut down in this process and cannot start again";
    return false;
  }
  if (g_users == 0 && !ros::isInitialized()) {
    const char* env = std::getenv("ROS_MASTER_URI");
    if (master_uri.empty() && (env == nullptr || *env == '\0')) {
      error = "no ROS master given: set ROS_MASTER_URI or pass --ros MASTER_URI";
      return false;
    }
    std::map<std::string, std::string> remappings;
    if (!master_uri.empty()) remappings["__master"] = master_uri;
    ros::init(remappings, "handguide", ros::init_options::NoSigintHandler);
    if (ros::console::set_logger_level(ROSCONSOLE_DEFAULT_NAME, ros::console::levels::Warn))
      ros::console::notifyLoggerLevelsChanged();
    g_master = ros::master::getURI();
  } else if (!master_uri.empty() && master_uri != g_master) {
    error = "the ROS node already uses the master at " + g_master + ", not " + master_uri;
    return false;
  }
  if (!ros::master::check()) {
    error = "no ROS master answers at " + g_master;
    return false;
  }
  return true;
}

}  // namespace

bool start(const std::string& master_uri, std::string& error) {
  const std::lock_guard lock(g_mutex);
  if (!initialize(master_uri, error)) return false;
  if (!ros::isStarted()) ros::start();
  ++g_users;
  return true;
}

void release() {
  const std::lock_guard lock(g_mutex);
  if (g_users == 0) return;
  if (--g_users == 0) {
    ros::shutdown();
    g_shut_down = true;
  }
}

bool readParameter(const std::string& master_uri, const std::string& name, std::string& value,
                   std::string& error) {
  const std::lock_guard lock(g_mutex);
  if (!initialize(master_uri, error)) return false;
  if (ros::param::get(name, value)) return true;
  error = "the ROS parameter '" + name + "' is not set, or not a string";
  return false;
}

std::string masterUri() {
  const std::lock_guard lock(g_mutex);
  return g_master;
}

}  // namespace hg::ros_bridge
