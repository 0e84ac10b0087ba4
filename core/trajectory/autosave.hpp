#pragma once
/// Recovering recordings after a crash: the recorder's journals (trajectory_io.hpp) that an
/// interrupted recording left in the autosave folder, found at the next start so that the
/// app can offer them. Finding and reading them is here; asking the user is the app's (the
/// desktop app keeps a recording's journal until the trajectory is saved or discarded, so a
/// finished journal left in its folder is unsaved work too: it lists them with
/// `include_finished`).

#include <filesystem>
#include <string>
#include <vector>

namespace hg {

/// One journal in the autosave folder.
struct AutosaveEntry {
  std::filesystem::path file;
  std::string name;           ///< the recording's name (its metadata)
  std::size_t waypoints = 0;  ///< waypoints recoverJournal() gives back
  bool finished = false;      ///< the recording ended (the journal has its end record)
  std::string error;          ///< not empty: the journal cannot be recovered, and why
};

/// The journals (`*.jsonl`) in `folder` whose recording did not finish and that hold waypoints,
/// newest first; finished ones (with their end record; unless `include_finished`) and empty
/// ones are left out. A journal that cannot be read (damaged, or from a newer HandGuide) is
/// listed with its error. A missing folder holds none.
std::vector<AutosaveEntry> findRecoverableJournals(const std::filesystem::path& folder,
                                                   bool include_finished = false);

/// The per-user autosave folder: `$XDG_STATE_HOME/handguide/autosave`, else
/// `$HOME/.local/state/handguide/autosave` (the XDG base directory default).
std::filesystem::path defaultAutosaveFolder();

}  // namespace hg
