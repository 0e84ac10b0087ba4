// Fuzz target: trajectory files — the JSON document, the recorder's journal and CSV. The first
// byte picks the reader; the rest is the file's text. Whatever parses must survive a round trip
// through the writer unchanged (the writers emit only what the readers accept).
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/common/error.hpp"
#include "core/trajectory/trajectory_io.hpp"

namespace {

void roundTrip(const hg::Trajectory& parsed) {
  const hg::Trajectory again = hg::parseTrajectoryJson(hg::trajectoryToJson(parsed), "again");
  if (!(again == parsed)) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    switch (data[0] % 3) {
      case 0:
        roundTrip(hg::parseTrajectoryJson(text, "fuzz.json"));
        break;
      case 1: {
        const hg::JournalRecovery recovery = hg::parseJournal(text, "fuzz.journal");
        if (recovery.dropped_lines < 0 || recovery.dropped_lines > 1) __builtin_trap();
        if (!recovery.trajectory.empty()) roundTrip(recovery.trajectory);
        break;
      }
      default: {
        const hg::Trajectory parsed = hg::parseTrajectoryCsv(text, "fuzz.csv");
        const hg::Trajectory again =
            hg::parseTrajectoryCsv(hg::trajectoryToCsv(parsed), "again.csv");
        if (!(again.waypoints == parsed.waypoints)) __builtin_trap();
        break;
      }
    }
  } catch (const hg::LoadError&) {
    // Refused with a message: the expected outcome for most inputs.
  }
  return 0;
}
