#include "app/cli/serve_options.hpp"

#include <cmath>

#include "app/cli/guidance_options.hpp"
#include "app/cli/link_options.hpp"
#include "app/cli/robot_loading.hpp"
#include "core/cell/cell_file.hpp"
#include "core/common/error.hpp"
#include "core/common/install_paths.hpp"
#include "core/registration/robot_registration.hpp"

#ifndef HG_WEB_ROOT
#define HG_WEB_ROOT ""
#endif

namespace hg::cli {
namespace {

constexpr double kPi = 3.14159265358979323846;

RecorderSettings recorderSettings(const Arguments& args, const std::string& file) {
  RecorderSettings settings;
  settings.name = std::filesystem::path(file).stem().string();
  settings.autosave_file = file + ".autosave.jsonl";
  const std::string mode = args.value("record-mode").value_or("time");
  if (mode == "time")
    settings.mode = RecordingMode::Time;
  else if (mode == "joint")
    settings.mode = RecordingMode::JointDistance;
  else if (mode == "tcp")
    settings.mode = RecordingMode::TcpDistance;
  else
    throw UsageError("--record-mode must be time, joint or tcp, got '" + mode + "'");
  if (const auto step = args.number("record-step")) {
    if (settings.mode == RecordingMode::Time) settings.period_s = *step;
    if (settings.mode == RecordingMode::JointDistance) settings.joint_step_rad = *step;
    if (settings.mode == RecordingMode::TcpDistance) settings.tcp_step_m = *step;
  }
  if (const Result<void> problem = validateRecorderSettings(settings); !problem)
    throw UsageError("--record: " + problem.error().text());
  return settings;
}

/// The built web client: --web-root, else the build tree's bundle, else the installed one.
std::filesystem::path webRoot(const Arguments& args) {
  if (const auto root = args.value("web-root")) return *root;
  return server::findWebClient({installedDataPath("web"), std::filesystem::path(HG_WEB_ROOT),
                                std::filesystem::path(HG_INSTALLED_RESOURCE_DIR) / "web"});
}

/// `cell_token_file`: the token file of --cell, used when --token-file is not given.
HeadsetOptions headsetOptions(const Arguments& args, const std::filesystem::path& cell_token_file) {
  HeadsetOptions h;
  try {
    server::parseListenAddress(args.require("headset"), h.server.address, h.server.port);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (!args.has("token-file") && cell_token_file.empty())
    throw UsageError("--headset needs --token-file FILE (read, or created with a new token)");
  h.token_file =
      args.has("token-file") ? std::filesystem::path(args.require("token-file")) : cell_token_file;
  const std::string tls = args.value("tls").value_or("auto");
  if (tls == "auto")
    h.server.tls = server::TlsMode::Auto;
  else if (tls == "on")
    h.server.tls = server::TlsMode::On;
  else if (tls == "off")
    h.server.tls = server::TlsMode::Off;
  else
    throw UsageError("--tls must be auto, on or off, got '" + tls + "'");
  if (h.server.tls == server::TlsMode::Off && !h.server.address.isLoopback())
    throw UsageError("--tls off is allowed on a loopback address only: a LAN headset needs TLS");
  if (const auto dir = args.value("tls-dir")) h.server.tls_folder = *dir;
  h.server.web_root = webRoot(args);
  if (const auto rate = args.number("state-rate")) {
    if (!(*rate >= 30 && *rate <= 60)) throw UsageError("--state-rate must be 30..60 Hz");
    h.server.state_rate_hz = *rate;
  }
  return h;
}

/// --cell FILE: the model, package paths, robot link, placement and scan the cell holds
/// (setupFromCell, as the desktop app opens it); command-line options given beside it win
/// (--robot, --world-base, --scan; --package-path adds folders).
void applyCell(const Arguments& args, const Cell& cell, ServeOptions& o) {
  const std::string file = args.require("cell");
  o.cell_file = file;
  bool has_link = true;
  const SessionSetup from_cell = setupFromCell(cell, &has_link);
  SessionSetup& setup = o.setup;
  setup.session.model_file = from_cell.session.model_file;
  std::vector<std::filesystem::path> paths = from_cell.session.model.packages.package_paths;
  for (const auto& p : setup.session.model.packages.package_paths) paths.push_back(p);
  setup.session.model.packages.package_paths = paths;
  if (!args.has("robot")) {
    if (!has_link)
      throw UsageError("--cell " + file + " has no robot link: give --robot sim|rsi:HOST:PORT");
    setup.robot = from_cell.robot;
    setup.session.motion.cycle_s = from_cell.session.motion.cycle_s;
  }
  if (!setup.world_base) {
    setup.world_base = from_cell.world_base;
    setup.registration = from_cell.registration;
  }
  if (setup.scan_file.empty()) setup.scan_file = from_cell.scan_file;
}

}  // namespace

Eigen::Isometry3d worldBaseOption(const std::string& text, const std::string& option) {
  const Eigen::VectorXd v = parseNumberList(text, "--" + option);
  if (v.size() != 4) throw UsageError("--" + option + " must read x,y,z,yaw_deg");
  return seedPose(v.head<3>(), v[3] * kPi / 180.0);
}

/// `--ros` takes an optional MASTER_URI: alone (or before another option) it means the
/// environment's ROS_MASTER_URI, passed on as "".
std::vector<std::string> withRosDefault(const std::vector<std::string>& argv) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < argv.size(); ++i) {
    out.push_back(argv[i]);
    const bool has_value = i + 1 < argv.size() && argv[i + 1].rfind("--", 0) != 0 &&
                           argv[i + 1].find("://") != std::string::npos;
    if (argv[i] == "--ros" && !has_value) out.emplace_back();
  }
  return out;
}

ServeOptions parseServeOptions(const std::vector<std::string>& raw_argv) {
  const std::vector<std::string> argv = withRosDefault(raw_argv);
  auto allowed = robotOptions();
  allowed.merge(guidanceOptions());
  allowed.insert(
      {"record",   "record-mode",    "record-step",         "robot",      "joints",
       "track",    "headset",        "token-file",          "world-base", "tls",
       "tls-dir",  "web-root",       "state-rate",          "tcp-cap",    "cycle-ms",
       "wait-s",   "duration",       "hand-timeout",        "cell",       "ros",
       "rosbag",   "ros-controller", "ros-controller-type", "scan",       "robot-description",
       "collision"});
  const Arguments args(argv, allowed, {"latency-probe"});
  ServeOptions o;
  SessionSetup& setup = o.setup;
  SessionSettings& session = setup.session;
  session.model_file = modelFile(args);
  session.model = modelLoadSettings(args, /*load_meshes=*/true);
  session.base_link = args.value("base").value_or("");
  session.tip_link = args.value("tip").value_or("");
  session.guidance = guidanceSettings(args);
  session.motion.tcp_speed_cap_mps = args.number("tcp-cap").value_or(0.25);
  session.hand_timeout_s = args.number("hand-timeout").value_or(0.1);
  setup.robot = robotSpec(args.value("robot").value_or("sim"));
  if (setup.robot.kind != LinkSpec::Kind::Ros &&
      (args.has("ros-controller") || args.has("ros-controller-type")))
    throw UsageError("--ros-controller and --ros-controller-type go with --robot ros");
  if (const auto name = args.value("ros-controller")) setup.robot.ros_controller = *name;
  if (const auto type = args.value("ros-controller-type")) {
    if (*type == "trajectory")
      setup.robot.ros_controller_type = RosControllerType::Trajectory;
    else if (*type == "group")
      setup.robot.ros_controller_type = RosControllerType::Group;
    else
      throw UsageError("--ros-controller-type must be trajectory or group, got '" + *type + "'");
  }
  if (args.has("ros")) o.ros_master = args.value("ros");
  if (const auto file = args.value("rosbag")) {
    if (!o.ros_master) throw UsageError("--rosbag FILE goes with --ros [MASTER_URI]");
    o.rosbag_file = *file;
  }
  if (const auto param = args.value("robot-description")) {
    if (!args.positionals().empty())
      throw UsageError("give MODEL or --robot-description PARAM, not both");
    o.robot_description = *param;
  }
  o.joints = args.value("joints").value_or("");
  if (const auto file = args.value("track")) o.track = loadHandTrack(*file);
  if (const auto text = args.value("world-base"))
    setup.world_base = worldBaseOption(*text, "world-base");
  setup.scan_file = args.value("scan").value_or("");
  std::optional<Cell> cell;
  if (args.has("cell")) {
    if (!args.positionals().empty())
      throw UsageError("--cell names the model; drop MODEL '" + args.positionals()[0] + "'");
    cell = loadCell(args.require("cell"));  // LoadError names the file and the field
  }
  if (args.has("headset")) {
    o.headset = headsetOptions(args, cell ? cell->headset.token_file : std::filesystem::path());
    o.headset->probe_latency = args.flag("latency-probe");
  } else if (args.has("token-file"))
    throw UsageError("--token-file goes with --headset [ADDR:]PORT");
  if (cell) applyCell(args, *cell, o);
  if (const auto cycle_ms = args.number("cycle-ms")) {
    if (setup.robot.kind != LinkSpec::Kind::Rsi)
      throw UsageError("--cycle-ms goes with --robot rsi:HOST:PORT");
    if (*cycle_ms != 4.0 && *cycle_ms != 12.0)
      throw UsageError("--cycle-ms must be 4 (#IPO_FAST) or 12 (#IPO), not " +
                       *args.value("cycle-ms"));
    setup.robot.cycle_s = setup.session.motion.cycle_s = *cycle_ms * 1e-3;
  }
  o.duration_s = args.number("duration");
  if (o.duration_s && !(*o.duration_s >= 0)) throw UsageError("--duration must be ≥ 0");
  o.wait_s = args.number("wait-s").value_or(30.0);
  if (const auto file = args.value("record")) {
    o.record = recorderSettings(args, *file);
    o.record_file = *file;
  }
  if (const auto mode = args.value("collision")) {
    if (*mode != "on" && *mode != "off")
      throw UsageError("--collision must be on or off, got '" + *mode + "'");
    if (setup.scan_file.empty()) throw UsageError("--collision goes with --scan FILE");
    setup.collision = *mode == "on";
  }
  if (!setup.scan_file.empty() && !setup.world_base && !setup.registration && !o.headset &&
      !o.ros_master)
    throw UsageError(
        "--scan needs the robot's place in it: --world-base x,y,z,yaw_deg or a headset "
        "registration (--headset)");
  if (!o.joints.empty() && setup.robot.kind != LinkSpec::Kind::Simulated)
    throw UsageError("--joints sets the simulated robot's start only");
  if (const Result<void> problem = validateSetup(setup); !problem)
    throw UsageError(problem.error().text());
  return o;
}

void resolveAgainstModel(ServeOptions& options, const RobotModel& model,
                         const KinematicModel& kinematics) {
  options.track_frames.clear();
  for (const auto& f : options.track) {
    const int frame = f.link.empty() ? -1 : kinematics.frameIndex(f.link);
    if (!f.link.empty() && frame < 0)
      throw UsageError("--track: the model has no link '" + f.link + "'");
    options.track_frames.push_back(frame);
  }
  if (options.joints.empty()) return;
  const Eigen::VectorXd start = jointsValue(options.joints, "joints", model, kinematics);
  if (!kinematics.withinLimits(start)) throw UsageError("--joints lies outside the joint limits");
  options.setup.link.sim_start = start;
}

std::string serveHelp() {
  return "usage: handguide-cli serve [MODEL | --cell FILE] [--robot sim|rsi:HOST:PORT|ros] "
         "[--track FILE]\n"
         "                          [--headset [ADDR:]PORT --token-file FILE] [options]\n\n"
         "Runs the whole pipeline: hand input → guidance → motion generator (joint, velocity,\n"
         "acceleration, jerk limits and the TCP cap) → robot. --track replays FILE (base\n"
         "frame) in real time, starting once the robot link reports its first state, and\n"
         "exits when it is done and the robot has settled. --headset serves headsets\n"
         "(protocol v1, core/headset/PROTOCOL.md) until SIGINT/SIGTERM or --duration. A\n"
         "release, lost tracking (no frame for --hand-timeout while holding), a closed\n"
         "headset, a lost robot link or a headset's stop bring the robot to a smooth stop.\n"
         "Headset input moves a real robot only after an accepted registration or\n"
         "--world-base. Prints a JSON summary.\n\nOptions:\n"
         "  --robot SPEC         sim (default), rsi:HOST:PORT (our RSI server's address) or\n"
         "                       ros (a ros_control robot through ROS_MASTER_URI: commands on\n"
         "                       /NAME/command, measured joints from /joint_states by name)\n"
         "  --cycle-ms 4|12      the controller's RSI cycle with rsi: (default 4, #IPO_FAST)\n"
         "  --ros-controller NAME  the ros_control controller (position_trajectory_controller)\n"
         "  --ros-controller-type trajectory|group  a one-point JointTrajectory per cycle\n"
         "                       (default) or a Float64MultiArray\n"
         "  --ros [MASTER_URI]   make HandGuide a ROS node (/handguide/...: joint states, tf,\n"
         "                       scan, markers, status; hand and stop topics; README \"ROS\")\n"
         "  --rosbag FILE        record the node's topics to FILE (with --ros)\n"
         "  --robot-description PARAM  read MODEL (URDF text) from the ROS parameter PARAM,\n"
         "                       e.g. robot_description, at --ros's master or ROS_MASTER_URI\n"
         "  --cell FILE          a cell file (core/cell/FORMAT.md): its model, package paths,\n"
         "                       robot link, scan and registration (restored unverified: a\n"
         "                       real robot takes headset input once it is accepted again)\n"
         "                       or manual placement; --robot, --world-base and --scan given\n"
         "                       beside it win; --headset uses the cell's token file unless\n"
         "                       --token-file is given\n"
         "  --joints q1,..,qn    the simulated robot's start (default: zeros)\n"
         "  --tcp-cap M_S        TCP speed cap, m/s (default 0.25; 0: off)\n"
         "  --hand-timeout S     silence while holding that counts as lost tracking (0.1;\n"
         "                       at most 0.2 with rsi: or ros): a stop starts within it plus\n"
         "                       one tick\n"
         "  --wait-s S           how long to wait for the robot's first state (30)\n"
         "  --duration S         serve (or hold) for S seconds, then stop and exit\n"
         "  --headset [A:]PORT   serve headsets on ADDR (default 127.0.0.1) and PORT\n"
         "  --token-file FILE    the pairing token: read, or FILE is created (mode 0600)\n"
         "  --world-base x,y,z,yaw_deg  place the robot by hand in the headset's world\n"
         "                       (teleoperation mode: unlocks headset input without a\n"
         "                       registration)\n"
         "  --tls auto|on|off    TLS for the headset server (auto: on for non-loopback)\n"
         "  --tls-dir DIR        where the certificate is kept (default\n"
         "                       ~/.local/share/handguide/tls)\n"
         "  --web-root DIR       the web client to serve at / (default: the built one)\n"
         "  --state-rate HZ      state messages per second, 30..60 (default 50)\n"
         "  --latency-probe      report the headset latency: hand message → the link's\n"
         "                       mailbox (the headsets stamp t with this machine's steady\n"
         "                       clock: headset-sim --steady-stamps), and arrival → the\n"
         "                       first robot command it changed (the RSI answer), in µs\n"
         "                       and in cycles\n"
         "  --record FILE        record the taught trajectory (commanded and measured joints;\n"
         "                       autosaved to FILE.autosave.jsonl while running)\n"
         "  --record-mode M      time (default), joint or tcp\n"
         "  --record-step X      period s / joint step rad / TCP step m\n"
         "  --scan FILE          add FILE (a headset scan, world frame) to the collision world,\n"
         "                       placed by --world-base or an accepted registration: motion\n"
         "                       slows within 0.10 m and stops 0.02 m short of it (0.01 m\n"
         "                       between links); with --ros also on the node's scan topic\n"
         "  --collision on|off   collision scaling with --scan (default on)\n" +
         guidanceOptionsHelp() + robotOptionsHelp();
}

}  // namespace hg::cli
