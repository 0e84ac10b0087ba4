// KRL export: golden files (tests/data/trajectory/krl/, read by hand; HG_UPDATE_GOLDEN=1
// rewrites them), the syntax-level self-check on random programs and on broken ones, identifier
// sanitising, the axis mapping and the numbers read back from the .dat.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <regex>

#include "core/common/error.hpp"
#include "core/trajectory/krl_export.hpp"
#include "tests/core/trajectory/trajectory_fixtures.hpp"
#include "tests/support/error_text.hpp"

namespace hg {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

const std::filesystem::path kGoldenDir = test::dataDir() / "trajectory/krl";

void expectGolden(const KrlProgram& program) {
  const bool update = std::getenv("HG_UPDATE_GOLDEN") != nullptr;
  if (update) writeKrl(program, kGoldenDir);
  for (const KrlFile& file : program.files)
    EXPECT_EQ(file.text, test::readText(kGoldenDir / file.name)) << file.name << " differs";
}

TEST(KrlExport, MatchesTheGoldenSingleModuleProgram) {
  KrlSettings settings;
  settings.program_name = "pick_and_place";
  const KrlProgram program = exportKrl(test::pickAndPlace(), settings);
  ASSERT_EQ(program.files.size(), 2u);
  EXPECT_EQ(program.files[0].name, "pick_and_place.src");
  EXPECT_EQ(program.files[1].name, "pick_and_place.dat");
  EXPECT_EQ(program.points, 8);
  EXPECT_EQ(program.modules, 1);
  EXPECT_TRUE(program.notes.empty());
  EXPECT_THAT(checkKrlProgram(program.files), ElementsAre());
  expectGolden(program);
}

TEST(KrlExport, MatchesTheGoldenSplitProgram) {
  KrlSettings settings;
  settings.program_name = "PICK_SPLIT";
  settings.max_points_per_module = 3;
  settings.velocity_percent = 35.0;
  settings.approximation_percent = 100.0;
  const KrlProgram program = exportKrl(test::pickAndPlace(), settings);
  // XP1 in the main program, XP2 … XP8 in three parts of at most three points.
  ASSERT_EQ(program.files.size(), 8u);
  EXPECT_EQ(program.files[6].name, "PICK_SPLIT_P3.src");
  EXPECT_EQ(program.modules, 4);
  EXPECT_THAT(
      program.notes,
      ElementsAre("8 points: the first in PICK_SPLIT, the rest in 3 parts of at most 3 points"));
  EXPECT_THAT(checkKrlProgram(program.files), ElementsAre());
  EXPECT_THAT(program.files[0].text, HasSubstr("PICK_SPLIT_P1( )\r\nPICK_SPLIT_P2( )\r\n"));
  EXPECT_THAT(program.files[2].text,
              HasSubstr("PTP XP2 C_PTP\r\nPTP XP3 C_PTP\r\nPTP XP4 C_PTP\r\nEND"));
  EXPECT_THAT(program.files[6].text, HasSubstr("points 8 ... 8\r\nPTP XP8\r\nEND\r\n"));
  expectGolden(program);
}

TEST(KrlExport, SelfCheckPassesOnRandomPrograms) {
  std::mt19937 rng(71);
  std::uniform_int_distribution<int> per_module(1, 40);
  const char* names[] = {"a", "Program 7", "9lives", "end", "a_very_long_program_name_indeed", ""};
  for (int c = 0; c < test::caseCount(30); ++c) {
    const Trajectory t = test::randomTrajectory(test::kr5().kinematics, rng, 1 + c * 4);
    KrlSettings settings;
    settings.program_name = names[c % 6];
    settings.max_points_per_module = per_module(rng);
    settings.approximation_percent = c % 4 == 0 ? 0.0 : 1.0 + c;
    settings.crlf = c % 2 == 0;
    settings.decimals = 1 + c % 6;
    const KrlProgram program = exportKrl(t, settings);
    EXPECT_THAT(checkKrlProgram(program.files), ElementsAre()) << "case " << c;
    EXPECT_TRUE(isKrlIdentifier(program.program_name)) << program.program_name;
    for (const KrlFile& f : program.files)
      EXPECT_LE(f.name.size(), 24u + 4u) << f.name;  // identifier + ".src"
    EXPECT_EQ(program.points, static_cast<int>(t.size()));
    const bool approximate = settings.approximation_percent > 0;
    EXPECT_EQ(program.files[0].text.find("$APO.CPTP") != std::string::npos, approximate);
  }
}

/// The main .src and .dat of the golden program with `from` replaced by `to` in file `index`.
std::vector<KrlFile> broken(std::size_t index, const std::string& from, const std::string& to) {
  KrlSettings settings;
  settings.max_points_per_module = 3;
  settings.program_name = "PICK_SPLIT";
  KrlProgram program = exportKrl(test::pickAndPlace(), settings);
  std::string& text = program.files[index].text;
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return program.files;
}

TEST(KrlExport, SelfCheckCatchesBrokenPrograms) {
  using Case = std::tuple<std::size_t, std::string, std::string, std::string>;
  const std::vector<Case> cases = {
      {3, "DECL E6AXIS XP3=", "DECL E6AXIS XP9=", "point XP3 is not declared in PICK_SPLIT_P1.dat"},
      {2, "END\r\n", "", "DEF without END"},
      {1, "ENDDAT\r\n", "", "DEFDAT without ENDDAT"},
      {0, ";ENDFOLD (INI)", "; ENDFOLD gone", ";FOLD without ;ENDFOLD"},
      {1, "EXT PICK_SPLIT_P2 ( )", "", "calls PICK_SPLIT_P2 without an EXT declaration"},
      {0, "PICK_SPLIT_P3( )", "PICK_SPLIT_P4( )", "calls PICK_SPLIT_P4, which is not part"},
      {3, "A1 34.3775", "A1 3.4e1", "unexpected declaration: DECL E6AXIS XP3"},
      {2, "PTP XP2 C_PTP", "PTP XP2 C_DIS", "unexpected statement: PTP XP2 C_DIS"},
      {0, "BAS(#VEL_PTP,20)", "BAS(#VEL_PTP,120)", "percentage 120 is outside (0, 100]"},
      {0, "$APO.CPTP = 50", "$APO.CPTP = 0", "$APO.CPTP = 0 is outside [1, 100]"},
      {0, "DEF PICK_SPLIT( )", "DEF OTHER( )", "DEF OTHER does not match the file name"},
      {3, "DECL E6AXIS XP4=", "DECL E6AXIS XP3=", "point XP3 is declared twice"},
      {2, "END\r\n", "END\r\nPTP XP2\r\n", "statement after the end of the module"},
  };
  for (const auto& [index, from, to, expected] : cases) {
    const auto problems = checkKrlProgram(broken(index, from, to));
    ASSERT_FALSE(problems.empty()) << expected;
    EXPECT_THAT(problems.front(), HasSubstr(expected)) << from;
  }
  std::vector<KrlFile> files = broken(0, "", "");
  files[2].name = "1PART.src";
  EXPECT_THAT(checkKrlProgram(files),
              testing::Contains(HasSubstr("'1PART' is not a KRL identifier")));
}

TEST(KrlExport, IdentifiersAreSanitisedAndTheNotesSaySo) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"pick_and_place", "pick_and_place"},
      {"pick & place #1", "pick_place_1"},
      {"2nd pass", "P_2nd_pass"},
      {"END", "P_END"},
      {"Ptp", "P_Ptp"},
      {"Schweißnaht", "Schwei_naht"},
      {"", "HG_TRAJECTORY"},
      {"abcdefghijklmnopqrstuvwxyz", "abcdefghijklmnopqrstuvwx"},
  };
  for (const auto& [wanted, expected] : cases) {
    const KrlIdentifier id = sanitizeKrlIdentifier(wanted);
    EXPECT_EQ(id.name, expected) << wanted;
    EXPECT_EQ(id.changed, wanted != expected);
    EXPECT_TRUE(isKrlIdentifier(id.name));
  }
  EXPECT_EQ(sanitizeKrlIdentifier("2nd pass").reason,
            "only letters, digits and _ are allowed; "
            "it must not start with a digit");
  KrlSettings settings;
  settings.program_name = "a program name far too long for krl";
  settings.max_points_per_module = 2;
  const KrlProgram program = exportKrl(test::pickAndPlace(), settings);
  EXPECT_EQ(program.program_name, "a_program_name_far_to");  // 24 − "_P4"
  ASSERT_FALSE(program.notes.empty());
  EXPECT_EQ(program.notes[0],
            "program name 'a program name far too long for krl' became 'a_program_name_far_to' "
            "(KRL identifiers: only letters, digits and _ are allowed; at most 21 characters)");
}

/// Axis angles of each declared point, in declaration order.
std::vector<std::array<double, 6>> declaredAngles(const std::vector<KrlFile>& files) {
  std::vector<std::array<double, 6>> points;
  const std::regex decl(
      R"(DECL E6AXIS XP\d+=\{A1 (\S+),A2 (\S+),A3 (\S+),A4 (\S+),A5 (\S+),A6 (\S+),E1)");
  for (const KrlFile& f : files) {
    if (f.name.find(".dat") == std::string::npos) continue;
    for (std::sregex_iterator it(f.text.begin(), f.text.end(), decl), end; it != end; ++it) {
      std::array<double, 6> a{};
      for (int k = 0; k < 6; ++k) a[k] = std::stod((*it)[k + 1]);
      points.push_back(a);
    }
  }
  return points;
}

TEST(KrlExport, AnglesAreDegreesThroughTheAxisMapping) {
  std::mt19937 rng(72);
  const Trajectory t = test::randomTrajectory(test::kr5().kinematics, rng, 50);
  KrlSettings identity;
  identity.max_points_per_module = 7;
  const auto plain = declaredAngles(exportKrl(t, identity).files);
  ASSERT_EQ(plain.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i)
    for (int a = 0; a < 6; ++a)
      EXPECT_NEAR(plain[i][a], t.waypoints[i].q[a] * 180.0 / M_PI, 0.5e-4 + 1e-12);

  KrlSettings mapped = identity;
  mapped.axes.sign = {1, -1, 1, -1, 1, -1};
  mapped.axes.offset_deg = {0, 90, -90, 0, 10, 0};
  const auto converted = declaredAngles(exportKrl(t, mapped).files);
  for (std::size_t i = 0; i < t.size(); ++i)
    for (int a = 0; a < 6; ++a)
      EXPECT_NEAR(
          converted[i][a],
          mapped.axes.sign[a] * t.waypoints[i].q[a] * 180.0 / M_PI + mapped.axes.offset_deg[a],
          0.5e-4 + 1e-12);
}

TEST(KrlExport, DropsPointsThatDoNotMoveAnyAxisBeyondTheMinimumStep) {
  // A recording's shape: 1 s standing still at 50 Hz, a motion, 1 s standing still, with
  // jitter below the step; and one point that moves a single axis by just over the step.
  std::mt19937 rng(73);
  std::uniform_real_distribution<double> jitter(-0.004, 0.004);  // degrees, < 0.01°
  const double deg = M_PI / 180.0;
  Trajectory t = test::pickAndPlace();
  const Trajectory motion = t;
  t.waypoints.clear();
  double time = 0.0;
  const auto still = [&](const Eigen::VectorXd& q, int count) {
    for (int i = 0; i < count; ++i, time += 0.02) {
      Eigen::VectorXd noisy = q;
      for (int a = 0; a < 6; ++a) noisy[a] += jitter(rng) * deg;
      t.waypoints.push_back({time, noisy, {}});
    }
  };
  still(motion.waypoints.front().q, 50);
  for (std::size_t i = 1; i + 1 < motion.size(); ++i, time += 0.5)
    t.waypoints.push_back({time, motion.waypoints[i].q, {}});
  Eigen::VectorXd nudged = t.waypoints.back().q;
  nudged[4] += 0.012 * deg;
  t.waypoints.push_back({time, nudged, {}});
  time += 0.5;
  still(motion.waypoints.back().q, 50);
  ASSERT_TRUE(validateTrajectory(t).empty());

  KrlSettings settings;
  settings.segment_velocity_percent.assign(t.size() - 1, 10.0);
  settings.segment_velocity_percent[2] = 40.0;  // merged into the motion to the first kept point
  const KrlProgram program = exportKrl(t, settings);
  // Kept: the first point, the 6 inner points of the motion, the nudge, the first of the final
  // standstill (it moves), and the very last.
  const int kept = 1 + static_cast<int>(motion.size()) - 2 + 1 + 1 + 1;
  EXPECT_EQ(program.points, kept);
  EXPECT_EQ(program.dropped_points, static_cast<int>(t.size()) - kept);
  EXPECT_THAT(program.notes,
              ElementsAre(std::to_string(t.size() - kept) + " of " + std::to_string(t.size()) +
                          " points dropped: within 0.010° of the point before in every axis"));
  EXPECT_THAT(checkKrlProgram(program.files), ElementsAre());
  const auto angles = declaredAngles(program.files);
  ASSERT_EQ(angles.size(), static_cast<std::size_t>(kept));
  for (int a = 0; a < 6; ++a) {
    EXPECT_NEAR(angles.back()[a], t.waypoints.back().q[a] / deg, 0.5e-4 + 1e-12);
    EXPECT_NEAR(angles[1][a], motion.waypoints[1].q[a] / deg, 0.5e-4 + 1e-12);
  }
  // The first motion replaces 50 segments, one of them at 40 %: it runs at 40 %.
  EXPECT_THAT(program.files[0].text, HasSubstr("; The path\r\nBAS(#VEL_PTP,40)\r\n"));
  EXPECT_THAT(program.files[0].text, HasSubstr("BAS(#VEL_PTP,10)\r\nPTP XP3 C_PTP\r\n"));

  KrlSettings keep_all = settings;
  keep_all.min_step_deg = 0.0;
  EXPECT_EQ(exportKrl(t, keep_all).points, static_cast<int>(t.size()));
  keep_all.min_step_deg = -1.0;
  EXPECT_EQ(test::errorText(validateKrlExport(t, keep_all)),
            "min_step_deg = -1 must be finite and ≥ 0");
}

TEST(KrlExport, RefusesWhatKrlCannotHold) {
  const Trajectory seven = [] {
    Trajectory t;
    t.metadata.joint_names = test::sevenDof().kinematics.joint_names;
    t.waypoints.push_back({0.0, Eigen::VectorXd::Zero(7), {}});
    return t;
  }();
  EXPECT_EQ(test::errorText(validateKrlExport(seven, {})),
            "KRL export needs a 6-axis arm (A1 … A6); the trajectory has 7 joints");
  KrlSettings settings;
  settings.velocity_percent = 0.0;
  EXPECT_THAT(test::errorText(validateKrlExport(test::pickAndPlace(), settings)),
              HasSubstr("must be in (0, 100]"));
  settings = {};
  settings.approximation_percent = 0.5;
  EXPECT_THAT(test::errorText(validateKrlExport(test::pickAndPlace(), settings)),
              HasSubstr("0 (off) or in [1, 100]"));
  settings = {};
  settings.axes.sign[2] = 0.5;
  EXPECT_EQ(test::errorText(validateKrlExport(test::pickAndPlace(), settings)),
            "axis A3: the sign must be +1 or -1");
  EXPECT_THROW(exportKrl(seven), LoadError);
}

}  // namespace
}  // namespace hg
