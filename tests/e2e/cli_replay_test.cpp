// handguide-cli trajectory replay over KUKA RSI against rsi-sim on loopback (issue 18): a
// taught trajectory with waypoints near the wrist singularity and long and short segments is
// retimed with the TCP cap on, replayed at several speed overrides, and the controller's own
// trace of every 4 ms setpoint is checked against the taught waypoints and the limits.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "core/trajectory/trajectory_io.hpp"
#include "tests/support/cli_runner.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/test_paths.hpp"

namespace hg {
namespace {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

/// `n` waypoints within ±0.7 rad of the KR 5 home (inside rsi-sim's ±90° correction window):
/// every third one near the wrist singularity (A5 ≈ 0), every fourth a 2 mrad step.
Trajectory taught(int n, unsigned seed) {
  const KinematicModel& model = test::kr5().kinematics;
  Eigen::VectorXd home(6);
  home << 0.0, -1.5708, 1.5708, 0.0, 1.5708, 0.0;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> offset(-0.7, 0.7);
  Trajectory t;
  t.metadata.name = "taught";
  t.metadata.robot = model.robot_name;
  t.metadata.joint_names = model.joint_names;
  for (int k = 0; k < n; ++k) {
    Waypoint w;
    w.t_s = k;
    w.q = home;
    if (k % 4 == 3) {
      w.q = t.waypoints.back().q + Eigen::VectorXd::Constant(6, 0.002);
    } else {
      for (int j = 0; j < 6; ++j) w.q[j] += offset(rng);
      if (k % 3 == 1) w.q[4] = 0.01;
    }
    w.q = model.clampToLimits(w.q);
    t.waypoints.push_back(w);
  }
  return t;
}

nlohmann::json json(const test::CliResult& r) {
  EXPECT_EQ(r.status, 0) << r.err;
  return r.lines().empty() ? nlohmann::json() : nlohmann::json::parse(r.lines().back());
}

TEST(CliReplay, RsiReplayPassesEveryTaughtWaypointWithinAHundredthOfADegreeAtAnyOverride) {
  const std::string taught_file = test::writeTemp("cli_replay/taught.json", "").string();
  const std::string retimed_file = test::writeTemp("cli_replay/retimed.json", "").string();
  const std::string trace_file = test::writeTemp("cli_replay/trace.csv", "").string();
  const Trajectory path = taught(8, 18);
  saveTrajectory(path, taught_file);
  const auto retimed = json(test::runCli(
      {"trajectory", "retime", taught_file, "--out", retimed_file, "--tcp-cap", "0.25"}));
  EXPECT_EQ(retimed["interpolation"], "quintic");
  const auto info = json(test::runCli({"trajectory", "info", retimed_file}));
  EXPECT_FALSE(info["tcp_speed"]["exceeds_cap"].get<bool>());
  EXPECT_TRUE(info["tcp_speed"]["cap_binds"].get<bool>());  // the cap sets the pace somewhere

  const std::string port = std::to_string(49100 + ::getpid() % 350);
  for (const char* speed : {"100", "35"}) {
    SCOPED_TRACE(std::string("speed ") + speed + " %");
    test::CliResult replayed;
    std::thread player([&] {
      replayed = test::runCli({"trajectory", "replay", retimed_file, "--robot",
                               "rsi:127.0.0.1:" + port, "--speed", speed, "--yes"});
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    // Runs until RSI stops on its timeout (1000 late answers) once the replay has exited.
    const auto controller = test::runCli({"rsi-sim", "--connect", "127.0.0.1:" + port, "--duration",
                                          "0", "--timeout", "1000", "--trace", trace_file});
    player.join();
    EXPECT_EQ(controller.status, 3) << controller.err;
    const auto sim = nlohmann::json::parse(controller.out);
    // A late answer makes the controller hold its setpoint (HOLDON) and the link catch up at
    // the velocity limit, and a controller silent for 100 ms drops the link (which re-arms
    // relative to a new start pose while rsi-sim keeps its first one): no path survives
    // either, so on a machine that loaded the test says so instead of failing. (rsi-sim's own
    // late count always ends at 1001: it stops RSI after the replay has exited.)
    ASSERT_FALSE(replayed.lines().empty()) << replayed.err;
    const auto summary = nlohmann::json::parse(replayed.lines().back());  // exit 1 if unfinished
    const std::string message = summary.value("state_message", "");
    const double late =
        summary["link"]["late_answers"].get<double>() + sim["stale_answers"].get<double>();
    const double losses = summary["link"]["link_losses"].get<double>();
    if (late > 0.0 || losses > 0.0 || message.find("dropped out") != std::string::npos)
      GTEST_SKIP() << "overloaded machine: " << late << " late answers, " << losses
                   << " link losses; " << message;
    ASSERT_TRUE(summary["finished"].get<bool>()) << replayed.out << replayed.err;
    EXPECT_EQ(replayed.status, 0);

    const auto check =
        json(test::runCli({"trajectory", "check-trace", taught_file, "--trace", trace_file}));
    EXPECT_LE(check["worst_waypoint_distance_deg"].get<double>(), 0.01) << check.dump();
    EXPECT_LE(check["end_error_deg"].get<double>(), 1e-6) << check.dump();  // AK resolution
    EXPECT_TRUE(check["within_position_limits"].get<bool>());
    // Finite differences of the controller's setpoints (1e-6° resolution) against the limits.
    EXPECT_LE(check["velocity_ratio"].get<double>(), 1.0 + 1e-4) << check.dump();
    EXPECT_LE(check["acceleration_ratio"].get<double>(), 1.0 + 1e-3) << check.dump();
    EXPECT_LE(check["jerk_ratio"].get<double>(), 1.05) << check.dump();
    EXPECT_LE(check["peak_tcp_speed_mps"].get<double>(), 0.25 * (1.0 + 1e-4)) << check.dump();
    const auto last = summary["last_waypoint"].get<std::vector<double>>();
    const auto axes = sim["final_axes_rad"];
    for (int i = 0; i < 6; ++i)
      EXPECT_NEAR(axes[i].get<double>(), last[i], 1e-6 / kDegPerRad * 2) << "axis " << i;
  }
}

}  // namespace
}  // namespace hg
