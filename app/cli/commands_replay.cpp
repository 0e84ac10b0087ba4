// handguide-cli trajectory replay: play a trajectory on the simulated robot or over RSI, streamed
// setpoint by setpoint with the link's generator as the safety filter, after a slow approach to
// the first waypoint. A driver on the SessionRunner: the replay takes control through the
// Session (SessionControl::beginReplay), the collision scene follows the robot's reported joints,
// and SIGINT/SIGTERM bring the robot to a smooth stop.
#include <chrono>
#include <iostream>
#include <thread>

#include "app/cli/command.hpp"
#include "app/cli/json_output.hpp"
#include "app/cli/link_options.hpp"
#include "app/cli/robot_loading.hpp"
#include "app/cli/robot_run.hpp"
#include "app/cli/serve_options.hpp"
#include "core/collision/collision_monitor.hpp"
#include "core/session/session_runner.hpp"
#include "core/trajectory/replay.hpp"
#include "core/trajectory/trajectory_io.hpp"

namespace hg::cli {
namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

/// Asks on the terminal whether to go on from the first waypoint.
bool confirmOnTerminal() {
  std::cerr << "handguide-cli trajectory replay: the robot is at the first waypoint. Play the "
               "trajectory? [y/N] "
            << std::flush;
  std::string answer;
  if (!std::getline(std::cin, answer)) return false;
  return answer == "y" || answer == "Y" || answer == "yes";
}

/// The replay's setup: the model, the link, the TCP cap and, with --scan, the robot's place.
SessionSetup replaySetup(const Arguments& args) {
  SessionSetup setup;
  setup.session.model_file = args.value("model").value_or(bundledKr5().string());
  setup.session.model = modelLoadSettings(args, /*load_meshes=*/args.has("scan"));
  setup.session.base_link = args.value("base").value_or("");
  setup.session.tip_link = args.value("tip").value_or("");
  setup.session.motion.tcp_speed_cap_mps = args.number("tcp-cap").value_or(0.25);
  setup.robot = robotSpec(args.value("robot").value_or("sim"));
  if (args.has("joints") && setup.robot.kind != LinkSpec::Kind::Simulated)
    throw UsageError("--joints sets the simulated robot's start only");
  if (args.has("scan")) {
    const auto world_base = args.value("world-base");
    if (!world_base)
      throw UsageError("--scan needs --world-base x,y,z,yaw_deg (the robot's place in it)");
    setup.world_base = worldBaseOption(*world_base, "world-base");
    setup.scan_file = *args.value("scan");
  } else if (args.has("world-base")) {
    throw UsageError("--world-base goes with --scan FILE");
  }
  return setup;
}

/// Steps the runner until `done` or `timeout_s`; false on timeout or an interrupt.
template <typename Done>
bool stepUntil(SessionRunner& runner, double timeout_s, Done done) {
  const auto start = Clock::now();
  while (!done()) {
    if (seconds(start) > timeout_s || interruptRequested()) return false;
    runner.step();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

int replay(const std::vector<std::string>& argv) {
  auto options = robotOptions();
  options.insert({"model", "robot", "joints", "speed", "approach-speed", "tcp-cap", "timeout-s",
                  "scan", "world-base"});
  const Arguments args(argv, options, {"yes"});
  const std::string file = args.positional(0, "FILE (the trajectory to replay)");
  SessionSetup setup = replaySetup(args);
  const Trajectory trajectory = loadTrajectory(file);
  ReplaySettings settings;  // the session's own once it runs (below)
  settings.speed_override = args.number("speed").value_or(100.0) / 100.0;
  settings.approach_velocity_scale = args.number("approach-speed").value_or(20.0) / 100.0;
  if (const Result<void> problem = validateReplaySettings(settings); !problem)
    throw UsageError(problem.error().text());

  Session session(setup.session);
  if (const auto joints = args.value("joints")) {
    const Eigen::VectorXd start =
        jointsValue(*joints, "joints", session.robot().model(), session.robot().kinematics());
    if (!session.robot().kinematics().withinLimits(start))
      throw UsageError("--joints lies outside the joint limits");
    setup.link.sim_start = start;
  }
  SessionRunner runner(session);
  installInterruptHandlers();
  if (const Result<void> started = runner.start(setup); !started)
    throw UsageError(started.error().text());
  requestRealtime("trajectory replay", session.link().get());
  // The session's path rates and the operator's slow-down and stop, with the speeds asked for.
  const MotionSettings& motion = session.settings().motion;
  {
    const ReplaySettings asked = settings;
    settings = session.control().replaySettings();
    settings.speed_override = asked.speed_override;
    settings.approach_velocity_scale = asked.approach_velocity_scale;
  }
  const double timeout_s = args.number("timeout-s").value_or(600.0);
  RobotState robot;
  if (!stepUntil(runner, 30.0, [&] { return session.link().robotState(robot); })) {
    if (interruptRequested()) {
      reportInterrupt("trajectory replay", true);
      return 0;
    }
    throw UsageError("--robot: no state from the robot within 30 s");
  }
  // The scan guards the approach too: nothing moves before it is in the collision world.
  if (!setup.scan_file.empty() && !stepUntil(runner, 60.0, [&] {
        const auto status = runner.scene().status();
        return status == CollisionScene::Status::InPlace ||
               status == CollisionScene::Status::Failed;
      }))
    throw UsageError("--scan: the collision world was not built within 60 s");
  if (const auto report = runner.scene().takeReport(); report && !report->ok)
    throw UsageError("--scan: " + report->error);

  const Result<RobotLink*> replay_link = session.control().beginReplay();
  if (!replay_link) throw UsageError("replay: " + replay_link.error().text());
  RobotLink* link = *replay_link;
  const auto start = Clock::now();
  TrajectoryReplay player(*link, trajectory, settings);
  if (!player.start(seconds(start))) throw UsageError("replay: " + player.message());
  double approach_s = 0, play_s = 0;
  bool interrupted = false;
  while (true) {
    runner.step();
    const ReplayState state = player.update(seconds(start));
    if (interruptRequested()) {
      interrupted = true;
      player.stop();  // the generator's shortest jerk-limited stop
      runner.stopSmoothly();
      break;
    }
    if (state == ReplayState::AwaitingConfirmation) {
      approach_s = seconds(start);
      if (!(args.flag("yes") || confirmOnTerminal())) {
        player.stop();
        session.control().endReplay();
        std::cerr << "handguide-cli trajectory replay: not confirmed; the robot stays at the first "
                     "waypoint\n";
        return 5;
      }
      player.confirmStart();
    }
    if (state == ReplayState::Finished || state == ReplayState::Fault) break;
    if (seconds(start) > timeout_s) {
      player.stop();
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  play_s = seconds(start) - approach_s;
  // Let the generator settle on the last waypoint (or the stop) before reporting.
  const bool at_rest = waitUntilAtRest(runner, 8.0);
  if (interrupted) reportInterrupt("trajectory replay", at_rest);
  session.control().endReplay();
  session.link().robotState(robot);
  const LinkStatistics stats = link->statistics();
  const bool finished = player.state() == ReplayState::Finished;
  nlohmann::json clearance = nullptr;
  if (const CollisionMonitor* collision = session.guard().collision()) {
    const CollisionStatistics c = collision->statistics();
    const ClearanceFeed& feed = *motion.clearance;
    const ClearanceVerdict blocked = feed.lastStop();
    clearance = {
        {"min_clearance_m",
         {{"scene", finiteOrNull(c.min_scene_m)}, {"self", finiteOrNull(c.min_self_m)}}},
        {"collision_stops", feed.stops()},
        {"blocked_by", feed.stops() > 0 ? nlohmann::json(describePair(
                                              collision->world(), blocked.object_a,
                                              blocked.object_b, std::max(blocked.distance_m, 0.0)))
                                        : nlohmann::json(nullptr)}};
  }
  nlohmann::json summary = {
      {"finished", finished},
      {"interrupted", interrupted ? nlohmann::json(interruptName()) : nlohmann::json(nullptr)},
      {"at_rest", at_rest},
      {"collision", clearance},
      {"state_message", player.message()},
      {"waypoints", trajectory.waypoints.size()},
      {"approach_s", approach_s},
      {"play_s", play_s},
      {"planned_s", trajectory.waypoints.empty()
                        ? 0.0
                        : trajectory.waypoints.back().t_s - trajectory.waypoints.front().t_s},
      {"final_joints", array(robot.position)},
      {"last_waypoint", array(trajectory.waypoints.back().q)},
      {"peak_joint_speed_rad_s", stats.peak_velocity_rad_s},
      {"peak_joint_acceleration_rad_s2", stats.peak_acceleration_rad_s2},
      {"peak_tcp_speed_mps", stats.peak_tcp_speed_mps},
      {"link",
       {{"cycles", stats.cycles},
        {"late_answers", stats.late_answers},
        {"link_losses", stats.link_losses},
        {"bad_packets", stats.bad_packets}}}};
  summary.update(peakFractions(stats, session.robot().kinematics(), motion));
  printJson(summary);
  runner.detach();
  if (interrupted) return 0;
  return finished ? 0 : 1;
}

const CommandRegistrar registrar(
    {{"trajectory replay", "play a trajectory on the simulated robot or over RSI",
      "usage: handguide-cli trajectory replay FILE [--robot sim|rsi:HOST:PORT] [--speed PERCENT]\n"
      "                                    [--yes] [--model M] [options]\n\n"
      "Moves slowly (a PTP, --approach-speed percent of the limits, default 20) to the first\n"
      "waypoint, asks before it goes on (--yes answers for you), then streams FILE's path\n"
      "itself, one setpoint per cycle, at --speed percent (default 100) of its time law. The\n"
      "link's generator checks every setpoint against the joint limits and the TCP cap\n"
      "(--tcp-cap m/s, default 0.25); if one breaks them (a file not retimed for these limits)\n"
      "the robot brakes and the replay stops with the reason. --scan S --world-base\n"
      "x,y,z,yaw_deg adds a scan to the collision world: the robot stops 0.02 m short of it\n"
      "(its own points are cut out where the robot reports it stands). SIGINT or SIGTERM\n"
      "brings the robot to a smooth stop; the command waits until it rests, says so and\n"
      "exits 0. --joints q1,..,qn starts the simulated robot there (default: zeros clamped\n"
      "into the limits). Prints a JSON summary; exit 5 when not confirmed.\n\nOptions:\n" +
          robotOptionsHelp(),
      replay, 50}});

}  // namespace
}  // namespace hg::cli
