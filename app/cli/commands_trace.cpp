// handguide-cli trajectory check-trace: how closely a traced setpoint stream (rsi-sim --trace)
// reproduced a taught trajectory, and whether it kept the joint limits and the TCP cap.
#include <cmath>

#include "app/cli/command.hpp"
#include "app/cli/json_output.hpp"
#include "app/cli/robot_loading.hpp"
#include "core/common/error.hpp"
#include "core/trajectory/trace_check.hpp"
#include "core/trajectory/trajectory_io.hpp"

namespace hg::cli {
namespace {

constexpr double kDegPerRad = 180.0 / M_PI;

int checkTraceCommand(const std::vector<std::string>& argv) {
  auto options = robotOptions();
  options.insert({"model", "trace", "velocity-fraction", "tcp-cap"});
  const Arguments args(argv, options, {});
  const std::string file = args.positional(0, "FILE (the taught trajectory)");
  const std::string trace_file = args.require("trace");
  std::vector<std::string> model_argv;
  if (const auto model = args.value("model")) model_argv.push_back(*model);
  for (const std::string& name : robotOptions())
    for (const std::string& value : args.values(name)) {
      model_argv.push_back("--" + name);
      model_argv.push_back(value);
    }
  const LoadedRobot robot =
      loadRobot(Arguments(model_argv, robotOptions(), {}), /*load_meshes=*/false);
  const KinematicModel& kin = robot.kinematics;
  const Trajectory taught = loadTrajectory(file);
  const Trajectory traced = loadTrajectoryCsv(trace_file);
  if (traced.metadata.joint_names != kin.joint_names)
    throw LoadError(trace_file, 1, "header", "the columns must be t and the model's joints");
  if (traced.size() < 2) throw LoadError(trace_file, 0, "rows", "needs at least two samples");
  MotionSettings motion;
  if (const auto fraction = args.number("velocity-fraction")) motion.velocity_fraction = *fraction;
  const MotionLimits limits = MotionLimits::fromModel(kin, motion);
  const double cycle_s = traced.waypoints[1].t_s - traced.waypoints[0].t_s;
  std::vector<Eigen::VectorXd> trace;
  for (const Waypoint& w : traced.waypoints) trace.push_back(w.q);
  const TraceCheck check = checkTrace(taught, trace, cycle_s, limits, kin);
  const double cap = args.number("tcp-cap").value_or(0.25);
  printJson({{"waypoints", taught.size()},
             {"samples", trace.size()},
             {"cycle_s", cycle_s},
             {"worst_waypoint_distance_rad", check.worst_waypoint_distance_rad},
             {"worst_waypoint_distance_deg", check.worst_waypoint_distance_rad * kDegPerRad},
             {"worst_waypoint", check.worst_waypoint},
             {"end_error_rad", check.end_error_rad},
             {"end_error_deg", check.end_error_rad * kDegPerRad},
             {"velocity_ratio", check.velocity_ratio},
             {"acceleration_ratio", check.acceleration_ratio},
             {"jerk_ratio", check.jerk_ratio},
             {"peak_tcp_speed_mps", check.peak_tcp_speed_mps},
             {"tcp_speed_cap_mps", cap},
             {"within_position_limits", check.within_position_limits}});
  return 0;
}

const CommandRegistrar registrar(
    {{"trajectory check-trace",
      "worst distance of a traced setpoint stream to the taught waypoints, and its peaks",
      "usage: handguide-cli trajectory check-trace FILE --trace TRACE.csv [--model M]\n\n"
      "FILE is the taught trajectory, TRACE.csv one row t,<joints> per control cycle (e.g.\n"
      "rsi-sim --trace). Prints the worst distance (∞-norm, rad and deg) of any waypoint to the\n"
      "polyline of the traced setpoints, the end error, and the finite-difference peaks of the\n"
      "trace over the limits (velocity, acceleration, jerk ratios ≤ 1 are within) and its TCP\n"
      "speed.\n\nOptions:\n"
      "  --trace TRACE.csv    the traced setpoints\n"
      "  --tcp-cap M_S        the cap to report beside the peak (default 0.25)\n"
      "  --velocity-fraction F  limits as the links use them (default 0.5)\n" +
          robotOptionsHelp(),
      checkTraceCommand, 76}});

}  // namespace
}  // namespace hg::cli
