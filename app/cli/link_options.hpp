#pragma once
/// The robot link options of `serve` (and the app): `--robot sim|rsi:HOST:PORT`.

#include <memory>
#include <string>

#include "app/cli/arguments.hpp"
#include "core/kinematics/kinematic_model.hpp"
#include "core/link/robot_link.hpp"
#include "core/motion/motion_types.hpp"

namespace hg::cli {

struct HostPort {
  std::string host;
  int port = 0;
};

/// Parses "HOST:PORT" (an empty HOST means 0.0.0.0); UsageError naming `option` otherwise.
HostPort hostPort(const std::string& text, const std::string& option);

/// The state's name in JSON output ("connected", "lost", ...).
const char* linkStateName(LinkState state);

/// The link named by a --robot value: "sim" (the real-time simulated KR 5, starting at
/// `sim_start` or zeros clamped into the limits when empty) or "rsi:HOST:PORT" (our RSI server
/// bound to HOST:PORT). Throws UsageError for anything else.
std::unique_ptr<RobotLink> makeRobotLink(const std::string& spec, const KinematicModel& model,
                                         const MotionSettings& motion,
                                         const JointVector& sim_start = {});

}  // namespace hg::cli
