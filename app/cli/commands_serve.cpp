// handguide-cli serve: the whole pipeline headless — hand track (as if from the headset) →
// guidance → motion generator → robot link — with a JSON summary at the end.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <thread>

#include "app/cli/command.hpp"
#include "app/cli/guidance_options.hpp"
#include "app/cli/json_output.hpp"
#include "app/cli/link_options.hpp"
#include "app/cli/robot_loading.hpp"
#include "core/common/error.hpp"
#include "core/guidance/hand_track.hpp"
#include "core/session/session.hpp"
#include "core/trajectory/recorder.hpp"
#include "core/trajectory/trajectory_io.hpp"

namespace hg::cli {
namespace {

using Clock = std::chrono::steady_clock;

Clock::time_point after(Clock::time_point start, double seconds) {
  return start +
         std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}

/// Sleeps until `deadline`; meanwhile feeds the recorder (when recording) every 10 ms.
void waitRecording(Session& session, TrajectoryRecorder* recorder, Clock::time_point deadline) {
  if (!recorder) {
    std::this_thread::sleep_until(deadline);
    return;
  }
  RobotState state;
  while (Clock::now() < deadline) {
    if (session.link()->latestState(state) && state.valid) recorder->addState(state);
    std::this_thread::sleep_until(std::min(deadline, Clock::now() + std::chrono::milliseconds(10)));
  }
}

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
  if (const std::string problem = validateRecorderSettings(settings); !problem.empty())
    throw UsageError("--record: " + problem);
  return settings;
}

bool settled(Session& session) {
  RobotState state;
  const LinkStatus status = session.link()->status();
  return !status.moving && session.link()->latestState(state) &&
         state.velocity.cwiseAbs().maxCoeff() < 1e-3 &&
         (state.position - state.commanded).cwiseAbs().maxCoeff() < 1e-4;
}

int serve(const std::vector<std::string>& argv) {
  auto options = robotOptions();
  options.merge(guidanceOptions());
  options.insert({"record", "record-mode", "record-step", "robot", "joints", "track", "headset",
                  "tcp-cap", "wait-s", "duration", "hand-timeout"});
  const Arguments args(argv, options, {});
  if (args.has("headset"))
    throw UsageError("--headset: the headset link is not part of this version yet");

  SessionSettings settings;
  settings.model_file = modelFile(args);
  settings.model = modelLoadSettings(args, /*load_meshes=*/true);
  settings.base_link = args.value("base").value_or("");
  settings.tip_link = args.value("tip").value_or("");
  settings.guidance = guidanceSettings(args);
  settings.motion.tcp_speed_cap_mps = args.number("tcp-cap").value_or(0.25);
  const double hand_timeout = args.number("hand-timeout").value_or(0.25);
  std::vector<HandTrackFrame> track;
  if (const auto file = args.value("track")) track = loadHandTrack(*file);

  Session session(settings);
  std::vector<int> frames;
  for (const auto& f : track) {
    const int frame = f.link.empty() ? -1 : session.kinematics().frameIndex(f.link);
    if (!f.link.empty() && frame < 0)
      throw UsageError("--track: the model has no link '" + f.link + "'");
    frames.push_back(frame);
  }
  std::string error;
  const std::string robot_spec = args.value("robot").value_or("sim");
  JointVector sim_start;
  if (args.has("joints")) {
    if (robot_spec != "sim") throw UsageError("--joints sets the simulated robot's start only");
    sim_start = jointsOption(args, "joints", session.kinematics());
    if (!session.kinematics().withinLimits(sim_start))
      throw UsageError("--joints lies outside the joint limits");
  }
  auto link = makeRobotLink(robot_spec, session.kinematics(), settings.motion, sim_start);
  if (!session.attachLink(std::move(link), error)) throw UsageError("--robot: " + error);

  // The track starts once the robot link reports its first state.
  const double wait_s = args.number("wait-s").value_or(30.0);
  const auto give_up = Clock::now() + std::chrono::duration<double>(wait_s);
  RobotState state;
  while (!(session.link()->latestState(state) && state.valid)) {
    if (Clock::now() > give_up) {
      std::cerr << "handguide-cli serve: no state from the robot within " << wait_s << " s\n";
      return 4;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  session.syncGuidanceToRobot();
  std::unique_ptr<TrajectoryRecorder> recorder;
  const auto record_file = args.value("record");
  if (record_file)
    recorder = std::make_unique<TrajectoryRecorder>(session.kinematics(),
                                                    recorderSettings(args, *record_file));

  std::uint64_t input_losses = 0, releases = 0;
  const auto start = Clock::now();
  const double t0 = track.empty() ? 0.0 : track.front().time_s;
  for (std::size_t i = 0; i < track.size(); ++i) {
    waitRecording(session, recorder.get(), after(start, track[i].time_s - t0));
    const bool was_held = i > 0 && track[i - 1].hold;
    if (was_held && track[i].hold && track[i].time_s - track[i - 1].time_s > hand_timeout) {
      session.inputLost();  // tracking gap: smooth stop, the hold restarts from the robot
      ++input_losses;
    }
    if (was_held && !track[i].hold) {
      session.stop();  // a release inside the track brings the robot to a smooth stop
      ++releases;
    }
    session.handFrameInBase({track[i].time_s, track[i].hand, track[i].hold, frames[i]});
  }
  // Without a track: hold the robot for --duration seconds (a headless server).
  if (track.empty())
    waitRecording(session, recorder.get(),
                  after(Clock::now(), args.number("duration").value_or(0.0)));
  // Settle on the last target (or the stop), then report.
  const auto settle_deadline = Clock::now() + std::chrono::seconds(30);
  while (!settled(session) && Clock::now() < settle_deadline)
    waitRecording(session, recorder.get(), Clock::now() + std::chrono::milliseconds(10));

  session.link()->latestState(state);
  nlohmann::json recording = nullptr;
  if (recorder) {
    recorder->addState(state);
    const Trajectory taught = recorder->finish();
    saveTrajectory(taught, *record_file);
    std::filesystem::remove(*record_file + ".autosave.jsonl");
    recording = {{"file", *record_file}, {"waypoints", taught.size()}};
  }
  const LinkStatus status = session.link()->status();
  const LinkStatistics stats = session.link()->statistics();
  printJson({{"final_joints", array(state.position)},
             {"final_targets", array(session.guidance().joints())},
             {"settled", settled(session)},
             {"peak_joint_speed_rad_s", stats.peak_velocity_rad_s},
             {"peak_joint_acceleration_rad_s2", stats.peak_acceleration_rad_s2},
             {"peak_tcp_speed_mps", stats.peak_tcp_speed_mps},
             {"frames", track.size()},
             {"recording", recording},
             {"releases", releases},
             {"input_losses", input_losses},
             {"rejected_frames", session.guidance().rejectedFrames()},
             {"link",
              {{"state", linkStateName(status.state)},
               {"message", status.message},
               {"cycles", stats.cycles},
               {"late_answers", stats.late_answers},
               {"bad_packets", stats.bad_packets},
               {"rejected_targets", stats.rejected_targets},
               {"link_losses", stats.link_losses},
               {"controller_delay", stats.controller_delay},
               {"latency_us",
                {{"p50", stats.latency_p50_us},
                 {"p99", stats.latency_p99_us},
                 {"p999", stats.latency_p999_us},
                 {"max", stats.latency_max_us}}}}}});
  session.detachLink();
  return 0;
}

const CommandRegistrar registrar(
    {{"serve", "run the whole pipeline headless (track → guidance → robot)",
      "usage: handguide-cli serve [MODEL] [--robot sim|rsi:HOST:PORT] "
      "[--track FILE] [options]\n\n"
      "Replays FILE in real time as if from the headset, starting once "
      "the robot link\nreports its first state: guidance → motion "
      "generator (joint, velocity, acceleration,\njerk limits and the "
      "TCP cap) → robot. A release stops the robot smoothly; a gap in\n"
      "the track longer than --hand-timeout counts as lost tracking "
      "(smooth stop). Exits\nwhen the track is done and the robot has "
      "settled, printing a JSON summary.\n\nOptions:\n"
      "  --robot SPEC         sim (default) or rsi:HOST:PORT (our RSI "
      "server's address)\n"
      "  --joints q1,..,qn    the simulated robot's start (default: zeros)\n"
      "  --tcp-cap M_S        TCP speed cap, m/s (default 0.25; 0: off)\n"
      "  --hand-timeout S     tracking gap that stops the robot (default 0.25)\n"
      "  --wait-s S           how long to wait for the robot's first state (30)\n"
      "  --duration S         without --track: hold for S seconds\n"
      "  --record FILE        record the taught trajectory (commanded "
      "and measured joints;\n"
      "                       autosaved to FILE.autosave.jsonl while "
      "running)\n"
      "  --record-mode M      time (default), joint or tcp\n"
      "  --record-step X      period s / joint step rad / TCP step m\n" +
          guidanceOptionsHelp() + robotOptionsHelp(),
      serve, 40}});

}  // namespace
}  // namespace hg::cli
