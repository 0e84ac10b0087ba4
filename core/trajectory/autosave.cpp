#include "core/trajectory/autosave.hpp"

#include <algorithm>
#include <cstdlib>
#include <system_error>

#include "core/common/error.hpp"
#include "core/trajectory/trajectory_io.hpp"

namespace hg {
namespace fs = std::filesystem;

std::vector<AutosaveEntry> findRecoverableJournals(const fs::path& folder, bool include_finished) {
  std::vector<std::pair<fs::file_time_type, AutosaveEntry>> found;
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::path& file = it->path();
    if (file.extension() != ".jsonl" || !it->is_regular_file(ec)) continue;
    AutosaveEntry entry;
    entry.file = file;
    try {
      const JournalRecovery recovery = recoverJournal(file);
      if ((recovery.complete && !include_finished) || recovery.trajectory.empty()) continue;
      entry.finished = recovery.complete;
      entry.name = recovery.trajectory.metadata.name;
      entry.waypoints = recovery.trajectory.size();
    } catch (const LoadError& error) {
      entry.error = error.what();
    }
    found.emplace_back(it->last_write_time(ec), std::move(entry));
  }
  std::stable_sort(found.begin(), found.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second.file < b.second.file;
  });
  std::vector<AutosaveEntry> entries;
  for (auto& [time, entry] : found) entries.push_back(std::move(entry));
  return entries;
}

fs::path defaultAutosaveFolder() {
  const char* state = std::getenv("XDG_STATE_HOME");
  if (state && *state && fs::path(state).is_absolute())
    return fs::path(state) / "handguide" / "autosave";
  const char* home = std::getenv("HOME");
  return fs::path(home && *home ? home : ".") / ".local" / "state" / "handguide" / "autosave";
}

}  // namespace hg
