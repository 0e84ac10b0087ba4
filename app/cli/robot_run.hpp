#pragma once
/// What every CLI command that moves a robot (`serve`, `trajectory replay`, `rsi-link`) shares
/// beside the SessionRunner: SIGINT and SIGTERM as a request for a smooth stop, the wait until
/// the robot rests, the line that says so, real-time scheduling, and the per-joint limit
/// fractions of the summary.

#include <nlohmann/json.hpp>
#include <string>

#include "core/link/robot_link.hpp"
#include "core/session/session_runner.hpp"

namespace hg::cli {

/// Routes SIGINT and SIGTERM to interruptRequested() (call once, before the robot can move).
void installInterruptHandlers();
/// True once SIGINT or SIGTERM arrived.
bool interruptRequested();
/// "SIGINT" or "SIGTERM": the signal that arrived first (empty before).
std::string interruptName();

/// After a stop: steps `runner` every 2 ms until the robot rests or `timeout_s` passed. Returns
/// whether it rests.
bool waitUntilAtRest(SessionRunner& runner, double timeout_s = 30.0);
/// The interrupted command's line on stderr: "handguide-cli COMMAND: SIGINT: the robot was
/// brought to a smooth stop and is at rest" (or, when it is not, that it is still moving).
void reportInterrupt(const std::string& command, bool at_rest);

/// The real-time requests of a command that runs a robot (core/link/realtime.hpp): locks the
/// process's memory and, when `thread_priority` > 0, puts the calling thread (`thread_what`,
/// e.g. serve's event loop) under SCHED_FIFO at that priority. Prints one line,
/// "handguide-cli COMMAND: real-time scheduling refused: …", when any of them or `link`'s cycle
/// thread was refused; nothing when all were granted or HANDGUIDE_NO_REALTIME=1.
void requestRealtime(const std::string& command, const RobotLink* link, int thread_priority = 0,
                     const char* thread_what = "");

/// `peak_speed_fraction` and `peak_acceleration_fraction`: per joint, in chain order, the
/// link's peak as a share of that joint's own limit (the generator's, MotionLimits::fromModel).
nlohmann::json peakFractions(const LinkStatistics& stats, const KinematicModel& kinematics,
                             const MotionSettings& motion);

}  // namespace hg::cli
