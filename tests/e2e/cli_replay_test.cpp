// handguide-cli trajectory replay over KUKA RSI against rsi-sim on loopback: a taught
// trajectory with waypoints near the wrist singularity and long and short segments is retimed
// with the TCP cap on, replayed at several speed overrides, and the controller's own trace of
// every 4 ms setpoint is checked against the taught waypoints and the limits; packets that come
// late (a jittering controller) cost no cycle the TCP cap, and SIGINT brings a replay to a
// smooth stop at rest.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include <csignal>
#include <fstream>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <sstream>
#include "core/trajectory/trajectory_io.hpp"

#include "tests/support/cli_runner.hpp"
#include "tests/support/guidance_tracks.hpp"
#include "tests/support/kdl_reference.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/test_paths.hpp"

namespace hg {
namespace {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

/// `n` waypoints within ±0.7 rad of the KR 5 home (inside rsi-sim's ±90° correction window):
/// every third one near the wrist singularity (A5 ≈ 0), every fourth a 2 mrad step.
Trajectory taught(int n, unsigned seed) {
  const KinematicModel& model = test::kr5().kinematics;
  const Eigen::VectorXd& home = test::kr5Home();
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
    // The controller's cycle is the clock: after a late answer the PC sends the missed setpoint
    // again, so the path runs a cycle later and no cycle takes a bigger step. A loaded machine
    // may make a few answers late; they may cost the acceleration check (the controller held a
    // cycle), never the path, the speed or the TCP cap.
    // Each late answer is counted at both ends: by the link (it answered after the cycle) and
    // by the controller (it arrived after the next packet, stale), so the two agree and their
    // sum counted every late answer twice.
    const double late =
        std::max(summary["link"]["late_answers"].get<double>(), sim["stale_answers"].get<double>());
    ASSERT_LE(late, 25.0) << "more late answers than a loaded machine explains";
    ASSERT_EQ(summary["link"]["link_losses"].get<double>(), 0.0) << replayed.err;
    ASSERT_TRUE(summary["finished"].get<bool>()) << replayed.out << replayed.err;
    EXPECT_EQ(replayed.status, 0);
    test::expectPerJointWithinLimits(summary);

    const auto check =
        json(test::runCli({"trajectory", "check-trace", taught_file, "--trace", trace_file}));
    EXPECT_LE(check["worst_waypoint_distance_deg"].get<double>(), 0.01) << check.dump();
    EXPECT_LE(check["end_error_deg"].get<double>(), 1e-6) << check.dump();  // AK resolution
    EXPECT_TRUE(check["within_position_limits"].get<bool>());
    // Finite differences of the controller's setpoints (1e-6° resolution) against the limits.
    EXPECT_LE(check["velocity_ratio"].get<double>(), 1.0 + 1e-4) << check.dump();
    if (late == 0.0) {
      EXPECT_LE(check["acceleration_ratio"].get<double>(), 1.0 + 1e-3) << check.dump();
      EXPECT_LE(check["jerk_ratio"].get<double>(), 1.05) << check.dump();
    }
    EXPECT_LE(check["peak_tcp_speed_mps"].get<double>(), 0.25 * (1.0 + 1e-4)) << check.dump();
    const auto last = summary["last_waypoint"].get<std::vector<double>>();
    const auto axes = sim["final_axes_rad"];
    for (int i = 0; i < 6; ++i)
      EXPECT_NEAR(axes[i].get<double>(), last[i], 1e-6 / kDegPerRad * 2) << "axis " << i;
  }
}

/// The controller's trace (rsi-sim --trace): one row of joints (rad) per controller cycle.
std::vector<Eigen::VectorXd> readTrace(const std::string& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // t,<joint names>
  std::vector<Eigen::VectorXd> rows;
  while (std::getline(in, line)) {
    std::stringstream cells(line);
    std::string cell;
    std::getline(cells, cell, ',');  // t
    Eigen::VectorXd q(6);
    for (int i = 0; i < 6 && std::getline(cells, cell, ','); ++i) q[i] = std::stod(cell);
    rows.push_back(q);
  }
  return rows;
}

/// The TCP (tool0) speed between consecutive controller cycles, by KDL's forward kinematics of
/// the axes the controller applied (independent of our kinematics).
std::vector<double> tcpSpeedPerCycle(const std::vector<Eigen::VectorXd>& trace, double cycle_s) {
  const KDL::Chain chain = test::kdlChain(test::kr5Urdf(), "base_link", "tool0");
  KDL::ChainFkSolverPos_recursive fk(chain);
  std::vector<double> speeds;
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < trace.size(); ++k) {
    KDL::JntArray q(6);
    for (int i = 0; i < 6; ++i) q(i) = trace[k][i];
    KDL::Frame frame;
    fk.JntToCart(q, frame);
    const Eigen::Vector3d p(frame.p.x(), frame.p.y(), frame.p.z());
    if (k > 0) speeds.push_back((p - previous).norm() / cycle_s);
    previous = p;
  }
  return speeds;
}

/// A retimed 8-waypoint trajectory (TCP cap 0.25 m/s) in a temporary file.
std::string retimedTrajectory(const std::string& name) {
  const std::string taught_file = test::writeTemp("cli_replay/" + name + "_taught.json", "");
  const std::string retimed_file = test::writeTemp("cli_replay/" + name + ".json", "");
  saveTrajectory(taught(8, 18), taught_file);
  json(test::runCli(
      {"trajectory", "retime", taught_file, "--out", retimed_file, "--tcp-cap", "0.25"}));
  return retimed_file;
}

TEST(CliReplay, APacketThatComesLateCostsNoControllerCycleTheTcpCap) {
  const std::string retimed_file = retimedTrajectory("jitter");
  const std::string trace_file = test::writeTemp("cli_replay/jitter_trace.csv", "").string();
  const std::string port = std::to_string(49100 + (::getpid() + 101) % 350);
  test::CliResult replayed;
  std::thread player([&] {
    replayed = test::runCli(
        {"trajectory", "replay", retimed_file, "--robot", "rsi:127.0.0.1:" + port, "--yes"});
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  // Every 40th packet leaves a whole cycle late: 8 ms after the one before, and its answer
  // misses the cycle, as on a jittering network.
  const auto controller =
      test::runCli({"rsi-sim", "--connect", "127.0.0.1:" + port, "--duration", "0", "--timeout",
                    "1000", "--delay-ms", "4", "--delay-every", "40", "--trace", trace_file});
  player.join();
  const auto sim = nlohmann::json::parse(controller.out);
  ASSERT_FALSE(replayed.lines().empty()) << replayed.err;
  const auto summary = nlohmann::json::parse(replayed.lines().back());
  ASSERT_TRUE(summary["finished"].get<bool>()) << replayed.out << replayed.err;
  EXPECT_GT(sim["injected"]["delayed"].get<double>(),
            50.0);  // the jitter happened, during the replay too
  const std::vector<double> speeds = tcpSpeedPerCycle(readTrace(trace_file), 0.004);
  ASSERT_GT(speeds.size(), 1000u);
  double worst = 0;
  std::size_t over = 0;
  for (double v : speeds) {
    worst = std::max(worst, v);
    if (v > 0.25 * (1 + 1e-3)) ++over;
  }
  EXPECT_EQ(over, 0u) << "cycles over the 0.25 m/s cap; worst " << worst << " m/s";
  EXPECT_GT(worst, 0.2);  // the cap sets the pace somewhere
  test::expectPerJointWithinLimits(summary);
}

TEST(CliReplay, SigintBringsAnRsiReplayToASmoothStopAtRest) {
  const std::string retimed_file = retimedTrajectory("sigint");
  const std::string trace_file = test::writeTemp("cli_replay/sigint_trace.csv", "").string();
  const std::string port = std::to_string(49100 + (::getpid() + 202) % 350);
  test::CliProcess player(
      {"trajectory", "replay", retimed_file, "--robot", "rsi:127.0.0.1:" + port, "--yes"});
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto controller_start = std::chrono::steady_clock::now();
  test::CliResult controller;
  std::thread robot([&] {
    controller = test::runCli({"rsi-sim", "--connect", "127.0.0.1:" + port, "--duration", "12",
                               "--timeout", "100000", "--trace", trace_file});
  });
  // Into the path: the approach takes about 2 s at 20 %, the path itself 8 s or more.
  std::this_thread::sleep_for(std::chrono::milliseconds(4500));
  const double signal_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - controller_start).count();
  player.kill(SIGINT);
  const auto result = player.wait(30.0);
  robot.join();
  EXPECT_EQ(result.status, 0) << result.err;
  EXPECT_NE(result.err.find("handguide-cli trajectory replay: SIGINT: the robot was brought to a "
                            "smooth stop and is at rest"),
            std::string::npos)
      << result.err;
  ASSERT_FALSE(result.lines().empty());
  const auto summary = nlohmann::json::parse(result.lines().back());
  EXPECT_EQ(summary["interrupted"], "SIGINT");
  EXPECT_TRUE(summary["at_rest"].get<bool>());
  EXPECT_FALSE(summary["finished"].get<bool>());
  test::expectPerJointWithinLimits(summary);  // the braking kept every joint's limits
  // The controller's trace: the robot moved before the signal and rests within 0.5 s of it.
  const std::vector<Eigen::VectorXd> trace = readTrace(trace_file);
  std::size_t last_motion = 0;
  for (std::size_t k = 1; k < trace.size(); ++k)
    if ((trace[k] - trace[k - 1]).cwiseAbs().maxCoeff() > 1e-8) last_motion = k;
  const double rest_s = static_cast<double>(last_motion) * 0.004;
  EXPECT_GT(rest_s, 1.0) << "it never moved";
  EXPECT_LT(rest_s, signal_s + 0.5) << "still moving " << rest_s - signal_s << " s after SIGINT";
  EXPECT_LT(rest_s + 1.0, 12.0) << "the trace ended before the robot came to rest";
}

}  // namespace
}  // namespace hg
