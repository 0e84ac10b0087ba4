// Cell files: a saved cell reopens to the same model, links, registration and trajectories
// (bitwise), paths move with the cell folder, the token never appears, and bad documents are
// refused with the file and the field.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "core/cell/cell_file.hpp"
#include "core/common/error.hpp"
#include "core/headset/pairing_token.hpp"
#include "core/model/model_loader.hpp"
#include "core/trajectory/trajectory_io.hpp"
#include "tests/core/trajectory/trajectory_fixtures.hpp"
#include "tests/support/test_paths.hpp"

namespace hg {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

template <typename F>
std::string loadErrorOf(F&& f) {
  try {
    f();
  } catch (const LoadError& e) {
    return e.what();
  }
  return "";
}

fs::path freshDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("handguide-cell-" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

Eigen::Isometry3d someRegistration() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(1.0471975511965976, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
               Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitX()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(1.0123, 0.6, -1.7);
  return T;
}

/// A cell like the app writes: the bundled KR 5, RSI, a headset token file, an accepted
/// registration, one inline recording and one referenced trajectory file.
Cell exampleCell(const fs::path& dir, std::mt19937& rng) {
  Cell cell;
  cell.model_file = test::kr5Urdf();
  cell.package_paths = {dir / "packages", "/opt/robots/share"};
  cell.robot_link.kind = CellRobotLink::Kind::Rsi;
  cell.robot_link.host = "192.168.1.10";
  cell.robot_link.port = 49153;
  cell.robot_link.cycle_ms = 12;
  cell.headset.address = "0.0.0.0";
  cell.headset.port = 9443;
  cell.headset.token_file = dir / "token";
  cell.headset.start_at_open = false;
  RobotPlacement r;
  r.kind = Placement::Registered;
  r.T_world_base = someRegistration();
  r.date_utc = "2026-12-17T18:00:00Z";
  r.quality = "rms 1.8 mm, fitness 0.93, explained 0.88";
  r.figures.rms_mm = 1.8;
  r.figures.fitness = 0.93;
  r.figures.bound_mm = 14.25;
  r.figures.bound_deg = 0.625;
  cell.registration = r;
  cell.scan_file = dir / "scans/cell.ply";
  const KinematicModel& model = test::kr5().kinematics;
  CellTrajectory recorded;
  recorded.trajectory = test::randomTrajectory(model, rng, 40);
  cell.trajectories.push_back(recorded);
  CellTrajectory referenced;
  referenced.file = dir / "paths/weld.json";
  referenced.trajectory = test::randomTrajectory(model, rng, 25);
  fs::create_directories(referenced.file.parent_path());
  saveTrajectory(*referenced.trajectory, referenced.file);
  cell.trajectories.push_back(referenced);
  return cell;
}

TEST(CellFile, SaveAndReopenRestoresEverything) {
  std::mt19937 rng(14);
  const fs::path dir = freshDir("roundtrip");
  const Cell cell = exampleCell(dir, rng);
  const std::string token = headset::readOrCreateToken(cell.headset.token_file);
  saveCell(cell, dir / "cell.hgcell");

  const std::string text = test::readText(dir / "cell.hgcell");
  EXPECT_EQ(text.find(token), std::string::npos) << "the token must not be stored in clear";
  EXPECT_THAT(text, HasSubstr("\"token_file\": \"token\""));
  EXPECT_THAT(text, HasSubstr("\"file\": \"paths/weld.json\""));

  const Cell back = loadCell(dir / "cell.hgcell");
  EXPECT_EQ(back.model_file, cell.model_file);
  EXPECT_EQ(back.package_paths, cell.package_paths);
  EXPECT_EQ(back.robot_link.kind, CellRobotLink::Kind::Rsi);
  EXPECT_EQ(back.robot_link.host, "192.168.1.10");
  EXPECT_EQ(back.robot_link.port, 49153);
  EXPECT_EQ(back.robot_link.cycle_ms, 12);
  EXPECT_EQ(back.headset.address, "0.0.0.0");
  EXPECT_EQ(back.headset.port, 9443);
  EXPECT_EQ(back.headset.token_file, cell.headset.token_file);
  EXPECT_FALSE(back.headset.start_at_open);
  EXPECT_EQ(headset::readOrCreateToken(back.headset.token_file), token);
  ASSERT_TRUE(back.registration);
  EXPECT_EQ(back.registration->kind, Placement::Registered);
  EXPECT_TRUE(back.registration->T_world_base.matrix() == cell.registration->T_world_base.matrix())
      << "the pose must round-trip bitwise";
  EXPECT_EQ(back.registration->date_utc, "2026-12-17T18:00:00Z");
  EXPECT_EQ(back.registration->quality, cell.registration->quality);
  EXPECT_EQ(back.registration->figures.rms_mm, 1.8);
  EXPECT_EQ(back.registration->figures.fitness, 0.93);
  EXPECT_EQ(back.registration->figures.bound_mm, 14.25);
  EXPECT_EQ(back.registration->figures.bound_deg, 0.625);
  EXPECT_EQ(back.scan_file, cell.scan_file);
  ASSERT_EQ(back.trajectories.size(), 2u);
  EXPECT_TRUE(back.trajectories[0].file.empty());
  EXPECT_TRUE(*back.trajectories[0].trajectory == *cell.trajectories[0].trajectory);
  EXPECT_EQ(back.trajectories[1].file, cell.trajectories[1].file);
  EXPECT_TRUE(*back.trajectories[1].trajectory == *cell.trajectories[1].trajectory);

  // The model reference opens the same robot.
  const RobotModel model = loadRobotModel(back.model_file, {});
  EXPECT_EQ(model.name, test::kr5().model.name);
}

TEST(CellFile, ACellFolderCanMove) {
  std::mt19937 rng(3);
  const fs::path dir = freshDir("before");
  Cell cell = exampleCell(dir, rng);
  saveCell(cell, dir / "cell.hgcell");
  const fs::path moved = dir.parent_path() / "after";
  fs::remove_all(moved);
  fs::rename(dir, moved);
  const Cell back = loadCell(moved / "cell.hgcell");
  EXPECT_EQ(back.headset.token_file, moved / "token");
  EXPECT_EQ(back.scan_file, moved / "scans/cell.ply");
  EXPECT_EQ(back.package_paths[0], moved / "packages");
  EXPECT_EQ(back.package_paths[1], fs::path("/opt/robots/share"));
  EXPECT_EQ(back.model_file, cell.model_file) << "a model outside the folder stays absolute";
  EXPECT_TRUE(*back.trajectories[1].trajectory == *cell.trajectories[1].trajectory);
}

TEST(CellFile, SavingReplacesTheFileAtomically) {
  std::mt19937 rng(5);
  const fs::path dir = freshDir("atomic");
  Cell cell = exampleCell(dir, rng);
  saveCell(cell, dir / "cell.hgcell");
  const std::string before = test::readText(dir / "cell.hgcell");
  // An invalid trajectory makes the save fail: the old file stays as it was.
  Cell broken = cell;
  broken.trajectories[0].trajectory->waypoints[3].t_s = -1.0;
  const std::string error = loadErrorOf([&] { saveCell(broken, dir / "cell.hgcell"); });
  EXPECT_THAT(error, HasSubstr((dir / "cell.hgcell").string() + ": trajectories[0]: waypoint 3"));
  EXPECT_EQ(test::readText(dir / "cell.hgcell"), before);
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_THAT(entry.path().filename().string(), ::testing::Not(HasSubstr(".tmp")));
}

TEST(CellFile, WithoutRegistrationOrTrajectories) {
  const fs::path dir = freshDir("minimal");
  Cell cell;
  cell.model_file = dir / "robot.urdf";
  cell.robot_link.kind = CellRobotLink::Kind::None;
  saveCell(cell, dir / "minimal.hgcell");
  const Cell back = loadCell(dir / "minimal.hgcell");
  EXPECT_EQ(back.model_file, dir / "robot.urdf");
  EXPECT_EQ(back.robot_link.kind, CellRobotLink::Kind::None);
  EXPECT_FALSE(back.registration);
  EXPECT_TRUE(back.trajectories.empty());
  EXPECT_TRUE(back.scan_file.empty());
}

TEST(CellFile, SeedResultAndViewRoundTrip) {
  const fs::path dir = freshDir("view");
  Cell cell;
  cell.model_file = dir / "robot.urdf";
  cell.seed = CellSeed{Eigen::Vector3d(1.0, 0.6, -1.65), 1.0471975511965976};
  CellRegistrationResult r;
  r.rms_mm = 1.8375;
  r.fitness = 0.9312;
  r.overlap = 0.4123;
  r.explained = 0.8877;
  r.ambiguity = 0.125;
  r.hypotheses = 12;
  r.iterations = 41;
  r.total_ms = 912.5;
  r.bound_mm = 6.125;
  r.bound_deg = 0.3125;
  r.residual_history_mm = {6.0, 3.25, 1.0 / 3.0};
  cell.registration_result = r;
  cell.view.scan_coloring = CellView::ScanColoring::Distance;
  cell.view.camera = CellView::Camera{Eigen::Vector3d(0.9, 0.7, -1.2), 2.75, -0.9, 0.45};
  saveCell(cell, dir / "view.hgcell");
  const Cell back = loadCell(dir / "view.hgcell");
  ASSERT_TRUE(back.seed);
  EXPECT_TRUE(back.seed->position_m == cell.seed->position_m);
  EXPECT_EQ(back.seed->yaw_rad, cell.seed->yaw_rad);
  ASSERT_TRUE(back.registration_result);
  const CellRegistrationResult& b = *back.registration_result;
  EXPECT_EQ(b.rms_mm, r.rms_mm);
  EXPECT_EQ(b.fitness, r.fitness);
  EXPECT_EQ(b.overlap, r.overlap);
  EXPECT_EQ(b.explained, r.explained);
  EXPECT_EQ(b.ambiguity, r.ambiguity);
  EXPECT_EQ(b.hypotheses, 12);
  EXPECT_EQ(b.iterations, 41);
  EXPECT_EQ(b.total_ms, r.total_ms);
  EXPECT_EQ(b.bound_mm, 6.125);
  EXPECT_EQ(b.bound_deg, 0.3125);
  EXPECT_EQ(b.residual_history_mm, r.residual_history_mm);  // bitwise, 1/3 included
  EXPECT_EQ(back.view.scan_coloring, CellView::ScanColoring::Distance);
  ASSERT_TRUE(back.view.camera);
  EXPECT_TRUE(back.view.camera->target == cell.view.camera->target);
  EXPECT_EQ(back.view.camera->distance_m, 2.75);
  EXPECT_EQ(back.view.camera->yaw_rad, -0.9);
  EXPECT_EQ(back.view.camera->pitch_rad, 0.45);

  // A method that measures no ambiguity (the paper's) keeps it unmeasured: null in the file.
  cell.registration_result->ambiguity = std::numeric_limits<double>::quiet_NaN();
  cell.view.scan_coloring = CellView::ScanColoring::Height;
  saveCell(cell, dir / "view.hgcell");
  EXPECT_THAT(test::readText(dir / "view.hgcell"), HasSubstr("\"ambiguity\": null"));
  const Cell nan = loadCell(dir / "view.hgcell");
  EXPECT_TRUE(std::isnan(nan.registration_result->ambiguity));
  EXPECT_EQ(nan.view.scan_coloring, CellView::ScanColoring::Height);
}

TEST(CellFile, OlderDocumentsWithoutTheNewFieldsLoadAsBefore) {
  const Cell cell =
      parseCellJson(R"({"format":"handguide-cell","schema_version":1,"model":{"file":"r.urdf"},)"
                    R"("registration":null,"scan":"","trajectories":[]})",
                    "old.hgcell", "/cells");
  EXPECT_FALSE(cell.seed);
  EXPECT_FALSE(cell.registration_result);
  EXPECT_FALSE(cell.view.scan_coloring);
  EXPECT_FALSE(cell.view.camera);
  // A registration and its result from before the 95 % bound: none (0), as before.
  const Cell placed = parseCellJson(
      R"({"format":"handguide-cell","schema_version":1,"model":{"file":"r.urdf"},)"
      R"("registration":{"kind":"registered","T_world_base":[1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1],)"
      R"("rms_mm":1.8,"fitness":0.93},"registration_result":{"rms_mm":1.8,"fitness":0.9,)"
      R"("overlap":0.4,"explained":0.9}})",
      "old.hgcell", "/cells");
  ASSERT_TRUE(placed.registration);
  EXPECT_EQ(placed.registration->figures.bound_mm, 0.0);
  EXPECT_EQ(placed.registration->figures.bound_deg, 0.0);
  ASSERT_TRUE(placed.registration_result);
  EXPECT_EQ(placed.registration_result->bound_mm, 0.0);
  // And a cell without them writes none of them.
  const std::string text = cellToJson(cell, "/cells");
  for (const char* key : {"\"seed\"", "\"registration_result\"", "\"view\""})
    EXPECT_EQ(text.find(key), std::string::npos) << key;
}

/// The error parsing `text` as a cell in /cells.
std::string parseErrorOf(const std::string& text) {
  return loadErrorOf([&] { parseCellJson(text, "c.hgcell", "/cells"); });
}

std::string minimalWith(const std::string& extra) {
  return R"({"format":"handguide-cell","schema_version":1,"model":{"file":"r.urdf"})" + extra + "}";
}

TEST(CellFile, BadDocumentsNameTheFieldAndValue) {
  EXPECT_EQ(parseErrorOf(R"({"format":"handguide-cell","schema_version":2,"model":{}})"),
            "c.hgcell: schema_version: 2 is newer than this HandGuide reads (1)");
  EXPECT_EQ(parseErrorOf(R"({"format":"handguide-trajectory","schema_version":1})"),
            "c.hgcell: format: 'handguide-trajectory' is not \"handguide-cell\"");
  EXPECT_EQ(parseErrorOf(R"({"format":"handguide-cell","schema_version":1})"),
            "c.hgcell: model: is missing");
  EXPECT_EQ(parseErrorOf(minimalWith(R"(,"headset":{"token":"abc"})")),
            "c.hgcell: headset.token: a cell never holds the token in clear; use token_file");
  EXPECT_EQ(parseErrorOf(minimalWith(R"(,"robot_link":{"kind":"ros"})")),
            "c.hgcell: robot_link.kind: 'ros' is not none, sim or rsi");
  EXPECT_EQ(parseErrorOf(minimalWith(R"(,"robot_link":{"kind":"rsi","cycle_ms":8})")),
            "c.hgcell: robot_link.cycle_ms: 8 is not 4 or 12");
  EXPECT_EQ(parseErrorOf(minimalWith(R"(,"robot_link":{"kind":"rsi","port":70000})")),
            "c.hgcell: robot_link.port: 70000 is outside 0..65535");
  EXPECT_EQ(
      parseErrorOf(minimalWith(
          R"(,"registration":{"kind":"registered","T_world_base":[2,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1]})")),
      "c.hgcell: registration.T_world_base: the rotation part is not a rotation");
  EXPECT_EQ(
      parseErrorOf(minimalWith(R"(,"registration":{"kind":"registered","T_world_base":[1,2]})")),
      "c.hgcell: registration.T_world_base: expected 16 numbers (row-major 4x4), got [1,2]");
  EXPECT_EQ(parseErrorOf(minimalWith(R"(,"trajectories":[{}])")),
            "c.hgcell: trajectories[0]: needs exactly one of \"file\" and \"document\"");
  EXPECT_EQ(parseErrorOf(minimalWith(R"(,"trajectories":[{"file":"missing.json"}])")),
            "c.hgcell: trajectories[0].file: " +
                loadErrorOf([] { loadTrajectory("/cells/missing.json"); }));
  EXPECT_EQ(parseErrorOf(minimalWith(R"(,"seed":{"position_m":[1,2],"yaw_rad":0})")),
            "c.hgcell: seed.position_m: expected 3 numbers, got [1,2]");
  EXPECT_EQ(parseErrorOf(minimalWith(R"(,"seed":{"position_m":[1,2,"3"],"yaw_rad":0})")),
            "c.hgcell: seed.position_m[2]: expected a number, got string");
  EXPECT_EQ(parseErrorOf(minimalWith(R"(,"seed":{"position_m":[1,2,3]})")),
            "c.hgcell: seed.yaw_rad: is missing");
  EXPECT_EQ(parseErrorOf(
                minimalWith(R"(,"registration_result":{"rms_mm":1.8,"fitness":1.5,"overlap":0.4,)"
                            R"("explained":0.9})")),
            "c.hgcell: registration_result.fitness: 1.5 is outside 0.0..1.0");
  EXPECT_EQ(parseErrorOf(
                minimalWith(R"(,"registration_result":{"rms_mm":1.8,"fitness":0.9,"overlap":0.4,)"
                            R"("explained":0.9,"iterations":4.5})")),
            "c.hgcell: registration_result.iterations: expected an integer, got 4.5");
  EXPECT_EQ(parseErrorOf(
                minimalWith(R"(,"registration_result":{"rms_mm":1.8,"fitness":0.9,"overlap":0.4,)"
                            R"("explained":0.9,"residual_history_mm":[3,-1]})")),
            "c.hgcell: registration_result.residual_history_mm[1]: -1.0 is outside 0.0..1000000.0");
  EXPECT_EQ(parseErrorOf(minimalWith(
                R"(,"registration":{"kind":"registered","T_world_base":[1,0,0,0,0,1,0,0,0,0,1,0,)"
                R"(0,0,0,1],"bound_mm":-2})")),
            "c.hgcell: registration.bound_mm: -2.0 is outside 0.0..1000000.0");
  EXPECT_EQ(parseErrorOf(
                minimalWith(R"(,"registration_result":{"rms_mm":1.8,"fitness":0.9,"overlap":0.4,)"
                            R"("explained":0.9,"bound_deg":400})")),
            "c.hgcell: registration_result.bound_deg: 400.0 is outside 0.0..180.0");
  EXPECT_EQ(parseErrorOf(minimalWith(R"(,"view":{"scan_coloring":"rainbow"})")),
            "c.hgcell: view.scan_coloring: 'rainbow' is not height or distance");
  EXPECT_EQ(
      parseErrorOf(minimalWith(
          R"(,"view":{"camera":{"target":[0,0,0],"distance_m":0,"yaw_rad":0,"pitch_rad":0}})")),
      "c.hgcell: view.camera.distance_m: 0.0 must be greater than 0");
  EXPECT_EQ(
      parseErrorOf(minimalWith(
          R"(,"view":{"camera":{"target":[0,0,0],"distance_m":2,"yaw_rad":0,"pitch_rad":2}})")),
      "c.hgcell: view.camera.pitch_rad: 2.0 is outside -1.5707963267948966..1.5707963267948966");
  EXPECT_THAT(parseErrorOf("{not json"), HasSubstr("c.hgcell: document: not JSON"));
  EXPECT_THAT(
      parseErrorOf(minimalWith(
          R"(,"trajectories":[{"document":{"format":"handguide-trajectory","schema_version":1,)"
          R"("metadata":{"joint_names":["a"]},"waypoints":[{"t":1,"q":[0]},{"t":0.5,"q":[0]}]}}])")),
      HasSubstr("c.hgcell: trajectories[0].document: waypoints[1].t"));
}

TEST(SeedFile, TheDemoScansSeedIsWhereItsReadmeSaysAndBadOnesNameTheField) {
  const Result<CellSeed> demo = loadSeedFile(test::resourceDir() / "scans" / "demo_cell.seed.json");
  ASSERT_TRUE(demo) << demo.error().text();
  // resources/scans/README.md: the first seed, --guess 1.0,0.6,-1.65,60.
  EXPECT_EQ(demo->position_m, Eigen::Vector3d(1.0, 0.6, -1.65));
  EXPECT_NEAR(demo->yaw_rad * 180.0 / M_PI, 60.0, 1e-12);

  const fs::path dir = freshDir("seed");
  const fs::path bad = dir / "bad.seed.json";
  std::ofstream(bad) << R"({"position_m": [1, 2], "yaw_rad": 0})";
  const Result<CellSeed> short_position = loadSeedFile(bad);
  ASSERT_FALSE(short_position);
  EXPECT_EQ(short_position.error().text(),
            bad.string() + ": seed.position_m: expected 3 numbers, got [1,2]");
  const Result<CellSeed> missing = loadSeedFile(dir / "none.seed.json");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().kind, ErrorKind::Io);
  EXPECT_EQ(missing.error().text(), (dir / "none.seed.json").string() + ": cannot be opened");
}

}  // namespace
}  // namespace hg
