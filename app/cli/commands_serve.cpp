// handguide-cli serve: the whole pipeline headless — hand input (a track played in real time, or
// headsets over protocol v1) → the Session (guidance, safety rules) → the motion generator →
// the robot link — with a JSON summary at the end. A thin driver on the SessionRunner: every
// rule lives in core/session, every protocol detail in core/headset.
#include <unistd.h>
#include <QCoreApplication>
#include <QTimer>
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>

#include "app/cli/command.hpp"
#include "app/cli/guidance_options.hpp"
#include "app/cli/json_output.hpp"
#include "app/cli/link_options.hpp"
#include "app/cli/robot_loading.hpp"
#include "app/cli/robot_run.hpp"
#include "app/cli/serve_options.hpp"
#include "core/collision/collision_monitor.hpp"
#include "core/common/error.hpp"
#include "core/guidance/hand_track.hpp"
#include "core/headset/pairing_token.hpp"
#include "core/link/cyclic_link.hpp"
#include "core/link/realtime.hpp"
#include "core/registration/scan_io.hpp"
#include "core/session/session_runner.hpp"
#include "core/trajectory/trajectory_io.hpp"
#include "server/headset_server.hpp"
#ifdef HG_WITH_ROS
#include "ros_bridge/ros_node.hpp"
#include "ros_bridge/ros_runtime.hpp"
#endif

namespace hg::cli {
namespace {

const InputId kTrackInput{InputKind::Track, 0};

/// Runs the session on a 2 ms timer: plays the track, steps the runner, decides when to stop.
class ServeLoop {
 public:
  /// `spin`: another input driver's callbacks, run each step (the ROS node).
  ServeLoop(SessionRunner& runner, const ServeOptions& options, server::HeadsetServer* headset,
            std::function<void()> spin)
      : m_runner(runner),
        m_session(runner.session()),
        m_options(options),
        m_headset(headset),
        m_spin(std::move(spin)) {
    runner.addObserver([this](const std::vector<SessionEvent>& events) {
      for (const SessionEvent& e : events) {
        if (e.kind == SessionEvent::Kind::CollisionBlocked ||
            e.kind == SessionEvent::Kind::OperatorCleared ||
            e.kind == SessionEvent::Kind::OperatorUnprotected)
          std::cerr << "handguide-cli serve: " << e.message << std::endl;
        if (e.kind == SessionEvent::Kind::Stopped) ++m_stops[stopReasonName(e.reason)];
      }
    });
  }

  /// Returns the exit status (0, 4 when the robot never reported, 5 when the robot link was
  /// lost while playing a track or before an interrupted run came to rest).
  int run(QCoreApplication& app) {
    m_start = sessionNow_s(m_session);
    QTimer timer;
    timer.setTimerType(Qt::PreciseTimer);
    QObject::connect(&timer, &QTimer::timeout, [&] {
      if (!step()) app.quit();
    });
    timer.start(2);
    app.exec();
    return m_status;
  }

  std::size_t framesPlayed() const { return m_next; }
  /// Smooth stops begun, by reason ("released", "robot_link_lost", ...).
  const std::map<std::string, int>& stopsByReason() const { return m_stops; }
  std::optional<Trajectory> recording;

 private:
  enum class Phase { WaitingForRobot, Running, Settling };

  /// One loop step; false when the loop should end.
  bool step() {
    const double now = sessionNow_s(m_session);
    if (m_phase == Phase::WaitingForRobot) {
      RobotState state;
      if (!m_session.link().robotState(state)) {
        if (interruptRequested()) {  // nothing was commanded: nothing to stop
          m_runner.step();
          reportInterrupt("serve", true);
          return false;
        }
        if (now - m_start > m_options.wait_s) {
          std::cerr << "handguide-cli serve: no state from the robot within " << m_options.wait_s
                    << " s\n";
          m_status = 4;
          return false;
        }
        return true;
      }
      // The scan joins the collision world before anything moves (CollisionScene holds the
      // motion meanwhile): a track starts once it is in.
      m_runner.step();
      if (!m_session.guard().motionHold().empty() && now - m_start <= m_options.wait_s) return true;
      m_session.link().syncGuidanceToRobot();
      if (m_options.record) {
        if (const Result<void> started = m_session.link().startRecording(*m_options.record);
            !started)
          throw UsageError("--record: " + started.error().text());
      }
      m_phase = Phase::Running;
      m_running_since = now;
    }
    if (m_phase == Phase::Running) {
      playTrackUntil(now - m_running_since);
      if (m_spin) m_spin();
      const bool track_done = !m_options.track.empty() && m_next >= m_options.track.size();
      const bool serving = m_headset != nullptr;
      const bool duration_over =
          m_options.duration_s && now - m_running_since >= *m_options.duration_s;
      const bool nothing_to_play = m_options.track.empty() && !m_options.duration_s;
      const bool finished =
          interruptRequested() || duration_over || (!serving && (track_done || nothing_to_play));
      if (finished) {
        if (serving || interruptRequested()) m_runner.stopSmoothly();  // a server's end
        if (m_headset) m_headset->stop();
        m_phase = Phase::Settling;
        m_settle_deadline = now + 30.0;
      }
    }
    m_runner.step();
    if (const auto report = m_runner.scene().takeReport(); report && !report->ok)
      std::cerr << "handguide-cli serve: the scan is not in the collision world: " << report->error
                << std::endl;
    if (const auto cycle = m_runner.scene().takeCycleCheckReport())
      std::cerr << "handguide-cli serve: " << describeCycleCheck(*cycle) << std::endl;
    // A track needs the robot: once its link is down and the generator has braked, it ends.
    const LinkStatus link = m_session.link().get()->status();
    const bool link_down = link.state == LinkState::Lost || link.state == LinkState::Fault;
    if (link_down && !link.moving && m_headset == nullptr && !m_options.track.empty() &&
        m_phase != Phase::WaitingForRobot) {
      std::cerr << "handguide-cli serve: the robot link is " << linkStateName(link.state) << " ("
                << link.message << "); the robot was brought to a smooth stop\n";
      recording = m_session.link().stopRecording();
      m_status = 5;
      return false;
    }
    if (m_phase == Phase::Settling && (m_runner.atRest() || now > m_settle_deadline)) {
      recording = m_session.link().stopRecording();
      if (interruptRequested()) reportInterrupt("serve", m_runner.atRest());
      return false;
    }
    return true;
  }

  void playTrackUntil(double elapsed) {
    const auto& track = m_options.track;
    if (track.empty()) return;
    const double t0 = track.front().time_s;
    while (m_next < track.size() && track[m_next].time_s - t0 <= elapsed) {
      const HandTrackFrame& f = track[m_next];
      // A gap in the track while held is lost tracking, as the headset's watchdog would judge.
      const bool was_held = m_next > 0 && track[m_next - 1].hold;
      if (was_held && f.hold &&
          f.time_s - track[m_next - 1].time_s > m_options.setup.session.hand_timeout_s)
        m_session.release(kTrackInput, StopReason::TrackingLost);
      m_session.handFrameInBase(kTrackInput,
                                {f.time_s, f.hand, f.hold, m_options.track_frames[m_next]});
      ++m_next;
    }
  }

  SessionRunner& m_runner;
  Session& m_session;
  const ServeOptions& m_options;
  server::HeadsetServer* m_headset;
  std::function<void()> m_spin;
  std::map<std::string, int> m_stops;
  Phase m_phase = Phase::WaitingForRobot;
  double m_start = 0, m_running_since = 0, m_settle_deadline = 0;
  std::size_t m_next = 0;
  int m_status = 0;
};

nlohmann::json linkJson(const RobotLink& link) {
  const LinkStatus status = link.status();
  const LinkStatistics stats = link.statistics();
  return {{"state", linkStateName(status.state)},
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
            {"max", stats.latency_max_us}}}};
}

/// A latency histogram in µs, and each figure as a share of the link's cycle.
nlohmann::json latencyJson(const LatencyHistogram& h, double cycle_s) {
  const double cycle_us = cycle_s * 1e6;
  const double p50 = h.percentile(0.5), p99 = h.percentile(0.99), max = h.max();
  return {{"count", h.count()},
          {"p50", p50},
          {"p99", p99},
          {"max", max},
          {"cycle_us", cycle_us},
          {"p50_cycles", p50 / cycle_us},
          {"p99_cycles", p99 / cycle_us},
          {"max_cycles", max / cycle_us}};
}

nlohmann::json headsetJson(const server::HeadsetServer& headset, const RobotLink* link,
                           double cycle_s) {
  const auto* cyclic = dynamic_cast<const CyclicLink*>(link);
  const headset::HubCounters& c = headset.hub().counters();
  nlohmann::json registration = nullptr;
  if (const auto& r = headset.hub().lastRegistration())
    registration = {{"T_world_base", rowMajor(r->T_world_base)},
                    {"rms_mm", r->rms_mm},
                    {"fitness", r->fitness},
                    {"accepted_by_gate", r->gate.accepted}};
  return {{"url", headset.url().toStdString()},
          {"fingerprint", headset.fingerprint().toStdString()},
          {"messages", c.messages},
          {"malformed", c.malformed},
          {"refused", c.refused},
          {"rate_limited", c.rate_limited},
          {"pairing_failures", c.pairing_failures},
          {"connections_refused", c.connections_refused},
          {"drift_checks", c.drift_checks},
          {"mesh_triangles",
           headset.hub().uploadedMesh() ? headset.hub().uploadedMesh()->triangles.size() : 0},
          {"registration", registration},
          {"hand_to_mailbox_us", latencyJson(headset.hub().handToMailboxLatency(), cycle_s)},
          {"arrival_to_answer_us",
           cyclic ? latencyJson(cyclic->latencyProbe().latency(), cyclic->cycleSeconds())
                  : nlohmann::json(nullptr)}};
}

int serve(const std::vector<std::string>& argv) {
  ServeOptions options = parseServeOptions(argv);
  int qt_argc = 1;
  char qt_name[] = "handguide-cli";
  char* qt_argv[] = {qt_name, nullptr};
  QCoreApplication app(qt_argc, qt_argv);

  std::filesystem::path description_file;  // --robot-description: the URDF read from ROS
  if (options.robot_description) {
#ifdef HG_WITH_ROS
    std::string urdf, error;
    if (!ros_bridge::readParameter(options.ros_master.value_or(""), *options.robot_description,
                                   urdf, error))
      throw UsageError("--robot-description: " + error);
    description_file = std::filesystem::temp_directory_path() /
                       ("handguide-robot-description-" + std::to_string(::getpid()) + ".urdf");
    std::ofstream(description_file) << urdf;
    options.setup.session.model_file = description_file;
#else
    throw UsageError(
        "--robot-description: this build of HandGuide has no ROS support (built "
        "without HG_WITH_ROS)");
#endif
  }
  struct RemoveOnExit {
    std::filesystem::path file;
    ~RemoveOnExit() {
      std::error_code ec;
      if (!file.empty()) std::filesystem::remove(file, ec);
    }
  } remove_description{description_file};

  Session session(options.setup.session);
  resolveAgainstModel(options, session.robot().model(), session.robot().kinematics());
  const ServeOptions& o = options;
  SessionRunner runner(session);
  installInterruptHandlers();
  if (const Result<void> started = runner.start(o.setup); !started)
    throw UsageError(started.error().text());
#ifdef HG_WITH_ROS
  std::unique_ptr<ros_bridge::RosNode> ros;
  if (o.ros_master) {
    ros_bridge::RosNodeSettings settings;
    settings.master_uri = *o.ros_master;
    settings.bag_file = o.rosbag_file;
    ros = std::make_unique<ros_bridge::RosNode>(session, settings);
    if (const Result<void> joined = ros->start(); !joined)
      throw UsageError("--ros: " + joined.error().text());
    if (!o.setup.scan_file.empty()) {
      const Scan scan = loadScan(o.setup.scan_file);
      ros->setScan(scan.isMesh() ? scan.mesh.vertices : scan.cloud.points);
    }
  }
#else
  if (o.ros_master)
    throw UsageError(
        "--ros: this build of HandGuide has no ROS support (built without "
        "HG_WITH_ROS)");
#endif

  std::unique_ptr<server::HeadsetServer> headset;
  if (o.headset) {
    headset::HubSettings hub;
    hub.token = headset::readOrCreateToken(o.headset->token_file);
    hub.model_load = o.setup.session.model;
    hub.probe_latency = o.headset->probe_latency;
    headset = std::make_unique<server::HeadsetServer>(session, hub, o.headset->server);
    if (const Result<void> listening = headset->start(); !listening)
      throw UsageError("--headset: " + listening.error().text());
    std::cerr << "handguide-cli serve: headset server on " << headset->url().toStdString()
              << ", page " << headset->pageUrl().toStdString();
    if (headset->tls())
      std::cerr << ", certificate SHA-256 " << headset->fingerprint().toStdString();
    std::cerr << std::endl;
  }
  if (headset)
    runner.addObserver([&headset](const std::vector<SessionEvent>& events) {
      if (headset && headset->listening()) headset->hub().noteEvents(events);
    });
  std::function<void()> spin;
#ifdef HG_WITH_ROS
  if (ros) {
    spin = [&ros] { ros->spinOnce(); };
    runner.addObserver(
        [&ros](const std::vector<SessionEvent>& events) { ros->noteEvents(events); });
  }
#endif
  ServeLoop loop(runner, o, headset.get(), std::move(spin));
  // The event loop receives the hand messages and steps the session: real time, below the cycle.
  requestRealtime("serve", session.link().get(), kInputThreadPriority, "the event loop");
  const int status = loop.run(app);
  if (status != 0 && status != 5) return status;

  RobotState state;
  session.link().robotState(state);
  nlohmann::json recording = nullptr;
  if (loop.recording) {
    saveTrajectory(*loop.recording, o.record_file);
    std::filesystem::remove(o.record_file + ".autosave.jsonl");
    recording = {{"file", o.record_file}, {"waypoints", loop.recording->size()}};
  }
  const LinkStatistics stats = session.link().get()->statistics();
  const SessionCounters& counters = session.counters();
  nlohmann::json summary = {{"final_joints", array(state.position)},
                            {"final_targets", array(session.guidance().joints())},
                            {"settled", session.link().settled()},
                            {"peak_joint_speed_rad_s", stats.peak_velocity_rad_s},
                            {"peak_joint_acceleration_rad_s2", stats.peak_acceleration_rad_s2},
                            {"peak_tcp_speed_mps", stats.peak_tcp_speed_mps},
                            {"at_rest", runner.atRest()},
                            {"frames", loop.framesPlayed()},
                            {"recording", recording},
                            {"releases", counters.releases},
                            {"input_losses", counters.input_losses},
                            {"refused_frames", counters.refused_frames},
                            {"stops", counters.stops},
                            {"link_losses", counters.link_losses},
                            {"stops_by_reason", loop.stopsByReason()},
                            {"rejected_frames", session.guidance().rejectedFrames()},
                            {"placement", placementName(session.placement().kind())},
                            {"link", linkJson(*session.link().get())}};
  summary.update(peakFractions(stats, session.robot().kinematics(), session.settings().motion));
  if (headset)
    summary["headset"] =
        headsetJson(*headset, session.link().get(), session.settings().motion.cycle_s);
  if (!o.setup.scan_file.empty()) {
    nlohmann::json clearance = nullptr;
    if (const CollisionMonitor* monitor = session.guard().collision()) {
      const CollisionStatistics c = monitor->statistics();
      auto metres = [](double d) { return std::isfinite(d) ? nlohmann::json(d) : nullptr; };
      clearance = {{"scene", metres(c.min_scene_m)}, {"self", metres(c.min_self_m)}};
      summary["collision_queries"] = c.queries;
      summary["collision_query_ms"] = {{"mean", c.mean_query_ms}, {"max", c.max_query_ms}};
      summary["scan_points"] = monitor->world().scanPoints();
    }
    summary["collision"] = session.guard().collisionEnabled();
    summary["min_clearance_m"] = clearance;
    summary["collision_slowdowns"] = counters.collision_slowdowns;
    summary["collision_stops"] = counters.collision_stops;
  }
  if (session.guard().operatorSeen()) {
    // The headset's wearer as an obstacle (core/collision/operator_obstacles.hpp).
    const CollisionMonitor* monitor = session.guard().collision();
    const double d = monitor ? monitor->statistics().min_operator_m : INFINITY;
    summary["min_operator_clearance_m"] = std::isfinite(d) ? nlohmann::json(d) : nullptr;
  }
  if (!o.cell_file.empty()) summary["cell"] = o.cell_file;
#ifdef HG_WITH_ROS
  if (ros)
    summary["ros"] = {
        {"namespace", ros->ns()},
        {"hand_points", ros->counters().hand_points},
        {"refused_points", ros->counters().refused_points},
        {"stops", ros->counters().stops},
        {"published", ros->counters().published},
        {"rosbag", o.rosbag_file.empty() ? nlohmann::json() : nlohmann::json(o.rosbag_file)}};
#endif
  printJson(summary);
  headset.reset();
  session.detachLink();
#ifdef HG_WITH_ROS
  if (ros) ros->stop();
#endif
  return status;
}

const CommandRegistrar registrar(
    {{"serve", "run the whole pipeline headless (track or headset → guidance → robot)", serveHelp(),
      serve, 40}});

}  // namespace
}  // namespace hg::cli
