#pragma once
/// Trajectory files: the JSON document (schema in FORMAT.md), the recorder's append-only journal
/// (the autosave, recoverable after a crash) and CSV (`t,<joint names…>`, seconds and radians).
/// Saving is atomic (temporary file in the same folder, fsync, rename). Loading validates
/// everything and throws LoadError naming the file and the position of the first problem: line
/// and column for JSON syntax and CSV, the waypoint index and field for JSON content.

#include <filesystem>
#include <string>
#include <vector>

#include "core/trajectory/trajectory.hpp"

namespace hg {

/// The JSON schema version this build writes and the newest it reads.
inline constexpr int kTrajectorySchemaVersion = 1;

/// The JSON document text (one waypoint per line). Throws LoadError when validateTrajectory()
/// finds a problem (JSON has no NaN or infinity).
std::string trajectoryToJson(const Trajectory& trajectory);
/// Parses a JSON document; `origin` names it in error messages.
Trajectory parseTrajectoryJson(const std::string& text, const std::string& origin);

/// Writes the JSON document atomically.
void saveTrajectory(const Trajectory& trajectory, const std::filesystem::path& file);
/// Loads a JSON document or, when the file is a recorder journal, recovers it
/// (recoverJournal()).
Trajectory loadTrajectory(const std::filesystem::path& file);

/// What recovering a journal found.
struct JournalRecovery {
  Trajectory trajectory;
  bool complete = false;  ///< the recorder finished it (an end record is present)
  int dropped_lines = 0;  ///< a torn last line (the write the crash interrupted) is dropped
};
/// Reads a recorder journal. A torn last line is dropped; any other bad line throws LoadError
/// with its line number.
JournalRecovery recoverJournal(const std::filesystem::path& file);
/// Parses journal text (see recoverJournal()).
JournalRecovery parseJournal(const std::string& text, const std::string& origin);
/// The journal's first line for a recording (no waypoints), newline-terminated.
std::string journalHeaderLine(const Trajectory& trajectory);
/// One journal record for a waypoint, newline-terminated.
std::string journalWaypointLine(const Waypoint& waypoint);
/// The journal's closing record, newline-terminated.
std::string journalEndLine(std::size_t waypoints);

/// CSV text: header `t,<joint names…>`, one row per waypoint (commanded joints), shortest
/// round-trip decimal numbers.
std::string trajectoryToCsv(const Trajectory& trajectory);
/// CSV text of samples (e.g. sampleUniformly()) with the trajectory's joint names.
std::string samplesToCsv(const std::vector<std::string>& joint_names,
                         const std::vector<Waypoint>& samples);
/// Parses CSV in that layout. Blank lines and a UTF-8 BOM are ignored, CRLF is accepted. The
/// metadata holds the header's joint names; robot, name and created are left for the caller.
Trajectory parseTrajectoryCsv(const std::string& text, const std::string& origin);
/// Reads a CSV file (parseTrajectoryCsv()).
Trajectory loadTrajectoryCsv(const std::filesystem::path& file);

}  // namespace hg
