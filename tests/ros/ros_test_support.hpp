#pragma once
/// What every ROS test needs: its own rosmaster on a free loopback port with an isolated
/// ROS_MASTER_URI and ROS_HOME (set in this process's environment, so the programs it starts
/// inherit them), a node of its own in this process, and the fake robot.

#include <memory>
#include <string>
#include <vector>

#include "tests/support/cli_runner.hpp"

namespace hg::test {

/// A private rosmaster for one test. `why_not` says why there is none (rosmaster missing).
class RosMaster {
 public:
  RosMaster();
  ~RosMaster();
  RosMaster(const RosMaster&) = delete;
  RosMaster& operator=(const RosMaster&) = delete;

  bool ready() const { return m_ready; }
  const std::string& whyNot() const { return m_why_not; }
  const std::string& uri() const { return m_uri; }

 private:
  std::unique_ptr<CliProcess> m_process;
  bool m_ready = false;
  std::string m_uri, m_why_not;
};

/// Makes this test process a ROS node (once; after the master is up).
void joinRos();

/// Starts the fake ros_control robot (tests/ros/fake_ros_control_robot.cpp) for the KR 5 at
/// `start`, commanded through `controller` of `type` (trajectory or group).
std::unique_ptr<CliProcess> startFakeRobot(const std::string& start, const std::string& controller,
                                           const std::string& type);

}  // namespace hg::test
