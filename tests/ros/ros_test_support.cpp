#include "tests/ros/ros_test_support.hpp"

#include <ros/ros.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "tests/support/cli_runner.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/test_paths.hpp"

namespace hg::test {
RosMaster::RosMaster() {
  const std::string program = HG_ROSMASTER_PATH;
  if (program.empty() || ::access(program.c_str(), X_OK) != 0) {
    m_why_not = "rosmaster is not installed (python3-rosmaster; packaging/install-deps)";
    return;
  }
  const int port = freeTcpPort();
  m_uri = "http://127.0.0.1:" + std::to_string(port);
  const auto home =
      writeTemp("ros/home_" + std::to_string(::getpid()) + "/.keep", "").parent_path();
  ::setenv("ROS_MASTER_URI", m_uri.c_str(), 1);
  ::setenv("ROS_HOME", home.c_str(), 1);
  ::setenv("ROS_LOG_DIR", (home / "log").c_str(), 1);
  ::setenv("ROS_IP", "127.0.0.1", 1);
  ::unsetenv("ROS_HOSTNAME");
  m_process = std::make_unique<CliProcess>(
      program, std::vector<std::string>{"--core", "-p", std::to_string(port), "-w", "2"});
  m_ready = waitForTcpPort(port, 30.0);
  if (!m_ready) m_why_not = "rosmaster did not start on port " + std::to_string(port);
}

RosMaster::~RosMaster() {
  if (ros::isStarted()) ros::shutdown();
  if (m_process) {
    m_process->kill(SIGTERM);
    m_process->wait(10);
  }
}

void joinRos() {
  if (ros::isInitialized()) return;
  int argc = 1;
  char name[] = "hg_ros_tests";
  char* argv[] = {name, nullptr};
  ros::init(argc, argv, "hg_ros_tests",
            ros::init_options::NoSigintHandler | ros::init_options::AnonymousName);
  ros::start();
}

std::unique_ptr<CliProcess> startFakeRobot(const std::string& start, const std::string& controller,
                                           const std::string& type) {
  std::string joints;
  for (const auto& name : kr5().kinematics.joint_names)
    joints += (joints.empty() ? "" : ",") + name;
  return std::make_unique<CliProcess>(
      HG_FAKE_ROBOT_PATH, std::vector<std::string>{"--joints", joints, "--start", start,
                                                   "--controller", controller, "--type", type});
}

}  // namespace hg::test
