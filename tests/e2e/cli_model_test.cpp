// handguide-cli model info / fk / ik as a user runs them: JSON out, one-line errors.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/support/cli_runner.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/test_paths.hpp"

namespace hg {
namespace {

using test::runCli;

void expectOneLineError(const test::CliResult& r, const std::string& expected_start) {
  EXPECT_NE(r.status, 0);
  EXPECT_TRUE(r.out.empty()) << r.out;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line: " << r.err;
  EXPECT_EQ(r.err.rfind(expected_start, 0), 0u) << r.err;
}

TEST(CliModelInfo, BundledKr5ReportsTheReferenceFigures) {
  const auto r = runCli({"model", "info", test::kr5Urdf().string()});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["robot"], "kuka_kr5_arc");
  EXPECT_EQ(j["dof"], 6);
  EXPECT_EQ(j["base"], "base_link");
  EXPECT_EQ(j["tip"], "tool0");
  ASSERT_EQ(j["joints"].size(), 6u);
  const double deg = M_PI / 180;
  EXPECT_EQ(j["joints"][0]["name"], "joint_a1");
  EXPECT_NEAR(j["joints"][0]["lower"].get<double>(), -155 * deg, 1e-12);
  EXPECT_NEAR(j["joints"][1]["upper"].get<double>(), 65 * deg, 1e-12);
  EXPECT_NEAR(j["joints"][5]["velocity"].get<double>(), 721 * deg, 1e-9);
  EXPECT_EQ(j["links"].size(), 10u);
}

TEST(CliModelInfo, XacroWithPackageMeshes) {
  const auto r = runCli(
      {"model", "info", (test::resourceDir() / "robots/kr5_arc/urdf/kr5_arc.xacro").string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["dof"], 6);
  const auto fake = test::dataDir() / "xacro/fake_robot_support/urdf/fake_arm.xacro";
  const auto f = runCli({"fk", fake.string(), "--arg", "prefix:=left_", "--joints", "0,0"});
  ASSERT_EQ(f.status, 0) << f.err;
  EXPECT_EQ(nlohmann::json::parse(f.out)["link"].get<std::string>().rfind("left_", 0), 0u);
  // The fake package ships no meshes: model info says which link, URI and folders.
  expectOneLineError(runCli({"model", "info", fake.string(), "--arg", "prefix:=left_"}),
                     "handguide-cli model info: " + fake.string() +
                         ":4: link 'left_base_link' mesh: cannot find "
                         "'package://fake_robot_support/meshes/visual/left_base_link.stl'; "
                         "searched package roots: ");
}

TEST(CliModelInfo, MalformedModelsGetOneLineErrors) {
  const auto missing = runCli({"model", "info", "/no/such/robot.urdf"});
  expectOneLineError(missing,
                     "handguide-cli model info: /no/such/robot.urdf: file: file not found");
  const auto bad = test::writeTemp("cli/bad.urdf", "<robot name=\"x\"><link name=\"a\"></robot>");
  expectOneLineError(runCli({"model", "info", bad.string()}),
                     "handguide-cli model info: " + bad.string() + ":1: xml: malformed XML");
  const auto unknown = runCli({"model", "info", "--bogus"});
  expectOneLineError(unknown, "handguide-cli model info: unknown option '--bogus'");
  EXPECT_EQ(unknown.status, 2);
}

TEST(CliFk, MatchesTheLibraryAndTakesALink) {
  const auto r = runCli({"fk", test::kr5Urdf().string(), "--joints", test::kr5HomeArgument()});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["link"], "tool0");
  // KUKA home pose: tool0 at (0.8, 0, 1.005) pointing down (x of row 3 col 4).
  EXPECT_NEAR(j["T"][3].get<double>(), 0.8, 1e-9);
  EXPECT_NEAR(j["T"][7].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j["T"][11].get<double>(), 1.005, 1e-9);
  EXPECT_NEAR(j["T"][10].get<double>(), -1.0, 1e-9);  // tool z points down
  const auto l = runCli({"fk", "--joints", "0,0,0,0,0,0", "--link", "link_3"});
  ASSERT_EQ(l.status, 0) << l.err;
  EXPECT_NEAR(nlohmann::json::parse(l.out)["T"][3].get<double>(), 0.78, 1e-12);
  expectOneLineError(runCli({"fk", "--joints", "0,0,0"}),
                     "handguide-cli fk: --joints needs 6 comma-separated values, got 3");
  expectOneLineError(runCli({"fk", "--joints", "0,0,0,0,0,x"}),
                     "handguide-cli fk: --joints: 'x' is not a finite number");
}

TEST(CliFk, TakesANamedPoseFromTheSrdf) {
  const auto named = runCli({"fk", "--joints", "home", "--link", "link_4"});
  const auto values = runCli({"fk", "--joints", test::kr5HomeArgument(), "--link", "link_4"});
  ASSERT_EQ(named.status, 0) << named.err;
  ASSERT_EQ(values.status, 0) << values.err;
  EXPECT_EQ(nlohmann::json::parse(named.out), nlohmann::json::parse(values.out));
  expectOneLineError(runCli({"fk", "--joints", "park"}),
                     "handguide-cli fk: --joints: the robot has no named pose 'park' "
                     "(kr5_arc.srdf names home)");
  expectOneLineError(
      runCli({"fk", test::dataDir().string() + "/robots/seven_dof.urdf", "--joints", "home"}),
      "handguide-cli fk: --joints: the robot has no named pose 'home' (it has no SRDF: give "
      "--srdf FILE or the joint values)");
}

TEST(CliIk, RoundTripsAndReportsUnreachable) {
  const auto r = runCli({"ik", "--target", "0.8,0,1.005,0,0,1,0", "--seed", "0,-1.5,1.5,0,1.5,0"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_LT(j["position_error_m"].get<double>(), 1e-9);
  EXPECT_EQ(j["solver"], "opw");
  const auto joints = j["joints"].get<std::vector<double>>();
  EXPECT_NEAR(joints[1], -M_PI / 2, 1e-6);
  EXPECT_NEAR(joints[2], M_PI / 2, 1e-6);
  const auto numeric = runCli({"ik", "--target", "0.8,0,1.005,0,0,1,0", "--seed",
                               "0,-1.5,1.5,0,1.5,0", "--solver", "numeric"});
  ASSERT_EQ(numeric.status, 0) << numeric.err;
  const auto nj = nlohmann::json::parse(numeric.out)["joints"].get<std::vector<double>>();
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(nj[i], joints[i], 1e-6);
  const auto far = runCli({"ik", "--target", "3,0,0,1,0,0,0"});
  EXPECT_EQ(far.status, 3);
  EXPECT_FALSE(nlohmann::json::parse(far.out)["reached"].get<bool>());
  EXPECT_EQ(far.err.rfind("handguide-cli ik: target not reached", 0), 0u) << far.err;
}

}  // namespace
}  // namespace hg
