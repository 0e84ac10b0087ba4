// hg_fake_ros_robot: plays a ros_control robot for the ROS tests. It takes position commands on
// /NAME/command, as a JointTrajectoryController (the last point's positions, by joint name) or a
// JointGroupPositionController (Float64MultiArray in the joint order) does, follows them through a
// first-order lag (time constant --lag-s), and publishes sensor_msgs/JointState on /joint_states
// at --rate-hz: its joints in reverse order plus one joint the model does not have, so a reader
// must map by name.
//
// usage: hg_fake_ros_robot --joints a,b,.. --start q1,q2,.. [--controller NAME]
//                          [--type trajectory|group] [--lag-s 0.03] [--rate-hz 250]
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

namespace {

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream stream(text);
  for (std::string item; std::getline(stream, item, ',');) out.push_back(item);
  return out;
}

struct Robot {
  std::vector<std::string> names;
  std::vector<double> q, target;
  std::mutex mutex;
  std::uint64_t commands = 0;

  void onTrajectory(const trajectory_msgs::JointTrajectory& msg) {
    if (msg.points.empty()) return;
    const auto& point = msg.points.back();
    const std::lock_guard lock(mutex);
    for (std::size_t k = 0; k < msg.joint_names.size() && k < point.positions.size(); ++k)
      for (std::size_t j = 0; j < names.size(); ++j)
        if (names[j] == msg.joint_names[k]) target[j] = point.positions[k];
    ++commands;
  }

  void onGroup(const std_msgs::Float64MultiArray& msg) {
    const std::lock_guard lock(mutex);
    if (msg.data.size() != names.size()) return;
    target = msg.data;
    ++commands;
  }
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "fake_ros_control_robot", ros::init_options::AnonymousName);
  std::map<std::string, std::string> options{{"controller", "position_trajectory_controller"},
                                             {"type", "trajectory"},
                                             {"lag-s", "0.03"},
                                             {"rate-hz", "250"}};
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key.rfind("--", 0) != 0) {
      std::cerr << "hg_fake_ros_robot: unexpected '" << key << "'\n";
      return 2;
    }
    options[key.substr(2)] = argv[i + 1];
  }
  Robot robot;
  robot.names = split(options["joints"]);
  for (const auto& v : split(options["start"])) robot.q.push_back(std::stod(v));
  if (robot.names.empty() || robot.names.size() != robot.q.size()) {
    std::cerr << "hg_fake_ros_robot: --joints and --start need the same number of values\n";
    return 2;
  }
  robot.target = robot.q;
  const double lag = std::stod(options["lag-s"]);
  const double rate = std::stod(options["rate-hz"]);

  ros::NodeHandle node;
  const std::string topic = "/" + options["controller"] + "/command";
  ros::Subscriber commands =
      options["type"] == "group"
          ? node.subscribe(topic, 100, &Robot::onGroup, &robot, ros::TransportHints().tcpNoDelay())
          : node.subscribe(topic, 100, &Robot::onTrajectory, &robot,
                           ros::TransportHints().tcpNoDelay());
  ros::Publisher states = node.advertise<sensor_msgs::JointState>("/joint_states", 10);
  ros::AsyncSpinner spinner(1);
  spinner.start();

  const double dt = 1.0 / rate;
  const double alpha = 1.0 - std::exp(-dt / lag);
  ros::WallRate loop(rate);
  sensor_msgs::JointState msg;
  const std::size_t n = robot.names.size();
  msg.name.assign(robot.names.rbegin(), robot.names.rend());
  msg.name.push_back("gripper_finger_joint");
  msg.position.resize(n + 1);
  msg.velocity.resize(n + 1);
  while (ros::ok()) {
    {
      const std::lock_guard lock(robot.mutex);
      for (std::size_t j = 0; j < n; ++j) {
        const double step = alpha * (robot.target[j] - robot.q[j]);
        robot.q[j] += step;
        msg.position[n - 1 - j] = robot.q[j];
        msg.velocity[n - 1 - j] = step / dt;
      }
    }
    msg.position[n] = 0.02;  // the gripper, not in the model
    msg.velocity[n] = 0.0;
    msg.header.stamp = ros::Time::now();
    states.publish(msg);
    loop.sleep();
  }
  return 0;
}
