// handguide-cli trajectory info | retime | simplify | to-csv | from-csv | export-krl
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "app/cli/command.hpp"
#include "app/cli/json_output.hpp"
#include "app/cli/robot_loading.hpp"
#include "app/cli/serve_options.hpp"
#include "core/collision/trajectory_clearance.hpp"
#include "core/common/atomic_file.hpp"
#include "core/common/error.hpp"
#include "core/motion/motion_types.hpp"
#include "core/registration/scan_io.hpp"
#include "core/trajectory/interpolation.hpp"
#include "core/trajectory/krl_export.hpp"
#include "core/trajectory/retime.hpp"
#include "core/trajectory/simplify.hpp"
#include "core/trajectory/trajectory_check.hpp"
#include "core/trajectory/trajectory_io.hpp"

namespace hg::cli {
namespace {

namespace fs = std::filesystem;

/// The options every trajectory command takes: --model and the shared robot options.
std::set<std::string> trajectoryOptions(std::set<std::string> extra) {
  extra.insert("model");
  extra.merge(robotOptions());
  return extra;
}

const std::string& fileArgument(const Arguments& args) {
  if (args.positionals().size() > 1)
    throw UsageError("one FILE only (the model comes from --model), got '" + args.positionals()[1] +
                     "'");
  return args.positional(0, "FILE");
}

/// The robot from --model (default: the bundled KR 5) with the shared options.
LoadedRobot trajectoryRobot(const Arguments& args, bool load_meshes = false) {
  std::vector<std::string> argv;
  if (const auto model = args.value("model")) argv.push_back(*model);
  for (const std::string& name : robotOptions())
    for (const std::string& value : args.values(name)) {
      argv.push_back("--" + name);
      argv.push_back(value);
    }
  return loadRobot(Arguments(argv, robotOptions(), {}), load_meshes);
}

/// --scan S --world-base x,y,z,yaw_deg: the waypoints and segments within a stop distance.
nlohmann::json collisionJson(const Arguments& args, const LoadedRobot& robot,
                             const Trajectory& trajectory) {
  const std::string scan_file = *args.value("scan");
  const auto world_base = args.value("world-base");
  if (!world_base)
    throw UsageError("--scan needs --world-base x,y,z,yaw_deg (the robot's place in it)");
  const Eigen::Isometry3d T_base_world = worldBaseOption(*world_base, "world-base").inverse();
  const Scan scan = loadScan(scan_file);
  std::vector<Eigen::Vector3f> points = scan.isMesh() ? scan.mesh.vertices : scan.cloud.points;
  for (auto& p : points) p = (T_base_world * p.cast<double>()).cast<float>();
  CollisionWorld world(robot.model, robot.kinematics, CollisionWorldSettings{});
  // The robot's own points are those around its first waypoint (where it stood in the scan).
  const std::size_t own =
      world.setScan(points, trajectory.empty() ? Eigen::VectorXd::Zero(robot.kinematics.dof())
                                               : trajectory.waypoints.front().q);
  const TrajectoryClearance c = checkTrajectoryClearance(world, trajectory);
  auto hits = [](const std::vector<ClearanceHit>& list) {
    nlohmann::json out = nlohmann::json::array();
    for (const ClearanceHit& h : list)
      out.push_back({{"index", h.waypoint}, {"distance_m", h.distance_m}, {"message", h.message}});
    return out;
  };
  const ClearanceSettings& stops = world.settings().clearance;
  return {{"scan", scan_file},
          {"scan_points", world.scanPoints()},
          {"own_points_removed", own},
          {"stop_m", {{"scene", stops.scene_stop_m}, {"self", stops.self_stop_m}}},
          {"min_clearance_m",
           {{"scene", finiteOrNull(c.min_scene_m)}, {"self", finiteOrNull(c.min_self_m)}}},
          {"waypoints", hits(c.waypoints)},
          {"segments", hits(c.segments)}};
}

/// Throws LoadError naming the file when the trajectory's joints differ from the robot's.
void requireMatchingJoints(const Trajectory& trajectory, const KinematicModel& model,
                           const std::string& file) {
  if (const Result<void> mismatch = compareJoints(trajectory, model); !mismatch)
    throw LoadError(file, 0, "metadata.joint_names", mismatch.error().text());
}

/// The limits retime and the timing checks use: the online generator's defaults (those the
/// simulated link and replay use), optionally with another velocity fraction.
MotionLimits timingLimits(const Arguments& args, const KinematicModel& model) {
  MotionSettings settings;
  if (const auto fraction = args.number("velocity-fraction")) {
    if (!(*fraction > 0.0 && *fraction <= 1.0))
      throw UsageError("--velocity-fraction must be in (0, 1]");
    settings.velocity_fraction = *fraction;
  }
  return MotionLimits::fromModel(model, settings);
}

/// --tcp-cap M_S (default 0.25, the links' hand-guiding default; 0 switches it off).
double tcpCapOption(const Arguments& args) {
  const double cap = args.number("tcp-cap").value_or(0.25);
  if (!(cap >= 0.0) || !std::isfinite(cap)) throw UsageError("--tcp-cap must be ≥ 0 m/s");
  return cap;
}

/// The TCP speed profile: per segment the largest |J_v(q)·q̇| along the time law (32 samples
/// per segment), and whether the cap binds (some segment within 3 % of it).
nlohmann::json tcpSpeedJson(const Trajectory& trajectory, const KinematicModel& model,
                            double cap_mps) {
  nlohmann::json profile = nlohmann::json::array();
  double peak = 0.0;
  int peak_segment = -1, at_cap = 0;
  if (trajectory.size() >= 2) {
    const TrajectoryInterpolant interpolant(trajectory);
    KinematicData data(model);
    for (std::size_t k = 0; k + 1 < trajectory.size(); ++k) {
      const double t0 = trajectory.waypoints[k].t_s, t1 = trajectory.waypoints[k + 1].t_s;
      double segment_peak = 0.0;
      for (int i = 0; i <= 32; ++i) {
        const TrajectorySample sample = interpolant.at(t0 + (t1 - t0) * i / 32.0);
        forwardKinematics(model, data, sample.q);
        computeJacobian(model, data);
        segment_peak = std::max(segment_peak, (data.jacobian.topRows<3>() * sample.v).norm());
      }
      profile.push_back(segment_peak);
      if (segment_peak > peak) {
        peak = segment_peak;
        peak_segment = static_cast<int>(k);
      }
      if (cap_mps > 0.0 && segment_peak >= 0.97 * cap_mps) ++at_cap;
    }
  }
  return {{"cap_mps", cap_mps > 0.0 ? nlohmann::json(cap_mps) : nlohmann::json(nullptr)},
          {"peak_mps", peak},
          {"peak_segment", peak_segment},
          {"cap_binds", at_cap > 0},
          {"exceeds_cap", cap_mps > 0.0 && peak > cap_mps},
          {"segments_at_cap", at_cap},
          {"segment_peaks_mps", profile}};
}

std::string timingHelp() {
  return "  --velocity-fraction F share of the URDF joint speeds (default 0.5, the online\n"
         "                       generator's; accelerations 4/s and jerks 20/s of them)\n";
}

std::string modelHelp() {
  return "  --model M            robot model .urdf/.xacro (default: the bundled KR 5 arc)\n" +
         robotOptionsHelp();
}

nlohmann::json issuesJson(const CheckResult& checks, const KinematicModel& model) {
  nlohmann::json issues = nlohmann::json::array();
  for (const WaypointIssue& issue : checks.issues)
    issues.push_back({{"waypoint", issue.waypoint},
                      {"kind", issueKindName(issue.kind)},
                      {"joint", issue.joint >= 0 ? nlohmann::json(model.joint_names[issue.joint])
                                                 : nlohmann::json(nullptr)},
                      {"value", issue.value},
                      {"limit", issue.limit},
                      {"message", issue.message}});
  return {{"limit_violations",
           checks.count(IssueKind::BelowLowerLimit) + checks.count(IssueKind::AboveUpperLimit)},
          {"near_singular", checks.count(IssueKind::NearSingularity)},
          {"too_fast", checks.count(IssueKind::TooFast)},
          {"min_singular_value", finiteOrNull(checks.min_singular_value)},
          {"min_singular_waypoint", checks.min_singular_waypoint},
          {"issues", issues}};
}

// ---------------------------------------------------------------------------------------------

int info(const std::vector<std::string>& argv) {
  const Arguments args(argv,
                       trajectoryOptions({"singular-threshold", "velocity-fraction", "tcp-cap",
                                          "scan", "world-base"}),
                       {});
  const std::string file = fileArgument(args);
  if (args.has("world-base") && !args.has("scan"))
    throw UsageError("--world-base goes with --scan FILE");
  const LoadedRobot robot = trajectoryRobot(args, /*load_meshes=*/args.has("scan"));
  const auto& kin = robot.kinematics;
  const std::string text_head = [&] {
    std::ifstream in(file);
    std::string first;
    std::getline(in, first);
    return first;
  }();
  nlohmann::json journal = nullptr;
  Trajectory trajectory;
  if (text_head.find("handguide-trajectory-journal") != std::string::npos) {
    const JournalRecovery recovery = recoverJournal(file);
    trajectory = recovery.trajectory;
    journal = {{"complete", recovery.complete}, {"dropped_lines", recovery.dropped_lines}};
  } else {
    trajectory = loadTrajectory(file);
  }
  requireMatchingJoints(trajectory, kin, file);
  CheckSettings check_settings;
  if (const auto threshold = args.number("singular-threshold"))
    check_settings.singular_value_threshold = *threshold;
  const MotionLimits limits = timingLimits(args, kin);
  const CheckResult checks = checkTrajectory(trajectory, kin, check_settings, &limits);

  nlohmann::json ranges = nlohmann::json::array();
  bool has_measured = false;
  double tcp_length = 0.0;
  KinematicData data(kin);
  Eigen::Vector3d previous_tip = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const Waypoint& w = trajectory.waypoints[i];
    has_measured = has_measured || w.measured.size() != 0;
    const Eigen::Vector3d tip = tipPose(kin, data, w.q).translation();
    if (i > 0) tcp_length += (tip - previous_tip).norm();
    previous_tip = tip;
  }
  for (int j = 0; j < trajectory.dof(); ++j) {
    double lo = INFINITY, hi = -INFINITY;
    for (const Waypoint& w : trajectory.waypoints) {
      lo = std::min(lo, w.q[j]);
      hi = std::max(hi, w.q[j]);
    }
    ranges.push_back({{"joint", trajectory.metadata.joint_names[j]},
                      {"min", finiteOrNull(lo)},
                      {"max", finiteOrNull(hi)}});
  }
  const auto& m = trajectory.metadata;
  nlohmann::json out = {{"file", file},
                        {"name", m.name},
                        {"robot", m.robot},
                        {"created", m.created_utc},
                        {"source", m.source},
                        {"interpolation", interpolationName(trajectory.interpolation)},
                        {"joints", m.joint_names},
                        {"waypoints", trajectory.size()},
                        {"start_s", trajectory.empty() ? 0.0 : trajectory.waypoints[0].t_s},
                        {"duration_s", trajectory.duration()},
                        {"has_measured", has_measured},
                        {"tcp_path_length_m", tcp_length},
                        {"joint_ranges", ranges},
                        {"tcp_speed", tcpSpeedJson(trajectory, kin, tcpCapOption(args))},
                        {"checks", issuesJson(checks, kin)}};
  if (!journal.is_null()) out["journal"] = journal;
  if (args.has("scan")) out["collision"] = collisionJson(args, robot, trajectory);
  printJson(out);
  return 0;
}

int retime(const std::vector<std::string>& argv) {
  const Arguments args(argv, trajectoryOptions({"out", "speed", "velocity-fraction", "tcp-cap"}),
                       {"stop", "pchip"});
  const std::string file = fileArgument(args);
  const std::string out_file = args.require("out");
  const LoadedRobot robot = trajectoryRobot(args);
  const Trajectory trajectory = loadTrajectory(file);
  requireMatchingJoints(trajectory, robot.kinematics, file);
  RetimeSettings settings;
  settings.speed_percent = args.number("speed").value_or(100.0);
  if (args.flag("stop") && args.flag("pchip")) throw UsageError("--stop or --pchip, not both");
  settings.interpolation = args.flag("stop")    ? Interpolation::StopAtWaypoints
                           : args.flag("pchip") ? Interpolation::Pchip
                                                : Interpolation::Quintic;
  settings.tcp_speed_cap_mps = tcpCapOption(args);
  settings.tcp_model = &robot.kinematics;
  const MotionLimits limits = timingLimits(args, robot.kinematics);
  if (const Result<void> problem = validateRetime(trajectory, limits, settings); !problem)
    throw UsageError(problem.error().text());
  const RetimeResult result = retimeTrajectory(trajectory, limits, settings);
  if (result.status != RetimeStatus::Ok) throw LoadError(file, 0, "retime", result.message);
  saveTrajectory(applyTimes(trajectory, result.times, settings.interpolation), out_file);
  nlohmann::json limiting = {
      {"velocity", 0}, {"acceleration", 0}, {"jerk", 0}, {"min_duration", 0}, {"tcp_speed", 0}};
  double highest = 0.0;
  for (const SegmentLimit& limit : result.limits) {
    limiting[limitKindName(limit.kind)] = limiting[limitKindName(limit.kind)].get<int>() + 1;
    highest = std::max(highest, limit.ratio);
  }
  printJson({{"out", out_file},
             {"waypoints", trajectory.size()},
             {"duration_s_before", trajectory.duration()},
             {"duration_s", result.duration_s},
             {"speed_percent", settings.speed_percent},
             {"interpolation", interpolationName(settings.interpolation)},
             {"iterations", result.iterations},
             {"max_limit_ratio", highest},
             {"tcp_speed_cap_mps", settings.interpolation == Interpolation::Quintic
                                       ? nlohmann::json(settings.tcp_speed_cap_mps)
                                       : nlohmann::json(nullptr)},
             {"segments_limited_by", limiting}});
  return 0;
}

int simplify(const std::vector<std::string>& argv) {
  const Arguments args(argv, trajectoryOptions({"out", "tolerance", "space"}), {});
  const std::string file = fileArgument(args);
  const std::string out_file = args.require("out");
  SimplifySettings settings;
  const std::string space = args.value("space").value_or("joint");
  if (space == "joint")
    settings.space = SimplifySpace::Joint;
  else if (space == "tcp")
    settings.space = SimplifySpace::Tcp;
  else
    throw UsageError("--space must be joint or tcp, got '" + space + "'");
  const auto tolerance = args.number("tolerance");
  if (!tolerance) throw UsageError("missing required option --tolerance (rad, or m for tcp)");
  settings.tolerance = *tolerance;
  const LoadedRobot robot = trajectoryRobot(args);
  const Trajectory trajectory = loadTrajectory(file);
  requireMatchingJoints(trajectory, robot.kinematics, file);
  if (const Result<void> problem = validateSimplify(trajectory, settings, &robot.kinematics);
      !problem)
    throw UsageError(problem.error().text());
  const SimplifyResult result = simplifyTrajectory(trajectory, settings, &robot.kinematics);
  saveTrajectory(keepWaypoints(trajectory, result.kept), out_file);
  printJson({{"out", out_file},
             {"space", space},
             {"tolerance", settings.tolerance},
             {"unit", settings.space == SimplifySpace::Joint ? "rad" : "m"},
             {"waypoints_before", trajectory.size()},
             {"waypoints", result.kept.size()},
             {"max_deviation", result.max_deviation}});
  return 0;
}

int toCsv(const std::vector<std::string>& argv) {
  const Arguments args(argv, trajectoryOptions({"out", "sample"}), {});
  const std::string file = fileArgument(args);
  const std::string out_file = args.require("out");
  const Trajectory trajectory = loadTrajectory(file);
  if (args.has("model")) {
    const LoadedRobot robot = trajectoryRobot(args);
    requireMatchingJoints(trajectory, robot.kinematics, file);
  }
  std::size_t rows = trajectory.size();
  if (const auto dt = args.number("sample")) {
    if (!(*dt > 0.0)) throw UsageError("--sample must be a positive step in seconds");
    const std::vector<Waypoint> samples = sampleUniformly(trajectory, *dt);
    rows = samples.size();
    writeFileAtomically(out_file, samplesToCsv(trajectory.metadata.joint_names, samples));
  } else {
    writeFileAtomically(out_file, trajectoryToCsv(trajectory));
  }
  nlohmann::json columns = {"t"};
  for (const auto& name : trajectory.metadata.joint_names) columns.push_back(name);
  printJson({{"out", out_file},
             {"rows", rows},
             {"columns", columns},
             {"sample_s", args.has("sample") ? nlohmann::json(*args.number("sample"))
                                             : nlohmann::json(nullptr)}});
  return 0;
}

int fromCsv(const std::vector<std::string>& argv) {
  const Arguments args(argv, trajectoryOptions({"out", "name"}), {});
  const std::string file = fileArgument(args);
  const std::string out_file = args.require("out");
  const LoadedRobot robot = trajectoryRobot(args);
  const auto& kin = robot.kinematics;
  Trajectory trajectory = loadTrajectoryCsv(file);
  // Accept the model's joints in any column order; store them in chain order.
  const auto& names = trajectory.metadata.joint_names;
  std::vector<int> column_of(kin.dof(), -1);
  for (std::size_t c = 0; c < names.size(); ++c) {
    const auto it = std::find(kin.joint_names.begin(), kin.joint_names.end(), names[c]);
    if (it == kin.joint_names.end())
      throw LoadError(file, 1, "column " + std::to_string(c + 2),
                      "robot '" + kin.robot_name + "' has no joint '" + names[c] + "'");
    column_of[it - kin.joint_names.begin()] = static_cast<int>(c);
  }
  for (int j = 0; j < kin.dof(); ++j)
    if (column_of[j] < 0)
      throw LoadError(file, 1, "header", "has no column for joint '" + kin.joint_names[j] + "'");
  for (Waypoint& w : trajectory.waypoints) {
    Eigen::VectorXd q(kin.dof());
    for (int j = 0; j < kin.dof(); ++j) q[j] = w.q[column_of[j]];
    w.q = q;
  }
  trajectory.metadata.joint_names = kin.joint_names;
  trajectory.metadata.robot = kin.robot_name;
  trajectory.metadata.name = args.value("name").value_or(fs::path(file).stem().string());
  trajectory.metadata.created_utc = utcTimestamp();
  trajectory.metadata.source = "csv " + fs::path(file).filename().string();
  const CheckResult checks = checkTrajectory(trajectory, kin);
  saveTrajectory(trajectory, out_file);
  printJson({{"out", out_file},
             {"waypoints", trajectory.size()},
             {"duration_s", trajectory.duration()},
             {"joints", trajectory.metadata.joint_names},
             {"checks", issuesJson(checks, kin)}});
  return 0;
}

int exportKrlCommand(const std::vector<std::string>& argv) {
  const Arguments args(
      argv,
      trajectoryOptions({"out", "name", "velocity", "acceleration", "approach-velocity",
                         "approximation", "max-points", "axis-sign", "axis-offset-deg"}),
      {"lf"});
  const std::string file = fileArgument(args);
  const std::string out_dir = args.require("out");
  const LoadedRobot robot = trajectoryRobot(args);
  const auto& kin = robot.kinematics;
  const Trajectory trajectory = loadTrajectory(file);
  requireMatchingJoints(trajectory, kin, file);

  KrlSettings settings;
  settings.program_name = args.value("name").value_or(
      trajectory.metadata.name.empty() ? fs::path(file).stem().string() : trajectory.metadata.name);
  settings.velocity_percent = args.number("velocity").value_or(settings.velocity_percent);
  settings.acceleration_percent =
      args.number("acceleration").value_or(settings.acceleration_percent);
  settings.approach_velocity_percent =
      args.number("approach-velocity").value_or(settings.approach_velocity_percent);
  settings.approximation_percent =
      args.number("approximation").value_or(settings.approximation_percent);
  if (const auto n = args.number("max-points")) {
    if (*n != std::floor(*n) || *n < 1 || *n > 1e7)
      throw UsageError("--max-points must be a whole number ≥ 1");
    settings.max_points_per_module = static_cast<int>(*n);
  }
  if (const auto signs = args.numbers("axis-sign", 6))
    for (int a = 0; a < 6; ++a) settings.axes.sign[a] = (*signs)[a];
  if (const auto offsets = args.numbers("axis-offset-deg", 6))
    for (int a = 0; a < 6; ++a) settings.axes.offset_deg[a] = (*offsets)[a];
  settings.crlf = !args.flag("lf");
  // A retimed trajectory (quintic or stop_at_waypoints) exports its own velocities per segment,
  // relative to the URDF axis speeds the controller's machine data hold; --velocity overrides.
  const bool retimed_velocities =
      !args.has("velocity") && trajectory.interpolation != Interpolation::Pchip;
  if (retimed_velocities) {
    MotionSettings full_speed;
    full_speed.velocity_fraction = 1.0;
    settings.segment_velocity_percent = retimedVelocityPercents(
        trajectory, Eigen::VectorXd(MotionLimits::fromModel(kin, full_speed).max_velocity));
  }
  if (const Result<void> problem = validateKrlExport(trajectory, settings); !problem)
    throw UsageError(problem.error().text());

  // Refuse points the robot cannot reach; warn about singularities.
  const CheckResult checks = checkTrajectory(trajectory, kin);
  nlohmann::json warnings = nlohmann::json::array();
  for (const WaypointIssue& issue : checks.issues) {
    if (issue.kind == IssueKind::BelowLowerLimit || issue.kind == IssueKind::AboveUpperLimit)
      throw LoadError(file, 0, "waypoints[" + std::to_string(issue.waypoint) + "].q",
                      issue.message + " (not exported)");
    if (issue.kind == IssueKind::NearSingularity) warnings.push_back(issue.message);
  }
  const KrlProgram program = exportKrl(trajectory, settings);
  if (const auto problems = checkKrlProgram(program.files); !problems.empty())
    throw LoadError(program.files.front().name, 0, "KRL self-check", problems.front());
  writeKrl(program, out_dir);
  nlohmann::json files = nlohmann::json::array();
  for (const KrlFile& f : program.files) files.push_back((fs::path(out_dir) / f.name).string());
  printJson(
      {{"program", program.program_name},
       {"files", files},
       {"points", program.points},
       {"dropped_points", program.dropped_points},
       {"modules", program.modules},
       {"velocity_percent", retimed_velocities ? nlohmann::json(settings.segment_velocity_percent)
                                               : nlohmann::json(settings.velocity_percent)},
       {"velocity_source", retimed_velocities ? "retimed" : "uniform"},
       {"approximation_percent", settings.approximation_percent},
       {"notes", program.notes},
       {"warnings", warnings}});
  return 0;
}

std::vector<Command> trajectoryCommands() {
  const std::string file_help =
      "FILE is a trajectory .json (or a recorder journal, recovered). Joint values in radians,\n"
      "times in seconds. The trajectory's joints must match the model's.\n\n";
  return {
      {"trajectory info", "summary and checks of a trajectory (limits, singularities, timing)",
       "usage: handguide-cli trajectory info FILE [--model M] [options]\n\n" + file_help +
           "Prints {name, robot, joints, waypoints, duration_s, joint_ranges, tcp_speed:{cap_mps,\n"
           "peak_mps, cap_binds, segment_peaks_mps}, checks:{issues by waypoint}}.\n\nOptions:\n"
           "  --tcp-cap M_S        the TCP speed cap the profile is compared with (default 0.25)\n"
           "  --singular-threshold S  smallest Jacobian singular value that is still fine\n"
           "                       (default 0.02)\n"
           "  --scan S --world-base x,y,z,yaw_deg  also list in collision:{waypoints, segments}\n"
           "                       those within the stop distance of the scan S (0.02 m) or\n"
           "                       between two links (0.01 m), and the smallest clearances\n" +
           timingHelp() + modelHelp(),
       info, 70},
      {"trajectory retime", "new waypoint times within the joint limits, with a speed override",
       "usage: handguide-cli trajectory retime FILE --out O [--speed PERCENT] [--tcp-cap M_S]\n"
       "                                   [--stop | --pchip]\n\n" +
           file_help +
           "Keeps the waypoints and assigns them the shortest times the limits allow, then\n"
           "stretches them by 100/PERCENT. Default: the quintic law, which passes the waypoints\n"
           "within the joint velocity, acceleration and jerk limits and the TCP speed cap along\n"
           "the path, so replay follows it exactly (20 % of acceleration and jerk stay free for\n"
           "speed changes and pauses along the path).\n\nOptions:\n"
           "  --out O              output trajectory .json\n"
           "  --speed PERCENT      speed override in (0, 100] (default 100)\n"
           "  --tcp-cap M_S        TCP speed cap along the path (default 0.25, as the links; 0: "
           "off)\n"
           "  --stop               stop at every waypoint (stop_at_waypoints interpolation)\n"
           "  --pchip              the older pchip law (no jerk limit; cannot be replayed)\n" +
           timingHelp() + modelHelp(),
       retime, 71},
      {"trajectory simplify", "drop waypoints within a tolerance (Ramer-Douglas-Peucker)",
       "usage: handguide-cli trajectory simplify FILE --out O --tolerance X [--space "
       "joint|tcp]\n\n" +
           file_help +
           "Options:\n"
           "  --out O              output trajectory .json\n"
           "  --tolerance X        rad (joint space, Euclidean) or m (tcp)\n"
           "  --space joint|tcp    where the deviation is measured (default joint)\n" +
           modelHelp(),
       simplify, 72},
      {"trajectory to-csv", "write t,<joints> CSV (per waypoint, or sampled with --sample)",
       "usage: handguide-cli trajectory to-csv FILE --out O [--sample DT]\n\n" + file_help +
           "Writes the header t,<joint names...> and one row per waypoint, or with --sample a\n"
           "row every DT seconds of the interpolated motion (and one at the end).\n\nOptions:\n"
           "  --out O              output .csv\n"
           "  --sample DT          dense sampling step, s\n" +
           modelHelp(),
       toCsv, 73},
      {"trajectory from-csv", "read t,<joints> CSV into a trajectory .json",
       "usage: handguide-cli trajectory from-csv FILE.csv --out O [--model M] [--name NAME]\n\n"
       "FILE.csv has the header t,<joint names...> (the model's joints, any order), seconds and\n"
       "radians, strictly increasing times.\n\nOptions:\n"
       "  --out O              output trajectory .json\n"
       "  --name NAME          the trajectory's name (default: the file name)\n" +
           modelHelp(),
       fromCsv, 74},
      {"trajectory export-krl", "KUKA KRL program (.src/.dat, KR C4) of PTP motions",
       "usage: handguide-cli trajectory export-krl FILE --out DIR [options]\n\n" + file_help +
           "Writes NAME.src/NAME.dat (and NAME_P1... parts for long programs) into DIR: the INI\n"
           "fold, a slow exact PTP to the first point, then PTP ... C_PTP through the rest.\n"
           "Waypoints outside the joint limits are refused.\n\nOptions:\n"
           "  --out DIR            output folder\n"
           "  --name NAME          program name (default: the trajectory's name; sanitised\n"
           "                       to a KRL identifier, the notes say how)\n"
           "  --velocity PERCENT   $VEL_AXIS along the path (default: a retimed trajectory's own\n"
           "                       speed per segment, relative to the URDF axis speeds; 20 for\n"
           "                       pchip)\n"
           "  --acceleration PERCENT  $ACC_AXIS (default 50)\n"
           "  --approach-velocity PERCENT  the first PTP (default 10)\n"
           "  --approximation PERCENT  $APO.CPTP for C_PTP, 0 = exact stops (default 50)\n"
           "  --max-points N       points per module before splitting (default 500)\n"
           "  --axis-sign s1,..,s6 controller axis = sign * degrees(joint) + offset\n"
           "  --axis-offset-deg o1,..,o6   (defaults: identity, as for the bundled KR 5)\n"
           "  --lf                 LF line ends instead of CRLF\n" +
           modelHelp(),
       exportKrlCommand, 75}};
}

const CommandRegistrar registrar(trajectoryCommands());

}  // namespace
}  // namespace hg::cli
