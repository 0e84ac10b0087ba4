#include "core/session/session.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "core/collision/collision_monitor.hpp"
#include "core/session/link_factory.hpp"
#include "core/trajectory/replay.hpp"
#include "core/trajectory/retime.hpp"

namespace hg {
namespace {

bool isDown(LinkState state) { return state == LinkState::Lost || state == LinkState::Fault; }

constexpr const char* kNoJointsYet =
    "the robot link is waiting: the robot has not reported its joints yet";

}  // namespace

Session::Session(const SessionSettings& settings)
    : m_settings(settings),
      m_clock(settings.clock ? settings.clock : &m_steady_clock),
      m_model(loadRobotModel(settings.model_file, settings.model)),
      m_chain(findChain(m_model, settings.base_link, settings.tip_link)),
      m_kinematics(KinematicModel::build(m_model, m_chain)),
      m_limits(MotionLimits::fromModel(m_kinematics, settings.motion)),
      m_guidance(std::make_unique<GuidanceEngine>(m_model, m_kinematics, settings.guidance)),
      m_tcp_cap_mps(settings.motion.tcp_speed_cap_mps) {
  if (!m_settings.motion.clearance) m_settings.motion.clearance = std::make_shared<ClearanceFeed>();
}

Session::~Session() {
  detachLink();
  m_collision.reset();
}

// --- The robot link ---------------------------------------------------------------------------

bool Session::attachLink(std::unique_ptr<RobotLink> link, std::string& error) {
  detachLink();
  if (const Result<void> connected = link->connect(); !connected) {
    error = connected.error().text();
    return false;
  }
  m_link = std::move(link);
  ++m_robot_epoch;
  m_link->setTcpSpeedCap(m_tcp_cap_mps);
  m_link->setVelocityScale(m_velocity_scale);
  m_last_link_state = m_link->status().state;
  m_stopping = false;
  // A controller that has not answered yet (RSI waits for its first packet): the first hold
  // starts from where the robot turns out to be.
  m_resync_on_next_hold = !syncGuidanceToRobot();
  return true;
}

void Session::detachLink() {
  if (!m_link) return;
  if (m_holding) endHold(StopReason::StopCommand);
  releaseControl(kReplayInput);  // a replay streams through this link only
  m_link->requestStop();
  m_link->disconnect();
  m_link.reset();
  m_last_link_state = LinkState::Disconnected;
}

bool Session::robotState(RobotState& out) const {
  return m_link && m_link->latestState(out) && out.valid;
}

bool Session::awaitingJoints() const {
  RobotState state;
  return m_link && !robotState(state);
}

std::string Session::holderHoldsTheRobot() const {
  return (m_controller ? m_controller->name() : std::string("an input")) + " holds the robot";
}

LinkState Session::robotLinkState() const {
  if (!m_link) return LinkState::Disconnected;
  const LinkState state = m_link->status().state;
  if (state == LinkState::Connected && awaitingJoints()) return LinkState::Waiting;
  return state;
}

void Session::setVelocityScale(double scale) {
  if (!(scale > 0.0 && scale <= 1.0)) return;
  m_velocity_scale = scale;
  if (m_link) m_link->setVelocityScale(scale);
}

void Session::setTcpSpeedCap(double cap_mps) {
  if (cap_mps != cap_mps) return;  // NaN
  m_tcp_cap_mps = cap_mps;
  if (m_link) m_link->setTcpSpeedCap(cap_mps);
}

// --- Control ----------------------------------------------------------------------------------

bool Session::acquireControl(InputId who, bool persistent, std::string* why) {
  if (m_controller && !(*m_controller == who)) {
    if (why) *why = m_controller->name() + " has control";
    return false;
  }
  const bool changed = !m_controller;
  m_controller = who;
  m_controller_persistent = m_controller_persistent || persistent;
  if (changed) emitEvent(SessionEvent::Kind::ControlAcquired, StopReason::Released, who.name());
  return true;
}

void Session::releaseControl(InputId who, StopReason reason) {
  if (!m_controller || !(*m_controller == who)) return;
  if (m_holding) endHold(reason);
  m_controller.reset();
  m_controller_persistent = false;
  emitEvent(SessionEvent::Kind::ControlReleased, reason, who.name());
}

void Session::holdMotion(const std::string& why) {
  if (m_holding && m_motion_hold.empty()) endHold(StopReason::StopCommand);
  m_motion_hold = why;
}

bool Session::admitHeld(InputId who, std::string& why) {
  if (m_controller && !(*m_controller == who)) {
    why = m_controller->name() + " has control; " + who.name() + " observes";
    return false;
  }
  if (m_link && isDown(m_link->status().state)) {
    why = std::string("the robot link is ") + linkStateName(m_link->status().state);
    return false;
  }
  // The robot's pose is not known yet: a push would start from a guess.
  if (awaitingJoints()) {
    why = kNoJointsYet;
    return false;
  }
  if (!m_motion_hold.empty()) {
    why = m_motion_hold;
    return false;
  }
  if (!m_controller) acquireControl(who, /*persistent=*/false);
  if (!m_holding) {
    m_holding = true;
    m_streaming_hold = who.streaming();
    // After a stop the robot halted short of the old targets: this hold starts from there.
    if (m_resync_on_next_hold) {
      syncGuidanceToRobot();
      m_resync_on_next_hold = false;
    }
  }
  m_stopping = false;
  m_last_input_s = m_clock->now_s();
  return true;
}

void Session::endHold(StopReason reason) {
  m_holding = false;
  m_guidance->release();
  if (m_link) m_link->requestStop();
  m_stopping = true;
  m_resync_on_next_hold = true;
  if (reason == StopReason::Released) ++m_counters.releases;
  if (reason == StopReason::TrackingLost || reason == StopReason::ConnectionLost)
    ++m_counters.input_losses;
  emitEvent(SessionEvent::Kind::Stopped, reason, stopReasonName(reason));
  if (m_controller && !m_controller_persistent) {
    const InputId who = *m_controller;
    m_controller.reset();
    emitEvent(SessionEvent::Kind::ControlReleased, reason, who.name());
  }
}

// --- Inputs -----------------------------------------------------------------------------------

SessionInput Session::handFrameInBase(InputId who, const HandFrame& frame) {
  SessionInput result;
  const bool from_controller = m_controller && *m_controller == who;
  if (!frame.hold) {
    if (from_controller || !m_controller) {
      if (from_controller) m_last_input_s = m_clock->now_s();
      if (m_holding && from_controller) endHold(StopReason::Released);
      result.guidance = m_guidance->processHand(frame);
    }
    return result;
  }
  if (!admitHeld(who, result.why)) {
    result.refused = true;
    ++m_counters.refused_frames;
    return result;
  }
  // Held back by a collision stop: push from where the robot is, so that backing out moves it.
  RobotState state;
  if (m_settings.motion.clearance->readVerdict().blocked && robotState(state) &&
      state.commanded.size() == m_kinematics.dof())
    m_guidance->syncJoints(m_kinematics.clampToLimits(state.commanded));
  result.guidance = m_guidance->processHand(frame);
  updateOperator();  // the held link is exempt from the operator's pairs at once
  if (result.guidance.moved) forwardTargets();
  return result;
}

SessionInput Session::handFrameInWorld(InputId who, const HandFrame& frame) {
  if (frame.hold) {
    if (std::string why = worldInputRefusal(); !why.empty()) {
      ++m_counters.refused_frames;
      return SessionInput{{}, true, std::move(why)};
    }
  }
  HandFrame in_base = frame;
  in_base.position = m_T_world_base.inverse() * frame.position;
  return handFrameInBase(who, in_base);
}

SessionDrag Session::dragInBase(InputId who, const Eigen::Isometry3d& T_base_target, bool hold) {
  SessionDrag result;
  const bool from_controller = m_controller && *m_controller == who;
  if (!hold) {
    if (m_holding && from_controller) endHold(StopReason::Released);
    return result;
  }
  if (!admitHeld(who, result.why)) {
    result.refused = true;
    ++m_counters.refused_frames;
    return result;
  }
  result.drag = m_guidance->dragEndEffector(T_base_target);
  forwardTargets();
  return result;
}

SessionDrag Session::dragInWorld(InputId who, const Eigen::Isometry3d& T_world_target, bool hold) {
  if (hold) {
    if (std::string why = worldInputRefusal(); !why.empty()) {
      ++m_counters.refused_frames;
      return SessionDrag{{}, true, std::move(why)};
    }
  }
  return dragInBase(who, m_T_world_base.inverse() * T_world_target, hold);
}

RobotLink* Session::beginReplay(std::string& why) {
  if (!m_link) {
    why = "there is no robot link";
    return nullptr;
  }
  if (m_holding && !(m_controller && *m_controller == kReplayInput)) {
    why = holderHoldsTheRobot();
    return nullptr;
  }
  if (awaitingJoints()) {  // the approach would start from a guess
    why = kNoJointsYet;
    return nullptr;
  }
  if (!m_motion_hold.empty()) {
    why = m_motion_hold;
    return nullptr;
  }
  if (!acquireControl(kReplayInput, /*persistent=*/true, &why)) return nullptr;
  return m_link.get();
}

void Session::endReplay() {
  if (!m_controller || !(*m_controller == kReplayInput)) return;
  releaseControl(kReplayInput);
  syncGuidanceToRobot();
}

ReplaySettings Session::replaySettings() const {
  ReplaySettings settings;
  // Override changes, pauses and the operator's slow-downs brake along the path within the
  // limits the retime left free.
  settings.path_rates = pathStreamRates(m_limits, RetimeSettings{}.transition_margin);
  settings.clearance = m_settings.motion.clearance;
  return settings;
}

bool Session::commandJoints(const JointVector& q, std::string* why) {
  if (m_holding) {
    if (why) *why = holderHoldsTheRobot();
    return false;
  }
  // One controller: a headset keeps control between its pinches, a replay while it runs.
  if (m_controller) {
    if (why) *why = m_controller->name() + " has control";
    return false;
  }
  if (q.size() != m_kinematics.dof() || !m_kinematics.withinLimits(q)) {
    if (why) *why = "the joints lie outside the limits";
    return false;
  }
  // Before the robot reports, a controller drops what it is sent (RSI answers its first packet
  // with the robot where it stands): the next hold must start from the robot, not from q.
  if (awaitingJoints()) {
    if (why) *why = kNoJointsYet;
    return false;
  }
  if (!m_motion_hold.empty()) {
    if (why) *why = m_motion_hold;
    return false;
  }
  m_guidance->reset(q);
  m_resync_on_next_hold = false;
  m_adopt_collision_stop = false;  // the operator's new command wins
  m_stopping = false;
  if (!m_link) return true;
  if (!m_link->setTarget(q)) {
    if (why) *why = "the robot link refused the target";
    return false;
  }
  return true;
}

void Session::release(InputId who) {
  if (m_holding && m_controller && *m_controller == who) endHold(StopReason::Released);
}

void Session::inputLost(InputId who, StopReason reason) {
  if (!m_controller || !(*m_controller == who)) return;
  if (m_holding) endHold(reason);
  if (reason == StopReason::ConnectionLost) releaseControl(who, reason);
}

void Session::stop(StopReason reason) {
  if (reason == StopReason::StopCommand) ++m_counters.stops;
  if (m_holding) {
    endHold(reason);
    return;
  }
  m_guidance->release();
  if (m_link) m_link->requestStop();
  m_stopping = true;
  m_resync_on_next_hold = true;
  emitEvent(SessionEvent::Kind::Stopped, reason, stopReasonName(reason));
}

void Session::tick() {
  // Silence is only lost tracking when we were looking: after a tick that came late (the
  // process was not scheduled), input may still be queued for the driver, so that tick gives
  // it one more turn. Only one: a driver that is always late still stops the robot.
  const double now = m_clock->now_s();
  const bool late = m_last_tick_s > 0 && now - m_last_tick_s > 0.5 * m_settings.hand_timeout_s;
  const bool grace = late && !m_previous_tick_late;
  m_previous_tick_late = late;
  m_last_tick_s = now;
  if (m_holding && m_streaming_hold && !grace && now - m_last_input_s > m_settings.hand_timeout_s)
    inputLost(*m_controller, StopReason::TrackingLost);
  watchLink();
  updateOperator();
  watchCollision();
  if (m_recorder) {
    RobotState state;
    if (robotState(state)) m_recorder->addState(state);
  }
}

void Session::watchLink() {
  if (!m_link) return;
  const LinkStatus status = m_link->status();
  if (m_stopping && !status.moving) m_stopping = false;
  if (status.state == m_last_link_state) return;
  const bool went_down = isDown(status.state) && !isDown(m_last_link_state);
  if (status.state == LinkState::Connected) ++m_robot_epoch;
  m_last_link_state = status.state;
  std::string message = linkStateName(status.state);
  if (!status.message.empty()) message += ": " + status.message;
  emitEvent(SessionEvent::Kind::RobotLinkChanged, StopReason::RobotLinkLost, message);
  if (went_down) {
    ++m_counters.link_losses;
    stop(StopReason::RobotLinkLost);
  }
}

// --- Collision --------------------------------------------------------------------------------

void Session::setCollisionWorld(std::unique_ptr<CollisionWorld> world) {
  if (!m_collision) {
    m_collision = std::make_unique<CollisionMonitor>(std::move(world), m_settings.motion.clearance);
  } else {
    m_collision->replaceWorld(std::move(world));
  }
  m_collision->setOperator(m_operator);
  if (m_collision_enabled) m_collision->start();
}

void Session::setCollisionEnabled(bool on) {
  m_collision_enabled = on;
  if (!m_collision) return;
  if (on)
    m_collision->start();
  else
    m_collision->stop();
}

bool Session::collisionEnabled() const { return m_collision_enabled && m_collision != nullptr; }

void Session::watchCollision() {
  const ClearanceFeed& feed = *m_settings.motion.clearance;
  m_counters.collision_slowdowns = feed.slowdowns();
  const std::uint64_t stops = feed.stops();
  m_counters.collision_stops = stops;
  adoptCollisionStop();
  const ClearanceVerdict verdict = feed.readVerdict();
  if (m_reported_operator_stop >= 0 && !verdict.blocked && !m_operator_resume_said &&
      stops == m_collision_stops_seen && m_collision) {
    // The operator stepped back: the motion goes on (said once for the stop).
    m_operator_resume_said = true;
    const CollisionWorld& world = m_collision->world();
    const ClearanceReport latest = m_collision->latest();  // by value: kept for `closest`
    const PairClearance* closest = nullptr;
    for (const PairClearance& pair : latest.pairs)
      if (pair.object_b == m_reported_operator_stop &&
          (!closest || pair.distance_m < closest->distance_m))
        closest = &pair;
    std::ostringstream message;
    message << "resumed: ";
    if (closest && std::isfinite(closest->distance_m))
      message << world.objectName(closest->object_a) << ' ' << std::fixed << std::setprecision(2)
              << closest->distance_m << " m from the "
              << world.objectName(m_reported_operator_stop);
    else
      message << "the " << world.objectName(m_reported_operator_stop) << " is out of the way";
    emitEvent(SessionEvent::Kind::OperatorCleared, StopReason::StopCommand, message.str());
  }
  if (!verdict.blocked && verdict.scale >= 1.0) m_reported_operator_stop = -1;
  if (stops == m_collision_stops_seen) return;
  m_collision_stops_seen = stops;
  const ClearanceVerdict blocked = feed.lastStop();
  // A stop for the operator waits for them to step back (the governor resumes the motion, as
  // speed and separation monitoring does); a stop for the scene gives the command up.
  const bool for_operator = m_collision && m_collision->world().isOperatorObject(blocked.object_b);
  m_adopt_collision_stop = !for_operator;
  if (for_operator) {
    if (blocked.object_b == m_reported_operator_stop) return;  // the same stop, creeping in
    m_reported_operator_stop = blocked.object_b;
    m_operator_resume_said = false;
  }
  std::string message;
  if (m_collision && blocked.object_a >= 0) {
    // The clearance measured at the latest query, not the prediction the brake acted on.
    double distance = std::max(blocked.distance_m, 0.0);
    for (const PairClearance& pair : m_collision->latest().pairs)
      if (pair.object_a == blocked.object_a && pair.object_b == blocked.object_b)
        distance = std::max(pair.distance_m, 0.0);
    message = describeStop(m_collision->world(), blocked.object_a, blocked.object_b, distance);
  } else {
    message = "blocked by collision: clearance not measured yet";
  }
  emitEvent(SessionEvent::Kind::CollisionBlocked, StopReason::StopCommand, message);
}

void Session::adoptCollisionStop() {
  // After a collision stop the commanded state is the robot's: once it rests, the targets take
  // the setpoint where it stopped, so the ghost, the robot panel and the next joint edit start
  // from there, the generator settles (the motion reads idle, not moving) and nothing keeps
  // pressing towards the obstacle. A hold goes on from there; a replay's stream is its own.
  if (!m_adopt_collision_stop) return;
  RobotState state;
  if (!robotState(state) || state.commanded.size() != m_kinematics.dof()) return;
  if (state.velocity.size() == state.commanded.size() &&
      state.velocity.cwiseAbs().maxCoeff() > 1e-3)
    return;  // still braking
  m_adopt_collision_stop = false;
  const JointVector stopped_at = m_kinematics.clampToLimits(state.commanded);
  m_guidance->syncJoints(stopped_at);
  const bool replaying = m_controller && *m_controller == kReplayInput;
  if (!m_holding && !replaying && m_link) m_link->setTarget(stopped_at);
}

// --- Operator protection ---------------------------------------------------------------------

void Session::trackOperator(OperatorPart part, const std::optional<Eigen::Vector3d>& p_world) {
  TrackedPart& tracked = m_operator_parts[static_cast<std::size_t>(part)];
  tracked.p_world = p_world && p_world->allFinite() ? p_world : std::nullopt;
  tracked.time_s = m_clock->now_s();
  m_operator_seen = m_operator_seen || tracked.p_world.has_value();
  updateOperator();
}

void Session::updateOperator() {
  const OperatorProtectionSettings& settings = m_settings.operator_protection;
  const double now = m_clock->now_s();
  std::array<std::optional<Eigen::Vector3d>, 3> fresh;
  bool any = false;
  for (std::size_t i = 0; i < fresh.size(); ++i) {
    const TrackedPart& part = m_operator_parts[i];
    if (part.p_world && now - part.time_s <= settings.stale_s) fresh[i] = part.p_world;
    any = any || fresh[i].has_value();
  }
  OperatorObstacles obstacles;
  obstacles.head_radius_m = settings.head_radius_m;
  obstacles.body_radius_m = settings.body_radius_m;
  obstacles.hand_radius_m = settings.hand_radius_m;
  const bool headset_guides = m_controller && m_controller->kind == InputKind::Headset;
  obstacles.band = headset_guides ? settings.guidance : settings.remote;
  obstacles.exempt_frame = headset_guides && m_holding ? m_guidance->heldFrame() : -1;
  const bool placed = m_placement != Placement::None && m_placement != Placement::Stale;
  if (any && !placed && !m_operator_unprotected_said) {
    m_operator_unprotected_said = true;
    emitEvent(SessionEvent::Kind::OperatorUnprotected, StopReason::StopCommand,
              m_placement == Placement::Stale
                  ? "the operator is not protected: the headset's world frame was reset, so "
                    "their head and hands cannot be placed around the robot until it is "
                    "registered or placed again"
                  : "the operator is not protected: the robot has no place in the headset's "
                    "world yet, so their head and hands cannot be placed around it (accept a "
                    "registration or place the robot)");
  }
  if (placed) {
    m_operator_unprotected_said = false;
    const Eigen::Isometry3d T_base_world = m_T_world_base.inverse();
    const auto toBase = [&T_base_world](const std::optional<Eigen::Vector3d>& p) {
      return p ? std::optional<Eigen::Vector3d>(T_base_world * *p) : std::nullopt;
    };
    const auto& head = fresh[static_cast<std::size_t>(OperatorPart::Head)];
    obstacles.head = toBase(head);
    if (head) {
      // The body: a vertical capsule from just below the head sphere down to the floor.
      const double r = settings.body_radius_m;
      const double top_z = head->z() - settings.head_radius_m - r;
      const double bottom_z = settings.floor_z_world_m + r;
      if (r > 0.0 && top_z >= bottom_z) {
        obstacles.body_top = T_base_world * Eigen::Vector3d(head->x(), head->y(), top_z);
        obstacles.body_bottom = T_base_world * Eigen::Vector3d(head->x(), head->y(), bottom_z);
      }
    }
    obstacles.left_hand = toBase(fresh[static_cast<std::size_t>(OperatorPart::LeftHand)]);
    obstacles.right_hand = toBase(fresh[static_cast<std::size_t>(OperatorPart::RightHand)]);
  }
  m_operator = obstacles;
  if (m_collision) m_collision->setOperator(m_operator);
}

// --- Placement --------------------------------------------------------------------------------

void Session::acceptRegistration(const Eigen::Isometry3d& T_world_base, const std::string& quality,
                                 const PlacementBound& bound) {
  m_T_world_base = T_world_base;
  m_placement = Placement::Registered;
  m_registration_quality = quality;
  m_placement_bound = bound;
  m_last_drift.reset();
  emitPlacementChanged();
}

void Session::placeManually(const Eigen::Isometry3d& T_world_base) {
  m_T_world_base = T_world_base;
  m_placement = Placement::Manual;
  m_registration_quality.clear();
  m_placement_bound = {};
  m_last_drift.reset();
  emitPlacementChanged();
}

void Session::restoreRegistration(const Eigen::Isometry3d& T_world_base, const std::string& quality,
                                  const PlacementBound& bound) {
  m_T_world_base = T_world_base;
  m_placement = Placement::Unverified;
  m_registration_quality = quality;
  m_placement_bound = bound;
  m_last_drift.reset();
  emitPlacementChanged();
}

void Session::worldReset(const std::string& why) {
  ++m_counters.world_resets;
  stop(StopReason::WorldReset);
  if (m_placement == Placement::None || m_placement == Placement::Stale) return;
  m_placement = Placement::Stale;
  m_stale_reason = why;
  m_stale_cause = StopReason::WorldReset;
  emitPlacementChanged();
}

void Session::noteDrift(const DriftFigure& figure, const std::string& summary) {
  if (m_placement != Placement::Registered) return;
  m_last_drift = figure;
  emitEvent(SessionEvent::Kind::DriftChecked, StopReason::Drift, summary);
  if (!figure.drifted) return;
  ++m_counters.drift_stops;
  stop(StopReason::Drift);
  m_placement = Placement::Stale;
  m_stale_reason = summary;
  m_stale_cause = StopReason::Drift;
  emitPlacementChanged();
}

void Session::setT_world_base(const Eigen::Isometry3d& T) {
  if (T.isApprox(m_T_world_base, 1e-12)) return;
  m_placement = Placement::None;
  m_registration_quality.clear();
  m_placement_bound = {};
  m_last_drift.reset();
  m_T_world_base = T;
  emitPlacementChanged();
}

void Session::emitPlacementChanged() {
  ++m_placement_generation;
  emitEvent(SessionEvent::Kind::PlacementChanged, StopReason::StopCommand,
            placementName(m_placement));
}

std::string Session::worldInputRefusal() const {
  if (!m_link || m_link->simulated()) return {};
  switch (m_placement) {
    case Placement::Registered:
    case Placement::Manual:
      return {};
    case Placement::Stale:
      if (m_stale_cause == StopReason::Drift)
        return "the registration is stale (" + m_stale_reason +
               "): accept a new registration, or place the robot by hand, before headset input "
               "moves the real robot";
      return "the headset's world frame was reset (" + m_stale_reason +
             "): register and accept again, or place the robot by hand, before headset input "
             "moves the real robot";
    case Placement::Unverified:
      return "the registration restored from the cell file is unverified (the headset's world "
             "frame is new every session): register and accept again, or place the robot by "
             "hand, before headset input moves the real robot";
    case Placement::None:
      break;
  }
  return "the robot is not referenced yet: accept a registration, or place the robot by hand "
         "(--world-base or manual placement), before headset input moves the real robot";
}

// --- Recording --------------------------------------------------------------------------------

bool Session::startRecording(const RecorderSettings& settings, std::string& error) {
  if (const Result<void> valid = validateRecorderSettings(settings); !valid) {
    error = valid.error().text();
    return false;
  }
  m_recorder = std::make_unique<TrajectoryRecorder>(m_kinematics, settings);
  RobotState state;
  if (robotState(state)) m_recorder->addState(state);
  return true;
}

std::optional<Trajectory> Session::stopRecording() {
  if (!m_recorder) return std::nullopt;
  RobotState state;
  if (robotState(state)) m_recorder->addState(state);
  Trajectory taught = m_recorder->finish();
  m_recorder.reset();
  return taught;
}

std::size_t Session::recordedWaypoints() const {
  return m_recorder ? m_recorder->trajectory().size() : 0;
}

// --- State ------------------------------------------------------------------------------------

bool Session::settled() const {
  if (!m_link) return true;
  RobotState state;
  if (m_link->status().moving || !robotState(state)) return false;
  return state.velocity.cwiseAbs().maxCoeff() < 1e-3 &&
         (state.position - state.commanded).cwiseAbs().maxCoeff() < 1e-4;
}

MotionState Session::motionState() const {
  if (!m_link) return MotionState::Idle;
  const LinkStatus status = m_link->status();
  if (isDown(status.state)) return MotionState::Fault;
  if (!status.moving) return MotionState::Idle;
  return m_stopping ? MotionState::Stopping : MotionState::Moving;
}

std::vector<SessionEvent> Session::takeEvents() {
  std::vector<SessionEvent> events;
  events.swap(m_events);
  return events;
}

void Session::emitEvent(SessionEvent::Kind kind, StopReason reason, std::string message) {
  constexpr std::size_t kMaxPending = 1000;  // a driver that never reads does not grow us
  if (m_events.size() >= kMaxPending) m_events.erase(m_events.begin());
  m_events.push_back(SessionEvent{m_clock->now_s(), kind, reason, std::move(message)});
}

void Session::forwardTargets() {
  if (!m_link) return;
  JointVector q = m_guidance->joints();
  RobotState state;
  if (m_settings.leash_s > 0.0 && robotState(state) && state.commanded.size() == q.size()) {
    bool held_back = false;
    for (int i = 0; i < q.size(); ++i) {
      const double lead = m_settings.leash_s * m_limits.max_velocity[i] * m_velocity_scale;
      const double leashed = std::clamp(q[i], state.commanded[i] - lead, state.commanded[i] + lead);
      held_back = held_back || leashed != q[i];
      q[i] = leashed;
    }
    // As the limit clamp passes a push on: the next frame continues from the held-back target.
    if (held_back) m_guidance->syncJoints(q);
  }
  m_link->setTarget(q);
}

bool Session::syncGuidanceToRobot() {
  // The generator's setpoint, not the lagging measurement: that is where motion continues from.
  RobotState state;
  if (!robotState(state)) return false;
  const JointVector& q =
      state.commanded.size() == m_kinematics.dof() ? state.commanded : state.position;
  if (q.size() != m_kinematics.dof()) return false;
  m_guidance->reset(m_kinematics.clampToLimits(q));
  return true;
}

}  // namespace hg
