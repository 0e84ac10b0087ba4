// Finding the recordings a crash interrupted (core/trajectory/autosave): unfinished journals
// with waypoints are offered newest first, finished and empty ones are not, and damaged or
// newer-schema ones are listed with the reason they cannot be recovered.
#include "core/trajectory/autosave.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>

#include "core/trajectory/trajectory_io.hpp"
#include "tests/support/test_paths.hpp"

namespace hg {
namespace {
namespace fs = std::filesystem;

Trajectory recording(const std::string& name, int waypoints) {
  Trajectory t;
  t.metadata.name = name;
  t.metadata.robot = "kuka_kr5_arc";
  t.metadata.joint_names = {"joint_a1", "joint_a2"};
  t.metadata.created_utc = "2026-12-17T12:00:00Z";
  t.metadata.source = "recording";
  for (int i = 0; i < waypoints; ++i)
    t.waypoints.push_back({0.05 * i, Eigen::Vector2d(0.01 * i, -0.02 * i), {}});
  return t;
}

std::string journal(const Trajectory& t, bool finished) {
  std::string text = journalHeaderLine(t);
  for (const Waypoint& w : t.waypoints) text += journalWaypointLine(w);
  if (finished) text += journalEndLine(t.size());
  return text;
}

/// Writes `text` into the folder with a modification time `age_s` seconds in the past.
fs::path put(const fs::path& folder, const std::string& name, const std::string& text, int age_s) {
  const fs::path file =
      test::writeTemp("autosave/" + folder.filename().string() + "/" + name, text);
  fs::last_write_time(file, fs::file_time_type::clock::now() - std::chrono::seconds(age_s));
  return file;
}

TEST(Autosave, UnfinishedJournalsAreFoundNewestFirstWithTheirProblems) {
  const fs::path folder = test::writeTemp("autosave/found/.keep", "").parent_path();
  const fs::path older = put(folder, "older.jsonl", journal(recording("morning", 4), false), 300);
  const fs::path newer = put(folder, "newer.jsonl", journal(recording("noon", 7), false), 10);
  std::string torn = journal(recording("torn", 3), false) + "{\"t\":0.2,\"q\":[0.1,";
  const fs::path torn_file = put(folder, "torn.jsonl", torn, 100);
  put(folder, "finished.jsonl", journal(recording("done", 5), true), 5);
  put(folder, "empty.jsonl", journal(recording("nothing", 0), false), 5);
  put(folder, "notes.txt", "not a journal", 5);
  const fs::path damaged = put(folder, "damaged.jsonl", "garbage\n", 200);
  std::string future = journal(recording("future", 2), false);
  future.replace(future.find("\"schema_version\":1"), 18, "\"schema_version\":9");
  const fs::path newer_schema = put(folder, "future.jsonl", future, 50);

  const std::vector<AutosaveEntry> found = findRecoverableJournals(folder);
  ASSERT_EQ(found.size(), 5u);
  EXPECT_EQ(found[0].file, newer);
  EXPECT_EQ(found[0].name, "noon");
  EXPECT_EQ(found[0].waypoints, 7u);
  EXPECT_EQ(found[0].error, "");
  EXPECT_EQ(found[1].file, newer_schema);
  EXPECT_EQ(found[1].error,
            newer_schema.string() + ":1: schema_version: 9 is newer than this HandGuide reads (1)");
  EXPECT_EQ(found[2].file, torn_file);
  EXPECT_EQ(found[2].waypoints, 3u);  // the torn last line is the write the crash interrupted
  EXPECT_EQ(found[3].file, damaged);
  EXPECT_EQ(found[3].error.rfind(damaged.string() + ":1:", 0), 0u) << found[3].error;
  EXPECT_EQ(found[4].file, older);
  EXPECT_EQ(found[4].waypoints, 4u);

  // What was found is what loadTrajectory() recovers.
  EXPECT_EQ(loadTrajectory(newer), recording("noon", 7));

  // The desktop app's view: a finished journal still in the folder is unsaved work as well.
  const std::vector<AutosaveEntry> all = findRecoverableJournals(folder, true);
  ASSERT_EQ(all.size(), 6u);
  EXPECT_EQ(all[0].name, "done");
  EXPECT_TRUE(all[0].finished);
  EXPECT_EQ(all[0].waypoints, 5u);
  EXPECT_FALSE(all[1].finished);
  EXPECT_EQ(all[1].file, newer);
}

TEST(Autosave, MissingFolderHoldsNothing) {
  EXPECT_TRUE(findRecoverableJournals("/nonexistent/handguide/autosave").empty());
}

TEST(Autosave, DefaultFolderFollowsXdgStateHome) {
  const char* old_state = std::getenv("XDG_STATE_HOME");
  const std::string saved = old_state ? old_state : "";
  const std::string saved_home = std::getenv("HOME") ? std::getenv("HOME") : "";
  ::setenv("XDG_STATE_HOME", "/var/state", 1);
  EXPECT_EQ(defaultAutosaveFolder(), fs::path("/var/state/handguide/autosave"));
  ::setenv("XDG_STATE_HOME", "relative/ignored", 1);  // the spec says relative paths are invalid
  ::setenv("HOME", "/home/op", 1);
  EXPECT_EQ(defaultAutosaveFolder(), fs::path("/home/op/.local/state/handguide/autosave"));
  ::setenv("HOME", saved_home.c_str(), 1);
  if (old_state)
    ::setenv("XDG_STATE_HOME", saved.c_str(), 1);
  else
    ::unsetenv("XDG_STATE_HOME");
}

}  // namespace
}  // namespace hg
