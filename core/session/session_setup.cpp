#include "core/session/session_setup.hpp"

#include <cmath>
#include <sstream>

#include "core/cell/cell_file.hpp"

namespace hg {

Result<void> validateSetup(const SessionSetup& setup) {
  const double timeout = setup.session.hand_timeout_s;
  if (!(timeout > 0.0) || !std::isfinite(timeout))
    return invalid("--hand-timeout", "--hand-timeout must be positive");
  if (setup.robot.kind != LinkSpec::Kind::Simulated && timeout > kMaxRealHandTimeoutS) {
    return invalid("--hand-timeout", "--hand-timeout ", timeout, " s is longer than ",
                   kMaxRealHandTimeoutS, " s, the most a real robot link (", setup.robot.describe(),
                   ") allows: lost tracking must stop the robot within it");
  }
  return ok();
}

SessionSetup setupFromCell(const Cell& cell, bool* has_link) {
  SessionSetup setup;
  setup.session.model_file = cell.model_file;
  setup.session.model.packages.package_paths = cell.package_paths;
  if (has_link) *has_link = cell.robot_link.kind != CellRobotLink::Kind::None;
  if (cell.robot_link.kind == CellRobotLink::Kind::Rsi) {
    setup.robot.kind = LinkSpec::Kind::Rsi;
    setup.robot.host = cell.robot_link.host;
    setup.robot.port = cell.robot_link.port;
    setup.robot.cycle_s = cell.robot_link.cycle_ms / 1000.0;
    setup.session.motion.cycle_s = setup.robot.cycle_s;
  }
  if (cell.registration) {
    if (cell.registration->kind == Placement::Registered)
      setup.registration = *cell.registration;
    else
      setup.world_base = cell.registration->T_world_base;
  }
  setup.scan_file = cell.scan_file;
  return setup;
}

}  // namespace hg
