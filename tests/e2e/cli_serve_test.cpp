// handguide-cli serve end to end: a hand track through guidance, the generator and the robot
// link (simulated, and KUKA RSI against rsi-sim on loopback), checked against guide's targets
// and the motion limits.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <csignal>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "core/kinematics/kinematic_model.hpp"
#include "tests/support/cli_runner.hpp"
#include "tests/support/guidance_tracks.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/test_paths.hpp"

namespace hg {
namespace {

using test::guideTargets;
using test::link3Track;
const std::string& kHome() { return test::kr5HomeArgument(); }

TEST(CliServe, SimulatedRobotEndsOnGuideTargetsWithinLimits) {
  const auto track = link3Track(4.0, 1);
  const auto expected = guideTargets(track);
  const auto r =
      test::runCli({"serve", "--robot", "sim", "--joints", kHome(), "--track", track.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  EXPECT_TRUE(summary["settled"].get<bool>());
  const auto targets = summary["final_targets"].get<std::vector<double>>();
  const auto joints = summary["final_joints"].get<std::vector<double>>();
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(targets[i], expected[i], 1e-9) << "joint " << i;  // same targets as guide
    EXPECT_NEAR(joints[i], expected[i], 1e-4) << "joint " << i;   // the robot got there
  }
  test::expectServeWithinLimits(summary);
  EXPECT_EQ(summary["link"]["rejected_targets"], 0);
}

TEST(CliServe, RsiAgainstTheControllerSimulatorOnLoopback) {
  const auto track = link3Track(8.0, 2);
  const auto expected = guideTargets(track);
  const std::string port = std::to_string(49500 + ::getpid() % 400);
  test::CliResult served;
  std::thread server([&] {
    served = test::runCli({"serve", "--robot", "rsi:127.0.0.1:" + port, "--track", track.string()});
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto controller =
      test::runCli({"rsi-sim", "--connect", "127.0.0.1:" + port, "--duration", "40"});
  server.join();
  ASSERT_EQ(served.status, 0) << served.err;
  const auto summary = nlohmann::json::parse(served.out);
  const auto joints = summary["final_joints"].get<std::vector<double>>();
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(joints[i], expected[i], 1e-6) << "joint " << i;
  test::expectServeWithinLimits(summary);
  // Late answers: none expected on an idle machine; CI shares 2 cores with the build.
  EXPECT_LT(summary["link"]["late_answers"].get<double>(),
            0.02 * summary["link"]["cycles"].get<double>());
  EXPECT_EQ(summary["link"]["bad_packets"], 0);
  // The controller saw the same final axes (it stops on its timeout once serve has exited).
  const auto sim = nlohmann::json::parse(controller.out);
  const auto axes = sim["final_axes_rad"].get<std::vector<double>>();
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(axes[i], expected[i], 1e-6) << "axis " << i;
}

TEST(CliServe, ABadRobotIsAClearError) {
  const auto robot = test::runCli({"serve", "--robot", "ur5"});
  EXPECT_EQ(robot.status, 2);
  EXPECT_EQ(robot.err,
            "handguide-cli serve: --robot must be sim, rsi:HOST:PORT or ros, got 'ur5'\n");
}

TEST(CliServe, AHeadsetPortInUseIsAClearError) {
  // Another program listens on the headset's port.
  const int taken = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(taken, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(taken, reinterpret_cast<const sockaddr*>(&address), sizeof address), 0);
  ASSERT_EQ(::listen(taken, 1), 0);
  socklen_t length = sizeof address;
  ASSERT_EQ(::getsockname(taken, reinterpret_cast<sockaddr*>(&address), &length), 0);
  const std::string port = std::to_string(ntohs(address.sin_port));
  const std::filesystem::path token = test::writeTemp("headset-token", "");
  std::filesystem::remove(token);  // created by serve
  const auto served = test::runCli({"serve", "--robot", "sim", "--duration", "0.1", "--headset",
                                    "127.0.0.1:" + port, "--token-file", token.string()});
  ::close(taken);
  EXPECT_EQ(served.status, 2);
  // The last line (Qt's HTTP server logs its own before it).
  const std::string said = "handguide-cli serve: --headset: cannot listen on 127.0.0.1:" + port +
                           " (the port may be in use)\n";
  EXPECT_TRUE(served.err.ends_with("\n" + said) || served.err == said) << served.err;
}

TEST(CliServe, AHandTimeoutOverTwoTenthsIsRefusedForARealRobotOnly) {
  const auto rsi = test::runCli(
      {"serve", "--robot", "rsi:127.0.0.1:0", "--hand-timeout", "0.5", "--duration", "0.1"});
  EXPECT_EQ(rsi.status, 2);
  EXPECT_EQ(rsi.err,
            "handguide-cli serve: --hand-timeout 0.5 s is longer than 0.2 s, the most a real "
            "robot link (KUKA RSI 127.0.0.1:0) allows: lost tracking must stop the robot within "
            "it\n");
  const auto sim =
      test::runCli({"serve", "--robot", "sim", "--hand-timeout", "0.5", "--duration", "0.1"});
  EXPECT_EQ(sim.status, 0) << sim.err;
}

TEST(CliServe, SigintStopsAServerSmoothlyAndSaysSo) {
  const auto track = link3Track(20.0, 3);
  test::CliProcess served(
      {"serve", "--robot", "sim", "--joints", kHome(), "--track", track.string()});
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  served.kill(SIGINT);
  const auto result = served.wait(30.0);
  EXPECT_EQ(result.status, 0) << result.err;
  EXPECT_NE(result.err.find("handguide-cli serve: SIGINT: the robot was brought to a smooth stop "
                            "and is at rest"),
            std::string::npos)
      << result.err;
  const auto summary = nlohmann::json::parse(result.out);
  EXPECT_TRUE(summary["at_rest"].get<bool>());
  EXPECT_LT(summary["frames"].get<double>(), 20.0 * 60);  // it did not play the whole track
  test::expectServeWithinLimits(summary);
}

TEST(CliRsiLink, SendsItsTargetOnceThroughTheSessionAndStopsSmoothlyOnSigterm) {
  const std::string port = std::to_string(49500 + (::getpid() + 211) % 400);
  test::CliProcess link({"rsi-link", "--bind", "127.0.0.1:" + port, "--duration", "30", "--target",
                         "0.5,-1.2,1.4,0.2,1.2,0.3"});
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  test::CliResult controller;
  std::thread robot([&] {
    controller = test::runCli(
        {"rsi-sim", "--connect", "127.0.0.1:" + port, "--duration", "6", "--timeout", "100000"});
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));  // on its way to the target
  link.kill(SIGTERM);
  const auto result = link.wait(30.0);
  robot.join();
  EXPECT_EQ(result.status, 0) << result.err;
  EXPECT_NE(result.err.find("handguide-cli rsi-link: SIGTERM: the robot was brought to a smooth "
                            "stop and is at rest"),
            std::string::npos)
      << result.err;
  const auto summary = nlohmann::json::parse(result.out);
  EXPECT_TRUE(summary["target_sent"].get<bool>());
  EXPECT_EQ(summary["sessions"], 1);
  test::expectPerJointWithinLimits(summary);
  // It stopped on the way: the controller's final axes are short of the target.
  const auto sim = nlohmann::json::parse(controller.out);
  const auto axes = sim["final_axes_rad"].get<std::vector<double>>();
  EXPECT_GT(std::abs(axes[0] - 0.5), 0.01) << "it reached the target instead of stopping";
}

}  // namespace
}  // namespace hg
