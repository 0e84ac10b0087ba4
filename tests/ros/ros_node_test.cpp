// HandGuide as a ROS node (`serve --ros`) on a private rosmaster: tf and joint_states match the
// model's forward kinematics to 1e-9; the hand topics drive guidance to `guide`'s targets as the
// headset protocol does, with its 100 ms deadman and stop; the rosbag holds every topic with
// the counts the node published; the model can come from the robot_description parameter.
#include <geometry_msgs/PointStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Empty.h>
#include <std_msgs/String.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <Eigen/Geometry>
#include <chrono>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/kinematics/kinematic_model.hpp"
#include "tests/ros/ros_test_support.hpp"
#include "tests/support/cli_runner.hpp"
#include "tests/support/guidance_tracks.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/test_paths.hpp"

namespace hg {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

#define HG_REQUIRE_ROSMASTER(master) \
  if (!(master).ready()) GTEST_SKIP() << (master).whyNot()

const std::string kWorldBase = "0.8,-0.3,0.1,35";

Eigen::Isometry3d worldBase() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.8, -0.3, 0.1);
  T.linear() = Eigen::AngleAxisd(35.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

Eigen::Isometry3d isometryOf(const geometry_msgs::Transform& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z);
  T.linear() = Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return T;
}

template <typename Predicate>
bool waitFor(Predicate done, double timeout_s) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (!done()) {
    if (Clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

TEST(RosNode, TfAndJointStatesMatchTheModelsForwardKinematics) {
  test::RosMaster master;
  HG_REQUIRE_ROSMASTER(master);
  test::joinRos();
  const std::string joints = "0.3,-1.2,1.1,0.4,0.9,-0.5";
  test::CliProcess served({"serve", "--robot", "sim", "--joints", joints, "--world-base",
                           kWorldBase, "--ros", master.uri(), "--duration", "6"});
  ros::NodeHandle node;
  std::mutex mutex;
  std::optional<sensor_msgs::JointState> measured, commanded;
  auto keep = [&](std::optional<sensor_msgs::JointState>& slot) {
    return [&](const sensor_msgs::JointState::ConstPtr& msg) {
      const std::lock_guard lock(mutex);
      slot = *msg;
    };
  };
  ros::Subscriber a =
      node.subscribe<sensor_msgs::JointState>("/handguide/joint_states", 10, keep(measured));
  ros::Subscriber b = node.subscribe<sensor_msgs::JointState>("/handguide/joint_states_commanded",
                                                              10, keep(commanded));
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  ros::AsyncSpinner spinner(2);
  spinner.start();

  const auto& kin = test::kr5().kinematics;
  const std::string tip = kin.link_names[kin.tip_frame];
  ASSERT_TRUE(waitFor(
      [&] {
        const std::lock_guard lock(mutex);
        return measured && commanded && buffer.canTransform("world", tip, ros::Time(0));
      },
      20.0))
      << "no joint states or tf from the node";
  const std::lock_guard lock(mutex);
  Eigen::VectorXd q(6), expected(6);
  expected << 0.3, -1.2, 1.1, 0.4, 0.9, -0.5;
  ASSERT_EQ(measured->name, kin.joint_names);
  for (int i = 0; i < 6; ++i) {
    q[i] = measured->position[i];
    EXPECT_NEAR(q[i], expected[i], 1e-12);  // the simulated arm rests where it started
    EXPECT_NEAR(commanded->position[i], expected[i], 1e-12);
  }
  KinematicData data(kin);
  forwardKinematics(kin, data, q);
  int checked = 0;
  for (int f : kin.chain_frames) {
    const std::string& link = kin.link_names[f];
    const Eigen::Isometry3d truth = worldBase() * data.T_base_link[f];
    const Eigen::Isometry3d seen =
        isometryOf(buffer.lookupTransform("world", link, ros::Time(0)).transform);
    EXPECT_LT((seen.matrix() - truth.matrix()).cwiseAbs().maxCoeff(), 1e-9) << link;
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(kin.chain_frames.size()));
  EXPECT_GE(checked, 7);  // base, six links, the tip
  served.kill(SIGTERM);
  EXPECT_EQ(served.wait(30).status, 0);
}

/// Publishes a base-frame track (tests/support/guidance_tracks.hpp) as the world-frame guidance
/// points of the right hand, in real time; hold true first. `hold_at_end_s` > 0: then the last
/// point again at 60 Hz for that long (a hand held still, as headset-sim --hold-at-end) and hold
/// false; otherwise the hand just falls silent, still holding.
void playOverRos(const std::filesystem::path& track, double hold_at_end_s) {
  ros::NodeHandle node;
  ros::Publisher point =
      node.advertise<geometry_msgs::PointStamped>("/handguide/right_hand/point", 1000);
  ros::Publisher hold = node.advertise<std_msgs::Bool>("/handguide/right_hand/hold", 10, true);
  ASSERT_TRUE(
      waitFor([&] { return point.getNumSubscribers() > 0 && hold.getNumSubscribers() > 0; }, 20.0))
      << "the node did not subscribe the hand topics";
  std_msgs::Bool held;
  held.data = true;
  hold.publish(held);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  std::ifstream in(track);
  const Eigen::Isometry3d T = worldBase();
  const auto start = Clock::now();
  double t0 = -1;
  geometry_msgs::PointStamped msg;
  for (std::string line; std::getline(in, line);) {
    const json f = json::parse(line);
    const double t = f["t"].get<double>();
    if (t0 < 0) t0 = t;
    std::this_thread::sleep_until(start + std::chrono::duration<double>(t - t0));
    const Eigen::Vector3d p = T * Eigen::Vector3d(f["hand"][0], f["hand"][1], f["hand"][2]);
    msg.header.frame_id = "world";
    msg.header.stamp = ros::Time::now();
    msg.point.x = p.x();
    msg.point.y = p.y();
    msg.point.z = p.z();
    point.publish(msg);
  }
  if (hold_at_end_s > 0) {
    const auto still_until = Clock::now() + std::chrono::duration<double>(hold_at_end_s);
    while (Clock::now() < still_until) {
      std::this_thread::sleep_for(std::chrono::microseconds(16667));
      msg.header.stamp = ros::Time::now();
      point.publish(msg);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    held.data = false;
    hold.publish(held);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
}

TEST(RosNode, HandTopicsDriveGuidanceToGuidesTargets) {
  test::RosMaster master;
  HG_REQUIRE_ROSMASTER(master);
  test::joinRos();
  // The same push the headset tests play (cli_headset_test.cpp), as world-frame points.
  const auto track = test::pushTrack(3.0, 0.08, "ros_push");
  const auto expected = test::guideTargets(track);
  ASSERT_EQ(expected.size(), 6u);
  test::CliProcess served({"serve", "--robot", "sim", "--joints", test::kr5HomeArgument(),
                           "--world-base", kWorldBase, "--ros", "--duration", "30"});
  playOverRos(track, 2.0);
  served.kill(SIGTERM);
  const auto result = served.wait(30);
  ASSERT_EQ(result.status, 0) << result.err;
  const json summary = json::parse(result.out);
  const auto targets = summary["final_targets"].get<std::vector<double>>();
  const auto joints = summary["final_joints"].get<std::vector<double>>();
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(targets[i], expected[i], 1e-9) << "joint " << i << ": " << result.out;
    EXPECT_NEAR(joints[i], expected[i], 1e-4) << "joint " << i;
  }
  EXPECT_GE(summary["ros"]["hand_points"], 180 + 60);  // the track, then the still hand
  EXPECT_EQ(summary["ros"]["refused_points"], 0);
  EXPECT_EQ(summary["releases"], 1) << result.out;  // hold false let go, as over the headset
  EXPECT_EQ(summary["input_losses"], 0) << result.out;
  EXPECT_EQ(summary["placement"], "manual");
}

TEST(RosNode, SilentHandPointsAreLostTrackingAndStopIsHonoured) {
  test::RosMaster master;
  HG_REQUIRE_ROSMASTER(master);
  test::joinRos();
  const auto track = test::pushTrack(1.0, 0.08, "ros_silent");
  test::CliProcess served({"serve", "--robot", "sim", "--joints", test::kr5HomeArgument(),
                           "--world-base", kWorldBase, "--ros", "--duration", "30"});
  playOverRos(track, 0.0);  // hold stays true, the points stop: the 100 ms deadman
  ros::NodeHandle node;
  ros::Publisher stop = node.advertise<std_msgs::Empty>("/handguide/stop", 10);
  ASSERT_TRUE(waitFor([&] { return stop.getNumSubscribers() > 0; }, 20.0));
  stop.publish(std_msgs::Empty());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  served.kill(SIGTERM);
  const auto result = served.wait(30);
  ASSERT_EQ(result.status, 0) << result.err;
  const json summary = json::parse(result.out);
  EXPECT_EQ(summary["input_losses"], 1) << result.out;
  EXPECT_EQ(summary["stops_by_reason"]["tracking_lost"], 1) << result.out;
  EXPECT_EQ(summary["releases"], 0);
  EXPECT_EQ(summary["ros"]["stops"], 1);
  EXPECT_GE(summary["stops"], 1);  // the stop topic (and serve's own at SIGTERM)
}

TEST(RosNode, TheRosbagHoldsEveryTopicWithThePublishedCounts) {
  test::RosMaster master;
  HG_REQUIRE_ROSMASTER(master);
  const auto scan = test::writeTemp("ros/scene_" + std::to_string(::getpid()) + ".ply", "");
  const auto scene = test::runCli({"scene", "--joints", test::kr5HomeArgument(), "--out",
                                   scan.string(), "--points", "3000", "--seed", "4"});
  ASSERT_EQ(scene.status, 0) << scene.err;
  const std::size_t scene_points = json::parse(scene.out)["points"].get<std::size_t>();
  const auto bag_file = test::writeTemp("ros/session_" + std::to_string(::getpid()) + ".bag", "");
  const auto result =
      test::runCli({"serve", "--robot", "sim", "--joints", test::kr5HomeArgument(), "--ros",
                    "--rosbag", bag_file.string(), "--scan", scan.string(), "--duration", "2"});
  ASSERT_EQ(result.status, 0) << result.err;
  const json summary = json::parse(result.out);

  rosbag::Bag bag(bag_file.string(), rosbag::bagmode::Read);
  rosbag::View view(bag);
  std::map<std::string, int> counts;
  std::map<std::string, std::string> types;
  std::size_t cloud_points = 0;
  int total = 0;
  for (const rosbag::MessageInstance& m : view) {
    ++counts[m.getTopic()];
    types[m.getTopic()] = m.getDataType();
    ++total;
    if (auto cloud = m.instantiate<sensor_msgs::PointCloud2>())
      cloud_points = std::size_t(cloud->width) * cloud->height;
    if (auto state = m.instantiate<sensor_msgs::JointState>()) {
      ASSERT_EQ(state->position.size(), 6u);
      EXPECT_NEAR(state->position[1], test::kr5Home()[1], 1e-12);
    }
  }
  EXPECT_EQ(total, summary["ros"]["published"].get<int>());
  EXPECT_EQ(types["/handguide/joint_states"], "sensor_msgs/JointState");
  EXPECT_EQ(types["/handguide/joint_states_commanded"], "sensor_msgs/JointState");
  EXPECT_EQ(types["/tf"], "tf2_msgs/TFMessage");
  EXPECT_EQ(types["/handguide/scan"], "sensor_msgs/PointCloud2");
  EXPECT_EQ(types["/handguide/markers"], "visualization_msgs/MarkerArray");
  EXPECT_EQ(types["/handguide/status"], "std_msgs/String");
  // 50 Hz for 2 s: joint states, commanded, tf and status one each per state tick.
  const int ticks = counts["/handguide/joint_states"];
  EXPECT_GE(ticks, 70);
  EXPECT_LE(ticks, 110);
  EXPECT_EQ(counts["/handguide/joint_states_commanded"], ticks);
  EXPECT_EQ(counts["/tf"], ticks);
  EXPECT_NEAR(counts["/handguide/status"], ticks, 1);
  EXPECT_GE(counts["/handguide/markers"], 10);  // 10 Hz
  EXPECT_EQ(counts["/handguide/scan"], 1);
  EXPECT_EQ(cloud_points, scene_points);
}

TEST(RosNode, TheModelCanComeFromTheRobotDescriptionParameter) {
  test::RosMaster master;
  HG_REQUIRE_ROSMASTER(master);
  test::joinRos();
  ros::param::set("robot_description", test::readText(test::dataDir() / "robots/seven_dof.urdf"));
  const auto result = test::runCli(
      {"serve", "--robot", "sim", "--robot-description", "robot_description", "--duration", "0.3"});
  ASSERT_EQ(result.status, 0) << result.err;
  EXPECT_EQ(json::parse(result.out)["final_joints"].size(), 7u);  // the 7-joint arm, not the KR 5
  const auto missing = test::runCli({"serve", "--robot-description", "no_such_param"});
  EXPECT_EQ(missing.status, 2);
  EXPECT_EQ(missing.err,
            "handguide-cli serve: --robot-description: the ROS parameter 'no_such_param' is not "
            "set, or not a string\n");
}

TEST(RosNode, RosOptionsNameTheirProblems) {
  const auto bag = test::runCli({"serve", "--rosbag", "x.bag"});
  EXPECT_EQ(bag.status, 2);
  EXPECT_EQ(bag.err, "handguide-cli serve: --rosbag FILE goes with --ros [MASTER_URI]\n");
  const auto no_master = test::runCli({"serve", "--ros", "http://127.0.0.1:1", "--duration", "0"});
  EXPECT_EQ(no_master.status, 2);
  EXPECT_EQ(no_master.err,
            "handguide-cli serve: --ros: no ROS master answers at http://127.0.0.1:1\n");
}

}  // namespace
}  // namespace hg
