#pragma once
/// Cell files in the desktop app (core/cell/FORMAT.md): what the workstation holds becomes a
/// Cell, and a Cell becomes the workstation again — the model with its package paths, the robot
/// link, the placement (an accepted registration with its date and figures, or a manual one)
/// and the scan. The window adds what its panels hold: the headset settings and the
/// trajectories.
///
/// Threading: GUI thread only.

#include <QString>
#include <filesystem>
#include <string>
#include <vector>

#include "core/cell/cell_file.hpp"

namespace hg {

class SessionController;

/// The window's part of a cell: the Connections panel's headset settings and the Trajectories
/// panel's list.
struct CellWindowState {
  QString headset_address = "127.0.0.1";
  int headset_port = 8765;
  std::filesystem::path token_file;
  bool headset_serving = false;
  std::vector<Trajectory> trajectories;
};

/// The workstation as a Cell (trajectories inline).
Cell captureCell(const SessionController& controller, const CellWindowState& window);

/// Loads the cell's model, connects its robot link, restores the placement and opens the
/// scan. False with `error` when the model cannot be loaded or the link cannot start (both
/// logged); a missing scan is a logged warning.
bool restoreCell(SessionController& controller, const Cell& cell, std::string& error);

}  // namespace hg
