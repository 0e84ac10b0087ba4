// Collision-aware guidance end to end on the demo cell (the demo scan placed at its true pose by
// --world-base): a hand track that pushes the forearm down into the table leaves it at least the
// stop distance away (brute force on the posed collision meshes against the raw scan points,
// tests/support/demo_cell.hpp) and backs out again; `trajectory info --scan` flags a waypoint
// inside the table, and `trajectory replay --scan` stops before it.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/trajectory/trajectory_io.hpp"
#include "tests/support/cli_runner.hpp"
#include "tests/support/demo_cell.hpp"
#include "tests/support/robots.hpp"

namespace hg {
namespace {

/// The demo scan's true T_world_base as --world-base (its 0.25° tilt is left out: 4 mm at 1 m).
const std::string kWorldBase = "0.962195450,0.679254924,-1.688499508,72.207";
const std::string& kHome() { return test::kr5HomeArgument(); }

std::string demoScan() { return (test::resourceDir() / "scans" / "demo_cell.ply").string(); }

Eigen::VectorXd vec(const nlohmann::json& values) {
  Eigen::VectorXd q(static_cast<int>(values.size()));
  for (int i = 0; i < q.size(); ++i) q[i] = values[static_cast<std::size_t>(i)].get<double>();
  return q;
}

/// The hand on the forearm (link_4) swings it over the table (+y) at 0.19 m/s (within the TCP
/// cap, so the leash does not hold the swing back), pushes 0.6 m down (the table top is 0.75 m
/// high, the forearm at 1.12 m), holds, and lifts it back.
std::string pushTrack() {
  std::ostringstream out;
  double t = 0;
  const double r = 0.6, z0 = 1.17;
  auto add = [&](double x, double y, double z, bool hold) {
    out << nlohmann::json{{"t", t}, {"hand", {x, y, z}}, {"hold", hold}, {"link", "link_4"}}.dump()
        << "\n";
    t += 0.02;
  };
  for (int k = 0; k <= 250; ++k) {
    const double a = M_PI / 2 * k / 250.0;
    add(r * std::cos(a), r * std::sin(a), z0, true);
  }
  for (int k = 1; k <= 200; ++k) add(0, r, z0 - 0.6 * k / 200.0, true);
  for (int k = 0; k < 100; ++k) add(0, r, z0 - 0.6, true);
  for (int k = 1; k <= 150; ++k) add(0, r, z0 - 0.6 + 0.6 * k / 150.0, true);
  add(0, r, z0, false);
  return out.str();
}

TEST(CliCollision, PushingTheForearmIntoTheTableStopsShortOfItAndBackingOutWorks) {
  const std::string track = test::writeTemp("cli_collision/push.jsonl", pushTrack()).string();
  const std::string record = test::writeTemp("cli_collision/push_record.json", "").string();
  const test::CliResult r =
      test::runCli({"serve", "--track", track, "--joints", kHome(), "--scan", demoScan(),
                    "--world-base", kWorldBase, "--record", record, "--record-step", "0.05"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.lines().back());
  EXPECT_TRUE(summary["collision"].get<bool>());
  EXPECT_GE(summary["collision_stops"].get<int>(), 1);
  EXPECT_GE(summary["collision_slowdowns"].get<int>(), 1);
  EXPECT_GE(summary["min_clearance_m"]["scene"].get<double>(), 0.02);
  EXPECT_GE(summary["min_clearance_m"]["self"].get<double>(), 0.01);
  EXPECT_NE(r.err.find("blocked by collision: link_"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("\u2194 scan, "), std::string::npos) << r.err;
  // Every recorded setpoint, by brute force on the raw points.
  const Trajectory recorded = loadTrajectory(record);
  ASSERT_GT(recorded.size(), 50u);
  double closest = INFINITY;
  for (const Waypoint& w : recorded.waypoints)
    closest = std::min(closest, test::bruteClearance(w.q));
  EXPECT_GE(closest, 0.02);
  EXPECT_LT(closest, 0.06) << "the push should bring it close to the table";
  // Backed out: the final pose is well clear again.
  EXPECT_GT(test::bruteClearance(vec(summary["final_joints"])), closest + 0.1);
}

TEST(CliCollision, AWaypointInsideTheTableIsFlaggedAndReplayStopsBeforeIt) {
  const KinematicModel& kin = test::kr5().kinematics;
  Trajectory path;
  path.metadata.name = "into the table";
  path.metadata.robot = kin.robot_name;
  path.metadata.joint_names = kin.joint_names;
  Eigen::VectorXd home = test::homePose(), over = home, into = home;
  over[0] = into[0] = -M_PI / 2;
  into[1] = -1.0;  // the wrist at 0.67 m, under the 0.75 m table top
  double t = 0;
  for (const Eigen::VectorXd& q : {home, over, into, over}) {
    Waypoint w;
    w.t_s = t;
    w.q = q;
    path.waypoints.push_back(w);
    t += 4.0;
  }
  const std::string file = test::writeTemp("cli_collision/into_table.json", "").string();
  const std::string retimed = test::writeTemp("cli_collision/into_table_retimed.json", "").string();
  saveTrajectory(path, file);
  // At a quarter speed, without the TCP cap (a 90° swing of A1 at full reach is not what is
  // tested).
  ASSERT_EQ(test::runCli({"trajectory", "retime", file, "--out", retimed, "--stop", "--speed", "25",
                          "--tcp-cap", "0"})
                .status,
            0);

  const test::CliResult info = test::runCli(
      {"trajectory", "info", retimed, "--scan", demoScan(), "--world-base", kWorldBase});
  ASSERT_EQ(info.status, 0) << info.err;
  const auto collision = nlohmann::json::parse(info.lines().back())["collision"];
  ASSERT_EQ(collision["waypoints"].size(), 1u) << collision.dump();
  EXPECT_EQ(collision["waypoints"][0]["index"].get<int>(), 2);
  EXPECT_NE(collision["waypoints"][0]["message"].get<std::string>().find("waypoint 2: link_"),
            std::string::npos);
  EXPECT_GE(collision["segments"].size(), 2u);  // into it and out of it
  EXPECT_EQ(collision["segments"][0]["index"].get<int>(), 1);

  const test::CliResult replay =
      test::runCli({"trajectory", "replay", retimed, "--yes", "--scan", demoScan(), "--world-base",
                    kWorldBase, "--timeout-s", "120", "--tcp-cap", "0", "--joints", kHome()});
  EXPECT_EQ(replay.status, 1) << replay.err;
  const auto result = nlohmann::json::parse(replay.lines().back());
  EXPECT_FALSE(result["finished"].get<bool>());
  EXPECT_NE(result["state_message"].get<std::string>().find("blocked by collision"),
            std::string::npos)
      << result.dump();
  const Eigen::VectorXd final_q = vec(result["final_joints"]);
  EXPECT_GT((final_q - into).cwiseAbs().maxCoeff(), 0.02);
  EXPECT_GE(test::bruteClearance(final_q), 0.02);
  EXPECT_GE(result["collision"]["min_clearance_m"]["scene"].get<double>(), 0.02);
}

}  // namespace
}  // namespace hg
