// handguide-cli with cell files: `serve --cell` takes the model, the package paths, the robot
// link and the registration (restored unverified) from the cell; `--version` prints the
// project version.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/cell/cell_file.hpp"
#include "tests/support/cli_runner.hpp"
#include "tests/support/test_paths.hpp"

namespace hg {
namespace {

namespace fs = std::filesystem;

fs::path cellDir() {
  const fs::path dir =
      fs::temp_directory_path() / ("handguide-cli-cell-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

Eigen::Isometry3d registered() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(1.0, 0.6, -1.7);
  return T;
}

TEST(CliCell, ServeTakesModelLinkAndRegistrationFromTheCell) {
  Cell cell;
  cell.model_file = test::dataDir() / "robots/seven_dof.urdf";
  cell.robot_link.kind = CellRobotLink::Kind::Simulated;
  cell.registration = RobotPlacement{};
  cell.registration->kind = Placement::Registered;
  cell.registration->T_world_base = registered();
  cell.registration->quality = "accepted in the test";
  const fs::path file = cellDir() / "seven.hgcell";
  saveCell(cell, file);
  const auto r = test::runCli({"serve", "--cell", file.string(), "--duration", "0.2"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  EXPECT_EQ(summary["final_joints"].size(), 7u) << "the cell's model, not the bundled KR 5";
  // A headset's world frame is new every session: yesterday's accept comes back unverified.
  EXPECT_EQ(summary["placement"], "unverified");
  EXPECT_EQ(summary["cell"], file.string());
  EXPECT_EQ(summary["link"]["state"], "connected");

  // A manual placement in the cell counts as teleoperation mode; --world-base beside wins too.
  cell.registration->kind = Placement::Manual;
  saveCell(cell, file);
  const auto manual = test::runCli({"serve", "--cell", file.string(), "--duration", "0.1"});
  ASSERT_EQ(manual.status, 0) << manual.err;
  EXPECT_EQ(nlohmann::json::parse(manual.out)["placement"], "manual");

  // --headset without --token-file pairs with the cell's token file (created 0600 when new).
  cell.headset.token_file = file.parent_path() / "seven.token";
  std::filesystem::remove(cell.headset.token_file);
  saveCell(cell, file);
  const auto served =
      test::runCli({"serve", "--cell", file.string(), "--headset", "0", "--duration", "0.2"});
  ASSERT_EQ(served.status, 0) << served.err;
  EXPECT_TRUE(nlohmann::json::parse(served.out).contains("headset"));
  EXPECT_EQ(test::readText(cell.headset.token_file).size(), 65u) << "64 hex digits and a newline";
  EXPECT_EQ(std::filesystem::status(cell.headset.token_file).permissions() &
                std::filesystem::perms::group_all,
            std::filesystem::perms::none);
}

TEST(CliCell, ServeRefusesBadCells) {
  const fs::path dir = cellDir();
  test::writeTemp("newer.hgcell", R"({"format":"handguide-cell","schema_version":7,"model":{}})");
  const fs::path newer = fs::temp_directory_path() /
                         ("handguide-tests-" + std::to_string(::getpid())) / "newer.hgcell";
  const auto r = test::runCli({"serve", "--cell", newer.string(), "--duration", "0"});
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "handguide-cli serve: " + newer.string() +
                       ": schema_version: 7 is newer than this HandGuide reads (1)\n");

  Cell none;
  none.model_file = test::kr5Urdf();
  none.robot_link.kind = CellRobotLink::Kind::None;
  saveCell(none, dir / "none.hgcell");
  const auto no_link =
      test::runCli({"serve", "--cell", (dir / "none.hgcell").string(), "--duration", "0"});
  EXPECT_EQ(no_link.status, 2);
  EXPECT_EQ(no_link.err, "handguide-cli serve: --cell " + (dir / "none.hgcell").string() +
                             " has no robot link: give --robot sim|rsi:HOST:PORT\n");
  const auto both =
      test::runCli({"serve", test::kr5Urdf().string(), "--cell", (dir / "none.hgcell").string()});
  EXPECT_EQ(both.status, 2);
  EXPECT_THAT(both.err, ::testing::HasSubstr("--cell names the model; drop MODEL"));
}

TEST(CliCell, VersionIsTheProjectVersion) {
  const auto r = test::runCli({"--version"});
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out, std::string("handguide-cli ") + HG_PROJECT_VERSION + "\n");
}

}  // namespace
}  // namespace hg
