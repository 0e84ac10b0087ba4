#pragma once
/// Cell files in the desktop app (core/cell/FORMAT.md): what the workstation holds becomes a
/// Cell, and a Cell becomes the workstation again — the model with its package paths, the robot
/// link, the placement (an accepted registration with its date and figures, or a manual one),
/// the registration seed, the scan and its colouring. The window adds what its panels hold: the
/// headset settings, the last registration result, the camera and the trajectories.
///
/// Threading: GUI thread only.

#include <QString>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/cell/cell_file.hpp"
#include "core/registration/robot_registration.hpp"

namespace hg {

class SessionController;

/// The window's part of a cell: the Connections panel's headset settings, the Registration
/// panel's result, the 3D view's camera and the Trajectories panel's list.
struct CellWindowState {
  QString headset_address = "127.0.0.1";
  int headset_port = 8765;
  std::filesystem::path token_file;
  bool headset_serving = false;
  std::optional<RegistrationResult> registration_result;  ///< the figures shown
  std::optional<CellView::Camera> camera;                 ///< none without a 3D view
  std::vector<Trajectory> trajectories;
};

/// A registration result's figures as a cell keeps them, and back (status Ok; the gate is
/// left for the reader to judge).
CellRegistrationResult cellRegistrationResult(const RegistrationResult& result);
RegistrationResult registrationResult(const CellRegistrationResult& figures);

/// The workstation as a Cell (trajectories inline).
Cell captureCell(const SessionController& controller, const CellWindowState& window);

/// Loads the cell's model, connects its robot link, restores the placement and the seed, opens
/// the scan and colours it as the cell says. False with `error` when the model cannot be loaded or
/// the link cannot start (both logged); a missing scan is a logged warning.
bool restoreCell(SessionController& controller, const Cell& cell, std::string& error);

}  // namespace hg
