// handguide-cli scene / register as a user runs them: a synthetic scan with its printed ground
// truth, registration from rough seeds at any yaw (clouds and meshes, ours and the paper's
// pipeline), the demo scan, and bad inputs that each get one line naming what and where.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/support/cli_runner.hpp"
#include "tests/support/registration_truth.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/test_paths.hpp"

namespace hg {
namespace {

const std::string& kHome() { return test::kr5HomeArgument(); }

std::string temp(const std::string& name) {
  return test::writeTemp("cli_reg/" + name, "").string();
}

Eigen::Isometry3d pose(const nlohmann::json& row_major) {
  Eigen::Isometry3d T;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T.matrix()(r, c) = row_major.at(4 * r + c).get<double>();
  return T;
}

/// `--guess x,y,z,yaw_deg`: the truth moved by (dx, dy, dz) and turned by dyaw degrees.
std::string guessNear(const Eigen::Isometry3d& truth, double dx, double dy, double dz,
                      double dyaw) {
  const Eigen::Vector3d x = truth.linear().col(0);
  const Eigen::Vector3d p = truth.translation() + Eigen::Vector3d(dx, dy, dz);
  const double yaw = std::atan2(x.y(), x.x()) * 180.0 / M_PI + dyaw;
  char text[160];
  std::snprintf(text, sizeof text, "%.6f,%.6f,%.6f,%.6f", p.x(), p.y(), p.z(), yaw);
  return text;
}

std::string headOf(const nlohmann::json& scene) {
  char text[120];
  std::snprintf(text, sizeof text, "%.6f,%.6f,%.6f", scene["head"][0].get<double>(),
                scene["head"][1].get<double>(), scene["head"][2].get<double>());
  return text;
}

/// A synthetic scan written by `scene`, and what it printed.
nlohmann::json makeScene(const std::string& file, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {"scene", "--joints", kHome(), "--out", file};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto r = test::runCli(args);
  EXPECT_EQ(r.status, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

/// stderr is one line that starts with `expected_start`; nothing on stdout.
void expectOneLineError(const test::CliResult& r, const std::string& expected_start) {
  EXPECT_NE(r.status, 0);
  EXPECT_TRUE(r.out.empty()) << r.out;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.rfind(expected_start, 0), 0u) << r.err;
}

TEST(CliRegister, FindsTheRobotInASyntheticScanFromSeedsAtAnyYaw) {
  const std::string file = temp("cell.ply");
  const auto made = makeScene(file, {"--seed", "41", "--points", "64000"});
  const Eigen::Isometry3d truth = pose(made["T_world_base"]);
  EXPECT_EQ(made["points"], 64000);
  // Seeds as rushed users place the cube: up to 0.25 m off, turned the wrong way round.
  const double seeds[4][4] = {
      {0.05, -0.04, 0.0, 10}, {0.2, 0.1, -0.05, 95}, {-0.15, 0.2, 0.1, -170}, {0.0, -0.25, 0, 250}};
  for (const auto& s : seeds) {
    const auto r = test::runCli({"register", "--joints", kHome(), "--scene", file, "--guess",
                                 guessNear(truth, s[0], s[1], s[2], s[3]), "--head", headOf(made)});
    ASSERT_EQ(r.status, 0) << r.err << r.out;
    const auto j = nlohmann::json::parse(r.out);
    const test::PoseError e = test::poseError(truth, pose(j["T_world_base"]));
    EXPECT_LT(e.mm, 5.0) << "seed yaw " << s[3];
    EXPECT_LT(e.deg, 0.5) << "seed yaw " << s[3];
    EXPECT_TRUE(j["accepted"]);
    EXPECT_TRUE(j["gate"]["failed"].is_null());
    EXPECT_EQ(j["method"], "ours");
    EXPECT_NEAR(j["rms_mm"].get<double>(), 8.0, 1.5);  // the scan's noise
    EXPECT_GT(j["fitness"].get<double>(), 0.3);
    EXPECT_TRUE(j["converged"]);
    // The 95 % bound holds the true error (and is not vacuous: well under the tolerance).
    EXPECT_GE(j["bound_mm"].get<double>(), e.mm) << "seed yaw " << s[3];
    EXPECT_GE(j["bound_deg"].get<double>(), e.deg) << "seed yaw " << s[3];
    EXPECT_LT(j["bound_mm"].get<double>(), 10.0);
    EXPECT_LT(j["bound_deg"].get<double>(), 1.0);
    EXPECT_GT(j["time_ms"]["total"].get<double>(), 0.0);
    EXPECT_TRUE(j["time_ms"].contains("search"));
  }
}

TEST(CliRegister, MeshScansInEveryFormatAndThePapersPipeline) {
  for (const std::string ext : {".obj", ".stl", ".ply"}) {
    const std::string file = temp("mesh_cell" + ext);
    std::vector<std::string> extra = {"--seed", "42", "--points", "64000"};
    if (ext == ".ply") extra.push_back("--mesh");
    const auto made = makeScene(file, extra);
    ASSERT_GT(made["triangles"].get<double>(), 0) << ext;
    const Eigen::Isometry3d truth = pose(made["T_world_base"]);
    const auto r =
        test::runCli({"register", "--joints", kHome(), "--scene", file, "--points", "64000",
                      "--guess", guessNear(truth, 0.1, -0.1, 0.0, 140), "--head", headOf(made)});
    ASSERT_EQ(r.status, 0) << ext << ": " << r.err;
    const test::PoseError e =
        test::poseError(truth, pose(nlohmann::json::parse(r.out)["T_world_base"]));
    EXPECT_LT(e.mm, 5.0) << ext;
    EXPECT_LT(e.deg, 0.5) << ext;
  }
  // The paper's pipeline from a seed like a user's: it lands, and says it is the paper's.
  const std::string file = temp("paper_cell.pcd");
  const auto made = makeScene(file, {"--seed", "43"});
  const Eigen::Isometry3d truth = pose(made["T_world_base"]);
  const auto r = test::runCli({"register", "--joints", kHome(), "--scene", file, "--method",
                               "paper", "--guess", guessNear(truth, 0.03, 0.03, 0.0, 8)});
  ASSERT_NE(r.out, "") << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "paper");
  EXPECT_TRUE(j["ambiguity"].is_null());
  EXPECT_TRUE(j["time_ms"].contains("mls"));
  EXPECT_LT(test::poseError(truth, pose(j["T_world_base"])).mm, 40.0);
}

TEST(CliRegister, TheRealisticVariantIsAHeadsetMeshThatStillRegisters) {
  const std::string file = temp("realistic_cell.ply");
  const auto made = makeScene(file, {"--variant", "realistic", "--seed", "22"});
  EXPECT_EQ(made["variant"], "realistic");
  EXPECT_GT(made["triangles"].get<double>(), 10000);
  EXPECT_GE(made["outlier_fraction"].get<double>(), 0.02);
  EXPECT_LE(made["outlier_fraction"].get<double>(), 0.15);
  EXPECT_LE(made["warp_mm"].get<double>(), 20.0);
  // No head position: the viewpoint is unknown, as from a headset that sent only its mesh.
  const Eigen::Isometry3d truth = pose(made["T_world_base"]);
  const auto r = test::runCli({"register", "--joints", kHome(), "--scene", file, "--guess",
                               guessNear(truth, 0.04, -0.03, 0.0, 10)});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const test::PoseError e = test::poseError(truth, pose(j["T_world_base"]));
  EXPECT_LT(e.mm, 10.0);
  EXPECT_LT(e.deg, 1.0);
  EXPECT_TRUE(j.contains("hit_max_iterations"));
  // A realistic scan is a mesh, and its knobs need the variant.
  expectOneLineError(test::runCli({"scene", "--joints", kHome(), "--variant", "realistic", "--out",
                                   temp("r.pcd")}),
                     "handguide-cli scene: the realistic variant is a mesh");
  expectOneLineError(
      test::runCli({"scene", "--joints", kHome(), "--warp-mm", "5", "--out", temp("w.ply")}),
      "handguide-cli scene: --warp-mm needs --variant realistic");
}

TEST(CliRegister, TheDemoScanLandsOnItsDocumentedPose) {
  // resources/scans/README.md: the true pose and the seed a newcomer is told to try.
  const Eigen::Isometry3d truth = test::demoScanTruth();
  const std::string demo = (test::resourceDir() / "scans/demo_cell.ply").string();
  for (const std::string guess : {"1.0,0.6,-1.65,60", "1.0,0.6,-1.65,240"}) {
    const auto r =
        test::runCli({"register", "--joints", kHome(), "--scene", demo, "--guess", guess});
    ASSERT_EQ(r.status, 0) << r.err;
    const test::PoseError e =
        test::poseError(truth, pose(nlohmann::json::parse(r.out)["T_world_base"]));
    EXPECT_LT(e.mm, 5.0) << guess;
    EXPECT_LT(e.deg, 0.5) << guess;
  }
}

TEST(CliRegister, ABadGuessFileOrAGuessWithoutTheRobotIsRejected) {
  const std::string file = temp("reject_cell.ply");
  const auto made = makeScene(file, {"--seed", "44"});
  const Eigen::Isometry3d truth = pose(made["T_world_base"]);
  // A seed over the far end of the cell: the gate says no (exit 3), the JSON still comes.
  const auto far = test::runCli({"register", "--joints", kHome(), "--scene", file, "--guess",
                                 guessNear(truth, 2.2, 0.0, 0.0, 0), "--search-extent", "0.3"});
  if (far.status == 3) {
    EXPECT_FALSE(nlohmann::json::parse(far.out)["accepted"]);
    EXPECT_EQ(far.err.rfind("handguide-cli register: rejected by the quality gate: ", 0), 0u)
        << far.err;
  } else {
    // Or the crop around the seed held too little to register against.
    expectOneLineError(far, "handguide-cli register: ");
  }
  const std::string guess_file =
      test::writeTemp("cli_reg/guess.txt", "1 0 0 0\n0 1 0 0\n").string();
  expectOneLineError(
      test::runCli({"register", "--joints", kHome(), "--scene", file, "--guess-file", guess_file}),
      "handguide-cli register: " + guess_file +
          ": guess: needs 16 numbers (a 4x4 T_world_base, row-major), found 8");
}

TEST(CliRegister, BadScansGetOneLineNamingTheFile) {
  const std::string good = temp("good.ply");
  const auto made = makeScene(good, {"--seed", "45"});
  const std::string guess = guessNear(pose(made["T_world_base"]), 0.05, 0.0, 0.0, 10);
  auto registerScene = [&](const std::string& scene) {
    return test::runCli({"register", "--joints", kHome(), "--scene", scene, "--guess", guess});
  };
  // A truncated binary PLY: its header promises more points than the file holds.
  std::ifstream in(good, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string truncated =
      test::writeTemp("cli_reg/truncated.ply", bytes.substr(0, 4000)).string();
  const auto t = registerScene(truncated);
  expectOneLineError(t, "handguide-cli register: " + truncated);
  // An empty file, a missing file, garbage.
  const std::string empty = test::writeTemp("cli_reg/empty.ply", "").string();
  expectOneLineError(registerScene(empty), "handguide-cli register: " + empty);
  expectOneLineError(registerScene("/no/such/scan.ply"),
                     "handguide-cli register: /no/such/scan.ply");
  const std::string garbage =
      test::writeTemp("cli_reg/garbage.stl", std::string(300, '\x7f')).string();
  expectOneLineError(registerScene(garbage), "handguide-cli register: " + garbage);
  // NaN points: named by index.
  const std::string nan_cloud =
      test::writeTemp("cli_reg/nan.ply",
                      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float "
                      "y\nproperty float z\nend_header\n0 0 0\n1 nan 0\n0 1 0\n")
          .string();
  expectOneLineError(registerScene(nan_cloud), "handguide-cli register: " + nan_cloud);
  // Usage errors: exit 2, one line.
  const auto bad_method = test::runCli(
      {"register", "--joints", kHome(), "--scene", good, "--guess", guess, "--method", "icp"});
  EXPECT_EQ(bad_method.status, 2);
  expectOneLineError(bad_method,
                     "handguide-cli register: --method must be 'ours' or 'paper', got 'icp'");
  const auto no_guess = test::runCli({"register", "--joints", kHome(), "--scene", good});
  EXPECT_EQ(no_guess.status, 2);
  expectOneLineError(no_guess,
                     "handguide-cli register: give exactly one of --guess x,y,z,yaw_deg and "
                     "--guess-file FILE");
}

TEST(CliScene, TheSameSeedWritesTheSameScanAndBadOptionsAreRefused) {
  const std::string a = temp("a.ply"), b = temp("b.ply");
  const auto ja = makeScene(a, {"--seed", "46", "--points", "5000"});
  const auto jb = makeScene(b, {"--seed", "46", "--points", "5000"});
  EXPECT_EQ(ja["T_world_base"], jb["T_world_base"]);
  EXPECT_EQ(test::readText(a), test::readText(b));
  EXPECT_EQ(ja["points"], 5000);
  EXPECT_GT(ja["robot_points"].get<double>(), 0);
  const auto bad = test::runCli({"scene", "--joints", kHome(), "--out", temp("c.xyz")});
  EXPECT_EQ(bad.status, 2);
  expectOneLineError(bad, "handguide-cli scene: --out must end in .ply, .pcd");
  const auto outside = test::runCli({"scene", "--joints", "0,0,0,0,0,9", "--out", temp("d.ply")});
  expectOneLineError(outside, "handguide-cli scene: --joints lies outside the joint limits");
}

}  // namespace
}  // namespace hg
