// Trajectory JSON and CSV: bitwise round trips, atomic saves, and bad input rejected with its
// position (JSON line/column or waypoint and field; CSV line and column).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <sstream>

#include "core/common/error.hpp"
#include "core/trajectory/trajectory_io.hpp"
#include "tests/core/trajectory/trajectory_fixtures.hpp"

namespace hg {
namespace {

using ::testing::HasSubstr;

/// The LoadError message of `f()`, or "" when it does not throw LoadError.
template <typename F>
std::string loadErrorOf(F&& f) {
  try {
    f();
  } catch (const LoadError& e) {
    return e.what();
  }
  return "";
}

/// Awkward doubles: negative zero, denormals, extremes, values without a short decimal form.
void addAwkwardValues(Trajectory& trajectory) {
  auto& w = trajectory.waypoints;
  w[0].q[0] = -0.0;
  w[1].q[1] = std::numeric_limits<double>::denorm_min();
  w[1].q[2] = 1.0 / 3.0;
  w[2].q[0] = std::numeric_limits<double>::max();
  w[2].q[1] = -std::numeric_limits<double>::min();
  w[3].t_s = std::nextafter(w[3].t_s, INFINITY);
}

TEST(TrajectoryJson, RoundTripIsBitwiseExact) {
  std::mt19937 rng(11);
  for (int c = 0; c < test::caseCount(30); ++c) {
    Trajectory original = test::randomTrajectory(test::kr5().kinematics, rng, 2 + c * 3);
    if (c % 2) original.interpolation = Interpolation::StopAtWaypoints;
    if (c == 0) original.metadata.name = "Ünïcode \"quoted\" name\twith tab";
    if (original.size() >= 4) addAwkwardValues(original);
    const Trajectory parsed = parseTrajectoryJson(trajectoryToJson(original), "mem");
    ASSERT_TRUE(parsed == original) << "case " << c;
    EXPECT_EQ(std::signbit(parsed.waypoints[0].q[0]), std::signbit(original.waypoints[0].q[0]));
  }
}

TEST(TrajectoryJson, SaveAndLoadThroughAFile) {
  std::mt19937 rng(12);
  const Trajectory original = test::randomTrajectory(test::kr5().kinematics, rng, 40);
  const auto file = test::writeTemp("io/saved.json", "old contents");
  saveTrajectory(original, file);
  EXPECT_TRUE(loadTrajectory(file) == original);
  // One waypoint per line, as FORMAT.md promises.
  std::istringstream text(test::readText(file));
  int waypoint_lines = 0;
  for (std::string line; std::getline(text, line);)
    if (line.find("\"t\":") != std::string::npos) {
      ++waypoint_lines;
      EXPECT_EQ(line.find("\"t\":", line.find("\"t\":") + 1), std::string::npos) << line;
    }
  EXPECT_EQ(waypoint_lines, 40);
}

TEST(TrajectoryJson, SavingIsAtomicAndLeavesNoTemporaryFiles) {
  std::mt19937 rng(13);
  const auto file = test::writeTemp("atomic/t.json", "");
  for (int i = 0; i < 5; ++i)
    saveTrajectory(test::randomTrajectory(test::kr5().kinematics, rng, 10 + i), file);
  int entries = 0;
  for (const auto& entry : std::filesystem::directory_iterator(file.parent_path())) {
    ++entries;
    EXPECT_EQ(entry.path().filename(), "t.json");
  }
  EXPECT_EQ(entries, 1);
  EXPECT_EQ(loadTrajectory(file).size(), 14u);

  const auto missing_dir = file.parent_path() / "no/such/dir/t.json";
  const std::string message =
      loadErrorOf([&] { saveTrajectory(test::pickAndPlace(), missing_dir); });
  EXPECT_THAT(message, HasSubstr(missing_dir.string() + ": save: cannot create"));
  // A trajectory JSON cannot hold is refused before anything is written.
  Trajectory bad = test::pickAndPlace();
  bad.waypoints[2].q[4] = NAN;
  EXPECT_THAT(loadErrorOf([&] { saveTrajectory(bad, file); }),
              HasSubstr("waypoint 2, q[4]: is nan"));
  EXPECT_EQ(loadTrajectory(file).size(), 14u);
}

TEST(TrajectoryJson, LoadsTheFixture) {
  const Trajectory t = test::pickAndPlace();
  ASSERT_EQ(t.size(), 8u);
  EXPECT_EQ(t.metadata.name, "pick and place");
  EXPECT_EQ(t.metadata.robot, "kuka_kr5_arc");
  EXPECT_EQ(t.metadata.joint_names, test::kr5().kinematics.joint_names);
  EXPECT_EQ(t.waypoints[3].measured.size(), 6);
  EXPECT_EQ(t.waypoints[2].measured.size(), 0);
  EXPECT_DOUBLE_EQ(t.duration(), 7.5);
}

TEST(TrajectoryJson, TruncatedFilesAreRejectedWithTheirEndPosition) {
  const std::string text = trajectoryToJson(test::pickAndPlace());
  const std::size_t content = text.find_last_not_of("\n") + 1;
  for (std::size_t cut = 0; cut < content; cut += 7) {
    const std::string prefix = text.substr(0, cut);
    const std::string message = loadErrorOf([&] { parseTrajectoryJson(prefix, "cut.json"); });
    const int lines = static_cast<int>(std::count(prefix.begin(), prefix.end(), '\n')) + 1;
    ASSERT_THAT(message, HasSubstr("cut.json:" + std::to_string(lines) + ": column "))
        << "cut at " << cut << ": " << message;
  }
  // The checked-in truncated file (cut after 40 characters of line 19, inside waypoint 5).
  const auto file = test::dataDir() / "trajectory/truncated.json";
  EXPECT_EQ(loadErrorOf([&] { loadTrajectory(file); }),
            file.string() +
                ":19: column 41: syntax error while parsing array - unexpected end of input; "
                "expected ']'");
}

TEST(TrajectoryJson, CorruptionIsReportedAtItsLineAndColumn) {
  const auto file = test::dataDir() / "trajectory/corrupted.json";
  EXPECT_EQ(loadErrorOf([&] { loadTrajectory(file); }),
            file.string() +
                ":16: column 31: syntax error while parsing array - invalid literal; last read: "
                "'-1.2x'; expected ']'");
}

TEST(TrajectoryJson, NumberOverflowIsReportedAtItsPosition) {
  std::string text = trajectoryToJson(test::pickAndPlace());
  text.replace(text.find("[0.3,-1.4,"), 10, "[1e999,-1.4,");
  const int line =
      static_cast<int>(std::count(text.begin(), text.begin() + text.find("1e999"), '\n')) + 1;
  EXPECT_EQ(loadErrorOf([&] { parseTrajectoryJson(text, "f.json"); }),
            "f.json:" + std::to_string(line) + ": column 19: number overflow parsing '1e999'");
}

TEST(TrajectoryJson, RandomByteCorruptionNeverEscapesLoadError) {
  const std::string text = trajectoryToJson(test::pickAndPlace());
  std::mt19937 rng(14);
  std::uniform_int_distribution<std::size_t> where(0, text.size() - 1);
  std::uniform_int_distribution<int> byte(0, 255);
  int rejected = 0;
  for (int c = 0; c < test::caseCount(400); ++c) {
    std::string bad = text;
    for (int k = 0; k < 1 + c % 3; ++k) bad[where(rng)] = static_cast<char>(byte(rng));
    try {
      parseTrajectoryJson(bad, "fuzz.json");
    } catch (const LoadError& e) {
      ++rejected;
      ASSERT_EQ(std::string(e.what()).rfind("fuzz.json", 0), 0u) << e.what();
    } catch (const std::exception& e) {
      FAIL() << "escaped as " << e.what();
    }
  }
  EXPECT_GT(rejected, 0);
}

struct ContentCase {
  const char* what;
  std::string from, to;  ///< replace the first `from` in the fixture's text by `to`
  std::string expected;  ///< the message after "FILE: "
};

TEST(TrajectoryJson, ContentProblemsNameTheWaypointAndField) {
  const std::string text = trajectoryToJson(test::pickAndPlace());
  const std::vector<ContentCase> cases = {
      {"string in q", "[0.3,-1.4,", "[0.3,\"x\",",
       "waypoints[1].q[1]: expected a number, got string \"x\""},
      {"short q", "[0.6,-1.2,1.3,0.2,1.1,0.4]", "[0.6,-1.2,1.3,0.2,1.1]",
       "waypoints[2].q: has 5 values, the trajectory has 6 joints"},
      {"time order", "\"t\":4.0", "\"t\":2.5",
       "waypoints[4].t: 2.5 does not come after the previous waypoint's 3"},
      {"negative time", "\"t\":0.0", "\"t\":-1.0", "waypoints[0].t: -1 is not a finite time ≥ 0"},
      {"missing t", "{\"t\":1.0,", "{", "waypoints[1].t: is missing"},
      {"null measured", "\"measured\":[", "\"measured\":null,\"x\":[",
       "waypoints[3].measured: expected an array of numbers, got null"},
      {"joint names", "\"joint_names\"", "\"joints\"", "metadata.joint_names: is missing"},
      {"duplicate joint", "\"joint_a2\",", "\"joint_a1\",",
       "metadata.joint_names[1]: repeats 'joint_a1'"},
      {"schema", "\"schema_version\": 1", "\"schema_version\": 2",
       "schema_version: 2 is newer than this HandGuide reads (1)"},
      {"format", "\"handguide-trajectory\"", "\"something-else\"",
       "format: 'something-else' is not \"handguide-trajectory\""},
      {"units", "\"rad\"", "\"deg\"",
       "metadata.units.position: 'deg' is not supported (only \"rad\")"},
      {"interpolation", "\"pchip\"", "\"linear\"",
       "interpolation: 'linear' is not one of \"pchip\", \"stop_at_waypoints\", \"quintic\""},
      {"huge number", "[0.3,-1.4,", "[1e999,-1.4,", ""},
  };
  for (const ContentCase& c : cases) {
    std::string bad = text;
    const auto at = bad.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.what;
    bad.replace(at, c.from.size(), c.to);
    if (c.expected.empty()) continue;
    EXPECT_EQ(loadErrorOf([&] { parseTrajectoryJson(bad, "f.json"); }), "f.json: " + c.expected)
        << c.what;
  }
}

// ---------------------------------------------------------------------------------------------

TEST(TrajectoryFiles, NewerSchemaIsRefusedWithItsVersionAndNothingIsLoaded) {
  // A document and a recorder journal from a newer HandGuide: refused whole, naming the version,
  // through every entry point (loadTrajectory() recognises a journal by its content).
  std::string document = test::readText(test::dataDir() / "trajectory/pick_and_place.json");
  const auto version = document.find("\"schema_version\": 1");
  ASSERT_NE(version, std::string::npos);
  document.replace(version, 19, "\"schema_version\": 3");
  const auto newer_document = test::writeTemp("schema/newer.json", document);
  EXPECT_EQ(loadErrorOf([&] { loadTrajectory(newer_document); }),
            newer_document.string() + ": schema_version: 3 is newer than this HandGuide reads (1)");

  std::string journal = test::readText(test::dataDir() / "trajectory/crashed_recording.jsonl");
  const auto journal_version = journal.find("\"schema_version\":1");
  ASSERT_NE(journal_version, std::string::npos);
  journal.replace(journal_version, 18, "\"schema_version\":2");
  const auto newer_journal = test::writeTemp("schema/newer.journal.jsonl", journal);
  const std::string expected =
      newer_journal.string() + ":1: schema_version: 2 is newer than this HandGuide reads (1)";
  EXPECT_EQ(loadErrorOf([&] { loadTrajectory(newer_journal); }), expected);
  EXPECT_EQ(loadErrorOf([&] { recoverJournal(newer_journal); }), expected);
}

TEST(TrajectoryCsv, RoundTripIsBitwiseExactForTimesAndJoints) {
  std::mt19937 rng(21);
  for (int c = 0; c < test::caseCount(20); ++c) {
    Trajectory original = test::randomTrajectory(test::kr5().kinematics, rng, 3 + c * 5);
    if (original.size() >= 4) addAwkwardValues(original);
    const Trajectory parsed = parseTrajectoryCsv(trajectoryToCsv(original), "mem.csv");
    ASSERT_EQ(parsed.size(), original.size());
    EXPECT_EQ(parsed.metadata.joint_names, original.metadata.joint_names);
    for (std::size_t i = 0; i < original.size(); ++i) {
      Waypoint expected = original.waypoints[i];
      expected.measured.resize(0);  // CSV carries the commanded joints only
      ASSERT_TRUE(parsed.waypoints[i] == expected) << "case " << c << " row " << i;
    }
  }
}

TEST(TrajectoryCsv, HeaderIsTimeThenJointNames) {
  const std::string csv = trajectoryToCsv(test::pickAndPlace());
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "t,joint_a1,joint_a2,joint_a3,joint_a4,joint_a5,joint_a6");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 9);
}

TEST(TrajectoryCsv, AcceptsBomCrlfSpacesAndBlankLines) {
  const Trajectory t =
      parseTrajectoryCsv("\xEF\xBB\xBFt, a , b\r\n\r\n0, 1.5,2\r\n 0.25 ,-1,3e-2\r\n\n", "x.csv");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t.metadata.joint_names, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(t.waypoints[1].t_s, 0.25);
  EXPECT_EQ(t.waypoints[1].q[1], 0.03);
}

TEST(TrajectoryCsv, ErrorsNameTheLineAndColumn) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"t,a,b\n0,1,2\n0.1,1,abc\n", "x.csv:3: column 3 (b): 'abc' is not a number"},
      {"t,a,b\n0,1,2\n\n0.1,1\n", "x.csv:4: row: has 2 values, the header has 3 columns"},
      {"t,a,b\n0,1,2\n0.2,1,2\n0.1,1,2\n",
       "x.csv:4: column 1 (t): time 0.1 does not come after the previous row's"},
      {"t,a,b\n0,1,nan\n", "x.csv:2: column 3 (b): 'nan' is not a finite number"},
      {"t,a,b\n0,1,\n", "x.csv:2: column 3 (b): '' is not a number"},
      {"time,a\n0,1\n", "x.csv:1: column 1: the header must start with 't', got 'time'"},
      {"t,a,a\n0,1,2\n", "x.csv:1: column 3: repeats the joint name 'a'"},
      {"t,a\n", "x.csv:1: rows: no data rows after the header"},
      {"", "x.csv: header: the file is empty"},
      {"t,a\n-1,0\n", "x.csv:2: column 1 (t): time -1 is negative"},
  };
  for (const auto& [text, expected] : cases)
    EXPECT_EQ(loadErrorOf([&] { parseTrajectoryCsv(text, "x.csv"); }), expected) << text;
}

}  // namespace
}  // namespace hg
