// handguide-cli trajectory info | retime | simplify | to-csv | from-csv | export-krl, run as a
// user would: JSON summaries on stdout, one-line errors on stderr with a non-zero exit status.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/motion/motion_types.hpp"
#include "core/trajectory/krl_export.hpp"
#include "core/trajectory/retime.hpp"
#include "core/trajectory/trajectory_io.hpp"
#include "tests/support/cli_runner.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/test_paths.hpp"

namespace hg {
namespace {

namespace fs = std::filesystem;

std::string fixture() { return (test::dataDir() / "trajectory/pick_and_place.json").string(); }

std::string temp(const std::string& name) {
  return test::writeTemp("cli_traj/" + name, "").string();
}

nlohmann::json ok(const test::CliResult& r) {
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_EQ(r.lines().size(), 1u) << r.out;
  return r.lines().empty() ? nlohmann::json() : nlohmann::json::parse(r.lines()[0]);
}

/// stderr is one line naming the command.
void expectOneLineError(const test::CliResult& r, int status, const std::string& contains) {
  EXPECT_EQ(r.status, status) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("handguide-cli trajectory"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(contains), std::string::npos) << r.err;
}

TEST(CliTrajectory, InfoSummarisesAndChecks) {
  const auto j = ok(test::runCli({"trajectory", "info", fixture()}));
  EXPECT_EQ(j["name"], "pick and place");
  EXPECT_EQ(j["waypoints"], 8);
  EXPECT_EQ(j["duration_s"], 7.5);
  EXPECT_EQ(j["joints"].size(), 6u);
  EXPECT_EQ(j["checks"]["limit_violations"], 0);
  EXPECT_EQ(j["checks"]["too_fast"], 0);
  EXPECT_TRUE(j["has_measured"]);
  // A recorder journal is recovered and reported as such.
  const auto journal = ok(test::runCli(
      {"trajectory", "info", (test::dataDir() / "trajectory/crashed_recording.jsonl").string()}));
  EXPECT_EQ(journal["waypoints"], 3);
  EXPECT_EQ(journal["journal"]["complete"], false);
  EXPECT_EQ(journal["journal"]["dropped_lines"], 1);
}

TEST(CliTrajectory, RetimeKeepsTheWaypointsAndRespectsTheLimits) {
  const std::string out = temp("retimed.json");
  const auto j =
      ok(test::runCli({"trajectory", "retime", fixture(), "--out", out, "--speed", "50"}));
  EXPECT_EQ(j["waypoints"], 8);
  EXPECT_EQ(j["speed_percent"], 50.0);
  EXPECT_NEAR(j["max_limit_ratio"].get<double>(), 0.5, 1e-6);
  const Trajectory input = loadTrajectory(fixture());
  const Trajectory output = loadTrajectory(out);
  ASSERT_EQ(output.size(), input.size());
  for (std::size_t i = 0; i < input.size(); ++i)
    EXPECT_TRUE(output.waypoints[i].q == input.waypoints[i].q);
  EXPECT_NEAR(output.duration(), j["duration_s"].get<double>(), 1e-12);
  const MotionLimits limits = MotionLimits::fromModel(test::kr5().kinematics, MotionSettings{});
  for (const SegmentLimit& s : segmentLimits(output, limits)) EXPECT_LE(s.ratio, 0.5 + 1e-9);

  const auto stop = ok(test::runCli({"trajectory", "retime", fixture(), "--out", out, "--stop"}));
  EXPECT_EQ(stop["interpolation"], "stop_at_waypoints");
  EXPECT_EQ(loadTrajectory(out).interpolation, Interpolation::StopAtWaypoints);
}

TEST(CliTrajectory, SimplifyInJointAndTcpSpace) {
  const std::string out = temp("simplified.json");
  const auto joint =
      ok(test::runCli({"trajectory", "simplify", fixture(), "--out", out, "--tolerance", "0.1"}));
  EXPECT_EQ(joint["waypoints_before"], 8);
  EXPECT_LT(joint["waypoints"].get<int>(), 8);
  EXPECT_LE(joint["max_deviation"].get<double>(), 0.1);
  EXPECT_EQ(loadTrajectory(out).size(), joint["waypoints"].get<std::size_t>());
  const auto tcp = ok(test::runCli({"trajectory", "simplify", fixture(), "--out", out,
                                    "--tolerance", "0.05", "--space", "tcp"}));
  EXPECT_EQ(tcp["unit"], "m");
  expectOneLineError(test::runCli({"trajectory", "simplify", fixture(), "--out", out, "--tolerance",
                                   "0.1", "--space", "cartesian"}),
                     2, "--space must be joint or tcp");
}

TEST(CliTrajectory, CsvRoundTripAndDenseSampling) {
  const std::string csv = temp("t.csv"), back = temp("back.json"), dense = temp("dense.csv");
  const auto to = ok(test::runCli({"trajectory", "to-csv", fixture(), "--out", csv}));
  EXPECT_EQ(to["rows"], 8);
  EXPECT_EQ(test::readText(csv).substr(0, 58),
            "t,joint_a1,joint_a2,joint_a3,joint_a4,joint_a5,joint_a6\n0,");
  const auto from =
      ok(test::runCli({"trajectory", "from-csv", csv, "--out", back, "--name", "back"}));
  EXPECT_EQ(from["waypoints"], 8);
  const Trajectory original = loadTrajectory(fixture()), parsed = loadTrajectory(back);
  EXPECT_EQ(parsed.metadata.name, "back");
  EXPECT_EQ(parsed.metadata.robot, "kuka_kr5_arc");
  for (std::size_t i = 0; i < original.size(); ++i) {
    EXPECT_EQ(parsed.waypoints[i].t_s, original.waypoints[i].t_s);
    EXPECT_TRUE(parsed.waypoints[i].q == original.waypoints[i].q);
  }
  const auto sampled =
      ok(test::runCli({"trajectory", "to-csv", fixture(), "--out", dense, "--sample", "0.01"}));
  EXPECT_EQ(sampled["rows"], 751);
  // A CSV error names the line and the column.
  const auto bad = test::writeTemp("cli_traj/bad.csv",
                                   "t,joint_a1,joint_a2,joint_a3,joint_a4,joint_a5,joint_a6\n"
                                   "0,0,0,0,0,1,0\n0.5,0,0,x,0,1,0\n");
  expectOneLineError(test::runCli({"trajectory", "from-csv", bad.string(), "--out", back}), 1,
                     bad.string() + ":3: column 4 (joint_a3): 'x' is not a number");
}

TEST(CliTrajectory, ExportKrlWritesACheckedProgram) {
  const fs::path dir = fs::path(temp("krl/x")).parent_path() / "out";
  const auto j = ok(test::runCli({"trajectory", "export-krl", fixture(), "--out", dir.string(),
                                  "--velocity", "30", "--max-points", "4"}));
  EXPECT_EQ(j["program"], "pick_and_place");
  EXPECT_EQ(j["points"], 8);
  EXPECT_EQ(j["modules"], 3);
  EXPECT_EQ(j["notes"][0],
            "program name 'pick and place' became 'pick_and_place' (KRL "
            "identifiers: only letters, digits and _ are allowed)");
  std::vector<KrlFile> files;
  for (const auto& path : j["files"]) {
    const fs::path file = path.get<std::string>();
    ASSERT_TRUE(fs::exists(file)) << file;
    files.push_back({file.filename().string(), test::readText(file)});
  }
  EXPECT_EQ(files.size(), 6u);
  EXPECT_TRUE(checkKrlProgram(files).empty());
  EXPECT_NE(files[0].text.find("BAS(#VEL_PTP,30)"), std::string::npos);
}

TEST(CliTrajectory, ErrorsAreOneLineWithThePosition) {
  const std::string out = (fs::path(temp("dummy")).parent_path() / "never.json").string();
  expectOneLineError(test::runCli({"trajectory", "info", "/no/such/file.json"}), 1,
                     "/no/such/file.json: file: cannot open");
  const std::string truncated = (test::dataDir() / "trajectory/truncated.json").string();
  expectOneLineError(test::runCli({"trajectory", "retime", truncated, "--out", out}), 1,
                     truncated + ":19: column 41: syntax error");
  expectOneLineError(
      test::runCli({"trajectory", "retime", fixture(), "--out", out, "--speed", "0"}), 2,
      "must be in (0, 100]");
  expectOneLineError(test::runCli({"trajectory", "retime", fixture()}), 2,
                     "missing required option --out");
  const std::string seven = (test::dataDir() / "robots/seven_dof.urdf").string();
  expectOneLineError(test::runCli({"trajectory", "info", fixture(), "--model", seven}), 1,
                     "metadata.joint_names: the trajectory has 6 joints");
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace hg
