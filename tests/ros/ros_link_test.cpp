// RosLink end to end: `serve --robot ros` against a fake ros_control robot on a private
// rosmaster. The robot ends on `guide`'s targets within the motion limits, through either
// controller type; killing the robot's node makes the link Lost, and the generator brakes to a
// smooth stop that serve reports.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <signal.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <chrono>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "tests/ros/ros_test_support.hpp"
#include "tests/support/cli_runner.hpp"
#include "tests/support/guidance_tracks.hpp"
#include "tests/support/robots.hpp"

namespace hg {
namespace {

using nlohmann::json;

#define HG_REQUIRE_ROSMASTER(master) \
  if (!(master).ready()) GTEST_SKIP() << (master).whyNot()

/// serve --robot ros with `extra` against a fake robot with `controller` and `type`; checks the
/// robot ended on guide's targets within the limits.
void guideThroughController(const std::string& controller, const std::string& type,
                            const std::vector<std::string>& extra, unsigned seed) {
  const auto track = test::link3Track(3.0, seed);
  const auto expected = test::guideTargets(track);
  ASSERT_EQ(expected.size(), 6u);
  const auto robot = test::startFakeRobot(test::kr5HomeArgument(), controller, type);
  std::vector<std::string> args = {"serve", "--robot", "ros", "--track", track.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto served = test::runCli(args);
  ASSERT_EQ(served.status, 0) << served.err;
  const json summary = json::parse(served.out);
  EXPECT_TRUE(summary["settled"].get<bool>());
  const auto targets = summary["final_targets"].get<std::vector<double>>();
  const auto joints = summary["final_joints"].get<std::vector<double>>();
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(targets[i], expected[i], 1e-9) << "joint " << i;  // guide's targets
    EXPECT_NEAR(joints[i], expected[i], 2e-4) << "joint " << i;   // the robot got there
  }
  test::expectServeWithinLimits(summary);
  EXPECT_EQ(summary["link"]["state"], "connected");
  EXPECT_EQ(summary["link"]["bad_packets"], 0);  // the extra gripper joint is ignored by name
  EXPECT_EQ(summary["link"]["rejected_targets"], 0);
  EXPECT_EQ(summary["link_losses"], 0);
}

TEST(RosLink, TrajectoryControllerEndsOnGuideTargetsWithinLimits) {
  test::RosMaster master;
  HG_REQUIRE_ROSMASTER(master);
  guideThroughController("position_trajectory_controller", "trajectory", {}, 11);
}

TEST(RosLink, GroupControllerNamedOnTheCommandLine) {
  test::RosMaster master;
  HG_REQUIRE_ROSMASTER(master);
  guideThroughController("arm_controller", "group",
                         {"--ros-controller", "arm_controller", "--ros-controller-type", "group"},
                         12);
}

/// The commands the link sends, as the robot's controller receives them.
struct CommandLog {
  void onCommand(const trajectory_msgs::JointTrajectory& msg) {
    const std::lock_guard lock(mutex);
    if (msg.points.size() != 1) ++malformed;
    if (msg.points.empty()) return;
    positions.push_back(msg.points[0].positions);
    velocities.push_back(msg.points[0].velocities);
    from_start.push_back(msg.points[0].time_from_start.toSec());
  }
  double peakSpeedOfLast(std::size_t n) {
    const std::lock_guard lock(mutex);
    double peak = 0;
    for (std::size_t i = velocities.size() > n ? velocities.size() - n : 0; i < velocities.size();
         ++i)
      for (double v : velocities[i]) peak = std::max(peak, std::abs(v));
    return peak;
  }
  std::mutex mutex;
  std::vector<std::vector<double>> positions, velocities;
  std::vector<double> from_start;
  int malformed = 0;
};

TEST(RosLink, KillingTheRobotNodeIsLostAndBrakesSmoothly) {
  test::RosMaster master;
  HG_REQUIRE_ROSMASTER(master);
  test::joinRos();
  CommandLog log;
  ros::NodeHandle node;
  ros::Subscriber listen = node.subscribe("/position_trajectory_controller/command", 10000,
                                          &CommandLog::onCommand, &log);
  ros::AsyncSpinner spinner(1);
  spinner.start();

  const auto track = test::pushTrack(10.0, 0.15, "ros_kill_push");
  const auto robot =
      test::startFakeRobot(test::kr5HomeArgument(), "position_trajectory_controller", "trajectory");
  test::CliProcess served({"serve", "--robot", "ros", "--track", track.string()});
  // Kill the robot once the arm is well under way.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (log.peakSpeedOfLast(5) < 0.02 && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  std::size_t commands_before = 0;
  {
    const std::lock_guard lock(log.mutex);
    commands_before = log.positions.size();
  }
  ASSERT_GT(log.peakSpeedOfLast(5), 0.02) << "the robot never moved";
  robot->kill(SIGKILL);
  robot->wait(10);
  const auto result = served.wait(60);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the last commands arrive

  EXPECT_EQ(result.status, 5) << result.err;
  EXPECT_NE(result.err.find("handguide-cli serve: the robot link is lost (no joint state from "
                            "the robot within the loss timeout); the robot was brought to a "
                            "smooth stop"),
            std::string::npos)
      << result.err;
  const json summary = json::parse(result.out);
  EXPECT_EQ(summary["link"]["state"], "lost");
  EXPECT_EQ(summary["link"]["link_losses"], 1);
  EXPECT_EQ(summary["link_losses"], 1);
  EXPECT_EQ(summary["stops_by_reason"]["robot_link_lost"], 1);
  test::expectServeWithinLimits(summary);  // the braking too kept the acceleration limit

  const std::lock_guard lock(log.mutex);
  EXPECT_EQ(log.malformed, 0);
  ASSERT_GT(log.positions.size(), commands_before);
  // Every command is one cycle ahead, and the stream steps at most v_max·cycle per command.
  const auto& kin = test::kr5().kinematics;
  for (double t : log.from_start) EXPECT_NEAR(t, 0.004, 1e-9);
  for (std::size_t i = 1; i < log.positions.size(); ++i)
    for (int j = 0; j < 6; ++j)
      ASSERT_LE(std::abs(log.positions[i][j] - log.positions[i - 1][j]),
                0.5 * kin.velocity_limit[j] * 0.004 + 1e-9)
          << "command " << i << " joint " << j;
  // The last command is at rest: the generator braked to a stop rather than freezing mid-motion.
  for (double v : log.velocities.back()) EXPECT_NEAR(v, 0.0, 1e-9);
}

TEST(RosLink, BadControllerOptionsAreClearErrors) {
  const auto type = test::runCli({"serve", "--robot", "ros", "--ros-controller-type", "effort"});
  EXPECT_EQ(type.status, 2);
  EXPECT_EQ(type.err,
            "handguide-cli serve: --ros-controller-type must be trajectory or group, got "
            "'effort'\n");
  const auto name = test::runCli({"serve", "--robot", "sim", "--ros-controller", "arm"});
  EXPECT_EQ(name.status, 2);
  EXPECT_EQ(
      name.err,
      "handguide-cli serve: --ros-controller and --ros-controller-type go with --robot ros\n");
  const auto bad = test::runCli({"serve", "--robot", "ros", "--ros-controller", "arm ctl"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(bad.err,
            "handguide-cli serve: --robot ros: controller = 'arm ctl' must be a ROS name "
            "(letters, digits, '_', '/')\n");
  ::setenv("ROS_MASTER_URI", "http://127.0.0.1:1", 1);  // nobody listens on port 1
  const auto no_master = test::runCli({"serve", "--robot", "ros"});
  EXPECT_EQ(no_master.status, 2);
  EXPECT_EQ(no_master.err,
            "handguide-cli serve: --robot: no ROS master answers at http://127.0.0.1:1\n");
}

}  // namespace
}  // namespace hg
