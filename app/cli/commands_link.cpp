// handguide-cli rsi-sim / rsi-link: the KUKA RSI controller simulator and the RSI server, thin
// wrappers over core/link (rsi_controller_sim.hpp, rsi_link.hpp).
#include <chrono>
#include <cmath>
#include <iostream>
#include <thread>

#include "app/cli/command.hpp"
#include "app/cli/json_output.hpp"
#include "app/cli/link_options.hpp"
#include "app/cli/robot_loading.hpp"
#include "app/cli/robot_run.hpp"
#include "core/common/atomic_file.hpp"
#include "core/kinematics/home_pose.hpp"
#include "core/link/realtime.hpp"
#include "core/link/rsi_controller_sim.hpp"
#include "core/link/rsi_link.hpp"
#include "core/model/model_loader.hpp"
#include "core/session/session_runner.hpp"
#include "core/trajectory/trajectory_io.hpp"

namespace hg::cli {
namespace {

constexpr double kDegPerRad = 180.0 / M_PI;

double cycleOption(const Arguments& args) {
  const double cycle_ms = args.number("cycle-ms").value_or(4.0);
  if (cycle_ms != 4.0 && cycle_ms != 12.0)
    throw UsageError("--cycle-ms must be 4 (#IPO_FAST) or 12 (#IPO), not " +
                     *args.value("cycle-ms"));
  return cycle_ms * 1e-3;
}

double probabilityOption(const Arguments& args, const std::string& name) {
  const double p = args.number(name).value_or(0.0);
  if (!(p >= 0.0 && p <= 1.0)) throw UsageError("--" + name + " must be a probability in [0, 1]");
  return p;
}

std::uint64_t countOption(const Arguments& args, const std::string& name, double fallback) {
  const double value = args.number(name).value_or(fallback);
  if (!(value >= 0.0) || value != std::floor(value) || value > 1e15)
    throw UsageError("--" + name + " must be a whole number ≥ 0");
  return static_cast<std::uint64_t>(value);
}

nlohmann::json axesJson(const rsi::Axes& axes, double scale = 1.0) {
  nlohmann::json out = nlohmann::json::array();
  for (const double value : axes) out.push_back(finiteOrNull(value * scale));
  return out;
}

int rsiSim(const std::vector<std::string>& argv) {
  auto options = robotOptions();
  options.insert({"connect", "cycle-ms", "timeout", "duration", "drop", "delay-ms", "delay-every",
                  "duplicate", "garbage", "stall-ms", "stall-every", "start-joints", "seed",
                  "sen-type", "max-correction-deg", "trace"});
  options.insert({"config", "malformed-every", "switch-port-after", "late-answer-every"});
  const Arguments args(argv, options, {"no-aipos"});
  RsiControllerSimSettings settings;
  // --config: the controller that ETHERNET configuration describes (its elements both ways,
  // its SENTYPE, and by default its IP_NUMBER:PORT).
  std::optional<RsiEthernetConfig> config;
  if (const auto file = args.value("config")) {
    config = loadRsiEthernetConfig(*file);
    if (config->only_send)
      throw UsageError("--config " + *file +
                       ": ONLYSEND is TRUE; a controller that takes no answers is not simulated");
    settings.send_layout = sentElements(*config);
    settings.receive_layout = receivedElements(*config);
    settings.sen_type = config->sen_type;
  }
  if (!config && !args.has("connect")) throw UsageError("missing required option --connect");
  const HostPort target = args.has("connect") ? hostPort(args.require("connect"), "connect")
                                              : HostPort{config->ip_number, config->port};
  if (target.port == 0) throw UsageError("--connect needs a port other than 0");
  settings.host = target.host;
  settings.port = target.port;
  settings.cycle_s = cycleOption(args);
  settings.timeout = countOption(args, "timeout", 100);
  settings.duration_s = args.number("duration").value_or(10.0);
  if (!std::isfinite(settings.duration_s) || settings.duration_s < 0)
    throw UsageError("--duration must be ≥ 0 seconds (0: until RSI stops)");
  settings.drop_probability = probabilityOption(args, "drop");
  settings.duplicate_probability = probabilityOption(args, "duplicate");
  settings.garbage_probability = probabilityOption(args, "garbage");
  settings.delay_s = args.number("delay-ms").value_or(0.0) * 1e-3;
  settings.delay_every = countOption(args, "delay-every", settings.delay_s > 0 ? 1 : 0);
  settings.stall_s = args.number("stall-ms").value_or(0.0) * 1e-3;
  settings.stall_every = countOption(args, "stall-every", 0);
  settings.seed = static_cast<std::uint32_t>(countOption(args, "seed", 1));
  if (const auto type = args.value("sen-type")) settings.sen_type = *type;
  if (const auto bound = args.number("max-correction-deg"))
    settings.max_correction_deg.fill(*bound);
  if (const auto start = args.numbers("start-joints", rsi::kAxisCount)) {
    for (int i = 0; i < rsi::kAxisCount; ++i) settings.start_axes_rad[i] = (*start)[i];
  } else {  // the bundled KR 5's home, from its SRDF
    ModelLoadSettings load;
    load.load_meshes = false;
    const RobotModel kr5 = loadRobotModel(bundledKr5(), load);
    const KinematicModel kinematics = KinematicModel::build(kr5, findChain(kr5, "", ""));
    const Eigen::VectorXd home = homePose(kr5, kinematics).q;
    for (int i = 0; i < rsi::kAxisCount && i < home.size(); ++i)
      settings.start_axes_rad[i] = home[i];
  }
  settings.send_actual = !args.flag("no-aipos");
  settings.malformed_every = countOption(args, "malformed-every", 0);
  settings.switch_port_after = countOption(args, "switch-port-after", 0);
  settings.late_answer_every = countOption(args, "late-answer-every", 0);
  if (const Result<void> problem = validateRsiControllerSimSettings(settings); !problem)
    throw UsageError(problem.error().text());

  const LoadedRobot robot = loadRobot(args, /*load_meshes=*/false);
  const auto trace_file = args.value("trace");
  if (trace_file) {  // every cycle's setpoints; 10 min when the run has no fixed duration
    const double traced_s = settings.duration_s > 0.0 ? settings.duration_s : 600.0;
    settings.trace_capacity = static_cast<std::size_t>(traced_s / settings.cycle_s) + 2;
  }
  // This thread plays the controller's clock (a KR C4 keeps it on its own machine).
  requestRealtime("rsi-sim", nullptr, kCycleThreadPriority, "the controller's cycle thread");
  const Result<RsiControllerSimResult> ran = runRsiControllerSim(settings, &robot.kinematics);
  if (!ran) throw std::runtime_error(ran.error().text());
  const RsiControllerSimResult& result = *ran;
  if (trace_file) {
    std::vector<Waypoint> samples;
    samples.reserve(result.trace_deg.size());
    for (std::size_t k = 0; k < result.trace_deg.size(); ++k) {
      Eigen::VectorXd q(rsi::kAxisCount);
      for (int i = 0; i < rsi::kAxisCount; ++i) q[i] = result.trace_deg[k][i] / kDegPerRad;
      samples.push_back({static_cast<double>(k) * settings.cycle_s, q, {}});
    }
    writeFileAtomically(*trace_file, samplesToCsv(robot.kinematics.joint_names, samples));
  }
  printJson({{"cycles", result.cycles},
             {"traced_cycles", result.trace_deg.size()},
             {"answers", result.answers},
             {"late_answers", result.late_answers},
             {"bad_answers", result.bad_answers},
             {"stale_answers", result.stale_answers},
             {"late_sends", result.late_sends},
             {"stalled_cycles", result.stalled_cycles},
             {"injected",
              {{"dropped", result.dropped},
               {"delayed", result.delayed},
               {"duplicated", result.duplicated},
               {"garbage", result.garbage},
               {"malformed", result.malformed},
               {"deemed_late", result.deemed_late},
               {"switched_port", result.switched_port}}},
             {"clamped_corrections", result.clamped_corrections},
             {"stopped_on_timeout", result.stopped_on_timeout},
             {"elapsed_s", result.elapsed_s},
             {"start_axes_deg", axesJson(result.start_axes_deg)},
             {"final_axes_deg", axesJson(result.final_axes_deg)},
             {"final_axes_rad", axesJson(result.final_axes_deg, 1.0 / kDegPerRad)},
             {"final_correction_deg", axesJson(result.final_correction_deg)},
             {"max_axis_speed_deg_s", axesJson(result.max_axis_speed_deg_s)},
             {"round_trip_us",
              {{"p50", result.round_trip_p50_us},
               {"p99", result.round_trip_p99_us},
               {"p999", result.round_trip_p999_us},
               {"max", result.round_trip_max_us}}}});
  return result.stopped_on_timeout ? 3 : 0;
}

int rsiLink(const std::vector<std::string>& argv) {
  auto options = robotOptions();
  options.insert({"bind", "cycle-ms", "duration", "target", "sen-type", "velocity-scale", "tcp-cap",
                  "max-correction-deg"});
  const Arguments args(argv, options, {});
  SessionSetup setup;
  setup.session.model_file = modelFile(args);
  setup.session.model = modelLoadSettings(args, /*load_meshes=*/false);
  setup.session.base_link = args.value("base").value_or("");
  setup.session.tip_link = args.value("tip").value_or("");
  setup.session.motion.cycle_s = cycleOption(args);
  if (const auto cap = args.number("tcp-cap")) setup.session.motion.tcp_speed_cap_mps = *cap;
  const HostPort bind = hostPort(args.value("bind").value_or("0.0.0.0:49152"), "bind");
  setup.robot.kind = LinkSpec::Kind::Rsi;
  setup.robot.host = bind.host;
  setup.robot.port = bind.port;
  if (const auto type = args.value("sen-type")) setup.robot.sen_type = *type;
  if (const auto bound = args.number("max-correction-deg")) setup.robot.max_correction_deg = *bound;
  Session session(setup.session);
  if (const Result<void> problem = validateRsiLinkSettings(
          rsiLinkSettings(setup.robot, session.settings().motion), session.robot().kinematics());
      !problem)
    throw UsageError(problem.error().text());
  const double duration_s = args.number("duration").value_or(10.0);
  if (!(duration_s > 0.0) || !std::isfinite(duration_s))
    throw UsageError("--duration must be a positive number of seconds");
  std::optional<Eigen::VectorXd> target;
  if (args.has("target")) {
    target = jointsOption(args, "target", session.robot().model(), session.robot().kinematics());
    if (!session.robot().kinematics().withinLimits(*target))
      throw UsageError("--target lies outside the joint limits");
  }
  if (const auto scale = args.number("velocity-scale")) session.link().setVelocityScale(*scale);

  SessionRunner runner(session);
  installInterruptHandlers();
  if (const Result<void> started = runner.start(setup); !started)
    throw std::runtime_error(started.error().text());
  requestRealtime("rsi-link", session.link().get());
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(duration_s);
  // --target goes once, after the robot first reported its joints. A controller that restarts
  // holds the robot at its new start pose: nothing is sent again behind the operator's back.
  bool target_sent = false;
  std::string refusal;
  while (std::chrono::steady_clock::now() < end && !interruptRequested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    runner.step();
    RobotState state;
    if (target && !target_sent && session.link().robotState(state)) {
      const Result<void> sent = session.commandJoints(JointVector(*target));
      target_sent = sent.has_value();
      if (!sent) refusal = sent.error().text();
    }
  }
  if (interruptRequested()) {
    runner.stopSmoothly();
    reportInterrupt("rsi-link", waitUntilAtRest(runner, 10.0));
  }
  const RsiLink& link = dynamic_cast<const RsiLink&>(*session.link().get());
  const LinkStatus status = link.status();
  const RsiStatistics stats = link.rsiStatistics();
  RobotState state;
  const bool has_state = link.latestState(state);
  rsi::Axes start{};
  const bool has_start = link.startPose(start);
  nlohmann::json summary = {
      {"state", linkStateName(status.state)},
      {"message", status.message},
      {"port", bind.port},
      {"target_sent", target ? nlohmann::json(target_sent) : nlohmann::json(nullptr)},
      {"cycles", stats.link.cycles},
      {"late_answers", stats.link.late_answers},
      {"bad_packets", stats.link.bad_packets},
      {"duplicate_packets", stats.duplicate_packets},
      {"link_losses", stats.link.link_losses},
      {"sessions", stats.sessions},
      {"controller_delay", stats.link.controller_delay},
      {"clamped_corrections", stats.clamped_corrections},
      {"clamped_targets", stats.clamped_targets},
      {"peak_joint_speed_rad_s", stats.link.peak_velocity_rad_s},
      {"peak_joint_acceleration_rad_s2", stats.link.peak_acceleration_rad_s2},
      {"peak_tcp_speed_mps", stats.link.peak_tcp_speed_mps},
      {"latency_us",
       {{"p50", stats.link.latency_p50_us},
        {"p99", stats.link.latency_p99_us},
        {"p999", stats.link.latency_p999_us},
        {"max", stats.link.latency_max_us}}},
      {"start_pose_deg", has_start ? axesJson(start) : nlohmann::json(nullptr)},
      {"measured_rad",
       has_state ? array(Eigen::VectorXd(state.position)) : nlohmann::json(nullptr)},
      {"commanded_rad",
       has_state ? array(Eigen::VectorXd(state.commanded)) : nlohmann::json(nullptr)}};
  summary.update(
      peakFractions(stats.link, session.robot().kinematics(), session.settings().motion));
  runner.detach();
  printJson(summary);
  if (target && !target_sent && !refusal.empty())
    std::cerr << "handguide-cli rsi-link: --target was refused: " << refusal << "\n";
  return 0;
}

std::vector<Command> linkCommands() {
  return {
      {"rsi-sim", "play a KUKA controller talking RSI to a server (JSON summary at the end)",
       "usage: handguide-cli rsi-sim [MODEL] --connect HOST:PORT | --config FILE [options]\n\n"
       "Sends a <Rob> packet (AIPos, ASPos, RIst, RSol, Delay, IPOC) every cycle to the RSI\n"
       "server at HOST:PORT, applies the AK corrections of timely answers to its axes (absolute\n"
       "mode: relative to the start pose) and stops RSI, like the controller, once more than\n"
       "--timeout answers missed their cycle. Prints one JSON summary; exit status 3 when RSI\n"
       "stopped on the timeout. MODEL (default: the bundled KR 5) gives RIst/RSol by FK.\n\n"
       "Options:\n"
       "  --connect HOST:PORT   the RSI server (default with --config: IP_NUMBER:PORT)\n"
       "  --config FILE         play the controller this ETHERNET configuration describes:\n"
       "                        send exactly its SEND elements, take only answers with its\n"
       "                        SENTYPE and RECEIVE elements\n"
       "  --cycle-ms 4|12       controller cycle (default 4)\n"
       "  --timeout N           late answers tolerated (default 100)\n"
       "  --duration S          seconds to run (default 10; 0: until RSI stops)\n"
       "  --trace FILE          write every cycle's setpoints (ASPos) as CSV t,<joints> (rad)\n"
       "  --start-joints q1,..,q6  start axes in rad (default: the bundled KR 5's home)\n"
       "  --max-correction-deg D   AXISCORR bound relative to the start (default 90)\n"
       "  --sen-type T          expected answer Type (default ImFree)\n"
       "  --drop P              probability that a packet is not sent\n"
       "  --duplicate P         probability that a packet is sent twice\n"
       "  --garbage P           probability that garbage is sent instead\n"
       "  --delay-ms D          delay of every --delay-every'th packet (default every one)\n"
       "  --delay-every N\n"
       "  --stall-ms D          the controller's thread sleeps D ms after every\n"
       "  --stall-every N       N'th cycle; the cycles it sleeps through count as\n"
       "                        unanswered, as a real controller's would\n"
       "  --seed N              fault-injection seed (default 1)\n"
       "  Faults for rsi-doctor (deterministic):\n"
       "  --no-aipos            send no <AIPos>\n"
       "  --malformed-every N   every N'th packet malformed (AIPos A1's opening quote lost)\n"
       "  --switch-port-after N send from another source port after N cycles\n"
       "  --late-answer-every N every N'th answer counts late, as if delayed on the way\n"
       "                        (--sen-type OTHER: every answer has the wrong Type)\n" +
           robotOptionsHelp(),
       rsiSim, 60},
      {"rsi-link", "run the RSI server for a while (optionally to a target); JSON statistics",
       "usage: handguide-cli rsi-link [MODEL] [--bind HOST:PORT] [options]\n\n"
       "Serves a KUKA controller (or rsi-sim) over RSI for --duration seconds, through the\n"
       "Session's rules. Once the robot has reported its joints it sends --target to the\n"
       "motion generator, once: after a controller restart the robot holds where it starts.\n"
       "SIGINT or SIGTERM brings the robot to a smooth stop; the command waits until it rests\n"
       "and says so. Prints the link state, statistics (answer latency percentiles) and the\n"
       "final joints as JSON.\n\n"
       "Options:\n"
       "  --bind HOST:PORT      local address and UDP port (default 0.0.0.0:49152)\n"
       "  --cycle-ms 4|12       controller cycle (default 4)\n"
       "  --duration S          seconds to serve (default 10)\n"
       "  --target q1,..,q6     joint target in rad\n"
       "  --velocity-scale S    speed override (0, 1]\n"
       "  --tcp-cap V           TCP speed cap in m/s (default 0.25; <= 0: off)\n"
       "  --max-correction-deg D   correction window around the start pose (default 90)\n"
       "  --sen-type T          answer Type (default ImFree)\n" +
           robotOptionsHelp(),
       rsiLink, 61}};
}

const CommandRegistrar registrar(linkCommands());

}  // namespace
}  // namespace hg::cli
