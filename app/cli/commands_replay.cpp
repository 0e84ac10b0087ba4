// handguide-cli trajectory replay: play a trajectory on the simulated robot or over RSI, streamed
// setpoint by setpoint with the link's generator as the safety filter, after a slow approach to
// the first waypoint.
#include <chrono>
#include <iostream>
#include <thread>

#include "app/cli/command.hpp"
#include "app/cli/json_output.hpp"
#include "app/cli/link_options.hpp"
#include "app/cli/robot_loading.hpp"
#include "app/cli/serve_options.hpp"
#include "core/collision/collision_monitor.hpp"
#include "core/registration/scan_io.hpp"
#include "core/trajectory/replay.hpp"
#include "core/trajectory/retime.hpp"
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

int replay(const std::vector<std::string>& argv) {
  auto options = robotOptions();
  options.insert(
      {"model", "robot", "speed", "approach-speed", "tcp-cap", "timeout-s", "scan", "world-base"});
  const Arguments args(argv, options, {"yes"});
  const std::string file = args.positional(0, "FILE (the trajectory to replay)");
  ModelLoadSettings model_settings = modelLoadSettings(args, /*load_meshes=*/args.has("scan"));
  const RobotModel model =
      loadRobotModel(args.value("model").value_or(bundledKr5().string()), model_settings);
  const Chain chain =
      findChain(model, args.value("base").value_or(""), args.value("tip").value_or(""));
  const KinematicModel kinematics = KinematicModel::build(model, chain);
  const Trajectory trajectory = loadTrajectory(file);

  ReplaySettings settings;
  settings.speed_override = args.number("speed").value_or(100.0) / 100.0;
  settings.approach_velocity_scale = args.number("approach-speed").value_or(20.0) / 100.0;
  if (const std::string problem = validateReplaySettings(settings); !problem.empty())
    throw UsageError(problem);
  MotionSettings motion;
  motion.tcp_speed_cap_mps = args.number("tcp-cap").value_or(0.25);
  // Override changes and pauses brake along the path within the limits the retime left free.
  settings.path_rates = pathStreamRates(MotionLimits::fromModel(kinematics, motion),
                                        RetimeSettings{}.transition_margin);
  // --scan S --world-base …: the collision world; the link's generator stops short of it.
  std::unique_ptr<CollisionMonitor> collision;
  if (args.has("scan")) {
    const auto world_base = args.value("world-base");
    if (!world_base)
      throw UsageError("--scan needs --world-base x,y,z,yaw_deg (the robot's place in it)");
    const Eigen::Isometry3f T_base_world =
        worldBaseOption(*world_base, "world-base").inverse().cast<float>();
    const Scan scan = loadScan(*args.value("scan"));
    std::vector<Eigen::Vector3f> points = scan.isMesh() ? scan.mesh.vertices : scan.cloud.points;
    for (auto& p : points) p = T_base_world * p;
    auto world = std::make_unique<CollisionWorld>(model, kinematics);
    // The robot's own points: those around the first waypoint, where it stood for the scan.
    world->setScan(points, trajectory.empty() ? Eigen::VectorXd::Zero(kinematics.dof())
                                              : trajectory.waypoints.front().q);
    motion.clearance = std::make_shared<ClearanceFeed>();
    collision = std::make_unique<CollisionMonitor>(std::move(world), motion.clearance);
  } else if (args.has("world-base")) {
    throw UsageError("--world-base goes with --scan FILE");
  }
  const std::string robot_spec = args.value("robot").value_or("sim");
  JointVector sim_start;
  if (robot_spec == "sim" && !trajectory.waypoints.empty())
    sim_start = kinematics.clampToLimits(Eigen::VectorXd::Zero(kinematics.dof()));
  auto link = makeRobotLink(robot_spec, kinematics, motion, sim_start);
  std::string error;
  if (!link->connect(error)) throw UsageError("--robot: " + error);
  link->setTcpSpeedCap(motion.tcp_speed_cap_mps);
  if (collision) collision->start();
  const double timeout_s = args.number("timeout-s").value_or(600.0);
  const auto start = Clock::now();
  while (link->status().state != LinkState::Connected) {  // RSI: wait for the controller
    if (seconds(start) > 30.0) throw UsageError("--robot: no state from the robot within 30 s");
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }

  TrajectoryReplay player(*link, trajectory, settings);
  if (!player.start(seconds(start))) throw UsageError("replay: " + player.message());
  double approach_s = 0, play_s = 0;
  while (true) {
    const ReplayState state = player.update(seconds(start));
    if (state == ReplayState::AwaitingConfirmation) {
      approach_s = seconds(start);
      if (!(args.flag("yes") || confirmOnTerminal())) {
        player.stop();
        std::cerr << "handguide-cli trajectory replay: not confirmed; the robot stays at the first "
                     "waypoint\n";
        link->disconnect();
        return 5;
      }
      player.confirmStart();
    }
    if (state == ReplayState::Finished || state == ReplayState::Fault) break;
    if (seconds(start) > timeout_s) {
      player.stop();
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(4));
  }
  play_s = seconds(start) - approach_s;
  // Let the generator settle on the last waypoint before reporting.
  RobotState robot;
  for (int i = 0; i < 2000; ++i) {
    if (!link->status().moving && link->latestState(robot) &&
        (robot.position - robot.commanded).cwiseAbs().maxCoeff() < 1e-6)
      break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  link->latestState(robot);
  const LinkStatistics stats = link->statistics();
  const bool finished = player.state() == ReplayState::Finished;
  nlohmann::json clearance = nullptr;
  if (collision) {
    collision->stop();
    const CollisionStatistics c = collision->statistics();
    const ClearanceVerdict blocked = motion.clearance->lastStop();
    clearance = {{"min_clearance_m",
                  {{"scene", finiteOrNull(c.min_scene_m)}, {"self", finiteOrNull(c.min_self_m)}}},
                 {"collision_stops", motion.clearance->stops()},
                 {"blocked_by", motion.clearance->stops() > 0
                                    ? nlohmann::json(describePair(
                                          collision->world(), blocked.object_a, blocked.object_b,
                                          std::max(blocked.distance_m, 0.0)))
                                    : nlohmann::json(nullptr)}};
  }
  printJson({{"finished", finished},
             {"collision", clearance},
             {"state_message", player.message()},
             {"waypoints", trajectory.waypoints.size()},
             {"approach_s", approach_s},
             {"play_s", play_s},
             {"planned_s", trajectory.waypoints.empty() ? 0.0
                                                        : trajectory.waypoints.back().t_s -
                                                              trajectory.waypoints.front().t_s},
             {"final_joints", array(robot.position)},
             {"last_waypoint", array(trajectory.waypoints.back().q)},
             {"peak_joint_speed_rad_s", stats.peak_velocity_rad_s},
             {"peak_joint_acceleration_rad_s2", stats.peak_acceleration_rad_s2},
             {"peak_tcp_speed_mps", stats.peak_tcp_speed_mps},
             {"link",
              {{"cycles", stats.cycles},
               {"late_answers", stats.late_answers},
               {"link_losses", stats.link_losses},
               {"bad_packets", stats.bad_packets}}}});
  link->disconnect();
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
      "(its own points are those around the first waypoint). Prints a JSON summary; exit 5\n"
      "when not confirmed.\n\nOptions:\n" +
          robotOptionsHelp(),
      replay, 50}});

}  // namespace
}  // namespace hg::cli
