// handguide-cli serve end to end: a hand track through guidance, the generator and the robot
// link (simulated, and KUKA RSI against rsi-sim on loopback), checked against guide's targets
// and the motion limits.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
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
const std::string& kHome = test::kHomeJoints;

TEST(CliServe, SimulatedRobotEndsOnGuideTargetsWithinLimits) {
  const auto track = link3Track(4.0, 1);
  const auto expected = guideTargets(track);
  const auto r =
      test::runCli({"serve", "--robot", "sim", "--joints", kHome, "--track", track.string()});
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

}  // namespace
}  // namespace hg
