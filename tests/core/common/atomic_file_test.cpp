// Atomic saves (core/common/atomic_file): a save that fails — the folder is missing, the disk is
// full, the target cannot be replaced — leaves the old file exactly as it was, leaves no
// temporary file behind, and says which file and which step failed.
#include "core/common/atomic_file.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <string>
#include <vector>

#include "core/common/error.hpp"
#include "core/trajectory/trajectory_io.hpp"
#include "tests/support/test_paths.hpp"

namespace hg {
namespace {
namespace fs = std::filesystem;

/// A fresh, empty folder for one test.
fs::path freshFolder(const std::string& name) {
  const fs::path folder = test::writeTemp("atomic/" + name + "/.keep", "").parent_path();
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.path().filename() != ".keep") fs::remove_all(entry.path());
  return folder;
}

/// The files in `folder` other than .keep (a failed save must leave no temporary behind).
std::vector<std::string> listing(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.path().filename() != ".keep") names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

template <typename Run>
std::string errorOf(Run run) {
  try {
    run();
  } catch (const LoadError& e) {
    return e.what();
  }
  return "<saved>";
}

/// Caps the size of any file this process writes (as a full disk would), for one scope.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    ::getrlimit(RLIMIT_FSIZE, &m_old);
    m_old_handler = std::signal(SIGXFSZ, SIG_IGN);  // write() then fails with EFBIG
    rlimit limit = m_old;
    limit.rlim_cur = bytes;
    ::setrlimit(RLIMIT_FSIZE, &limit);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &m_old);
    std::signal(SIGXFSZ, m_old_handler);
  }

 private:
  rlimit m_old{};
  void (*m_old_handler)(int) = nullptr;
};

TEST(AtomicSave, ReplacesTheFileWithTheNewTextAndMode) {
  const fs::path folder = freshFolder("replace");
  const fs::path file = folder / "a.json";
  writeFileAtomically(file, "old");
  writeFileAtomically(file, "new text", 0600);
  EXPECT_EQ(test::readText(file), "new text");
  EXPECT_EQ(fs::status(file).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write);
  EXPECT_EQ(listing(folder), std::vector<std::string>{"a.json"});
}

TEST(AtomicSave, MissingFolderIsNamedAndNothingIsCreated) {
  const fs::path folder = freshFolder("missing");
  const fs::path file = folder / "no_such_folder" / "a.json";
  const std::string error = errorOf([&] { writeFileAtomically(file, "text"); });
  const std::string prefix = file.string() + ": save: cannot create " +
                             (folder / "no_such_folder").string() + "/.a.json.tmp-";
  EXPECT_EQ(error.rfind(prefix, 0), 0u) << error;
  EXPECT_TRUE(error.ends_with(": No such file or directory")) << error;
  EXPECT_FALSE(fs::exists(folder / "no_such_folder"));
  EXPECT_TRUE(listing(folder).empty());
}

TEST(AtomicSave, FullDiskLeavesTheOldFileIntact) {
  const fs::path folder = freshFolder("full");
  const fs::path file = folder / "taught.json";
  writeFileAtomically(file, "the old trajectory");
  const std::string big(256 * 1024, 'x');
  std::string error;
  {
    const FileSizeLimit limit(4096);
    error = errorOf([&] { writeFileAtomically(file, big); });
  }
  EXPECT_EQ(
      error.rfind(file.string() + ": save: cannot write " + folder.string() + "/.taught.json.tmp-",
                  0),
      0u)
      << error;
  EXPECT_TRUE(error.ends_with(": File too large")) << error;
  EXPECT_EQ(test::readText(file), "the old trajectory");
  EXPECT_EQ(listing(folder), std::vector<std::string>{"taught.json"});
}

TEST(AtomicSave, TargetThatCannotBeReplacedIsLeftAlone) {
  // A folder in the target's place: the rename fails, the folder and its content stay.
  const fs::path folder = freshFolder("occupied");
  const fs::path file = folder / "cell.json";
  fs::create_directory(file);
  writeFileAtomically(file / "inside.txt", "kept");
  const std::string error = errorOf([&] { writeFileAtomically(file, "text"); });
  EXPECT_EQ(error, file.string() + ": save: cannot rename into place: Is a directory");
  EXPECT_EQ(test::readText(file / "inside.txt"), "kept");
  EXPECT_EQ(listing(folder), std::vector<std::string>{"cell.json"});
}

TEST(AtomicSave, FailedTrajectorySaveKeepsTheOldTrajectoryLoadable) {
  const fs::path folder = freshFolder("trajectory");
  const fs::path file = folder / "pick.json";
  const Trajectory old = loadTrajectory(test::dataDir() / "trajectory/pick_and_place.json");
  saveTrajectory(old, file);
  Trajectory bigger = old;
  bigger.metadata.name = "new";
  const Waypoint last = old.waypoints.back();
  for (int i = 1; i < 5000; ++i)
    bigger.waypoints.push_back({last.t_s + 0.01 * i, last.q, last.measured});
  std::string error;
  {
    const FileSizeLimit limit(64 * 1024);
    error = errorOf([&] { saveTrajectory(bigger, file); });
  }
  EXPECT_TRUE(error.ends_with(": File too large")) << error;
  EXPECT_EQ(loadTrajectory(file), old);
  EXPECT_EQ(listing(folder), std::vector<std::string>{"pick.json"});
}

}  // namespace
}  // namespace hg
