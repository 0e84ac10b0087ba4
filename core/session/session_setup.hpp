#pragma once
/// What a driver sets up before anything moves, in one value: the model and the session's
/// settings, the robot link, the robot's place, the scan and collision checking. The CLI makes
/// it from its options (app/cli/serve_options.cpp), the desktop app from its options and a cell
/// file (bridge/cell_adapter.cpp) through setupFromCell(); SessionRunner::start() turns it
/// into a running session, the same way for every driver.

#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <string>

#include "core/common/result.hpp"
#include "core/session/link_factory.hpp"
#include "core/session/session.hpp"

namespace hg {

struct Cell;

/// The longest --hand-timeout a real robot link (rsi:, ros) takes, s. A simulated robot takes
/// more (software WebGL in a browser test draws 4–10 frames a second).
inline constexpr double kMaxRealHandTimeoutS = 0.2;

struct SessionSetup {
  SessionSettings session;                      ///< the model, guidance, motion, hand timeout
  LinkSpec robot;                               ///< which robot link (default: the simulated robot)
  LinkFactoryOptions link;                      ///< the simulated robot's start
  std::optional<Eigen::Isometry3d> world_base;  ///< the operator's manual placement
  /// An accepted registration from a cell, restored as unverified with its figures, date and
  /// quality (PlacementKeeper::restoreRegistration); ignored with world_base.
  std::optional<RobotPlacement> registration;
  std::filesystem::path scan_file;  ///< the collision world's scan; empty: none
  bool collision = true;            ///< collision checking (with a scan)
};

/// Success when usable; otherwise one line naming the option (CLI spelling) and the rule.
Result<void> validateSetup(const SessionSetup& setup);

/// A cell's model and package paths, robot link (RSI cycle included), placement (an accepted
/// registration comes back unverified) and scan. `None` as the cell's link keeps the simulated
/// robot and sets `has_link` false.
SessionSetup setupFromCell(const Cell& cell, bool* has_link = nullptr);

}  // namespace hg
