#include "core/session/session.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "core/collision/collision_monitor.hpp"
#include "core/session/link_factory.hpp"

namespace hg {
namespace {

bool isDown(LinkState state) { return state == LinkState::Lost || state == LinkState::Fault; }

/// The settings with the collision feed the links and the guard share (made when not given).
SessionSettings withClearanceFeed(SessionSettings settings) {
  if (!settings.motion.clearance) settings.motion.clearance = std::make_shared<ClearanceFeed>();
  return settings;
}

}  // namespace

Session::Session(const SessionSettings& settings)
    : Session(std::make_shared<SessionRobot>(settings), settings) {}

Session::Session(std::shared_ptr<const SessionRobot> robot, const SessionSettings& settings)
    : m_settings(withClearanceFeed(settings)),
      m_clock(settings.clock ? settings.clock : &m_steady_clock),
      m_events(*m_clock),
      m_robot(std::move(robot)),
      m_guidance(std::make_unique<GuidanceEngine>(m_robot->model(), m_robot->kinematics(),
                                                  settings.guidance)),
      m_link(SessionLinkContext{m_link_slot,
                                [this]() -> const KinematicModel& { return m_robot->kinematics(); },
                                [this](const JointVector& q) { m_guidance->reset(q); },
                                settings.motion.tcp_speed_cap_mps}),
      m_control(SessionControlContext{
          m_control_state, m_events, [this](StopReason reason) { endHold(reason); },
          [this] { return m_link_slot.link.get(); }, [this] { return robotReady(); },
          [this] { m_link.syncGuidanceToRobot(); },
          [this]() -> const MotionLimits& { return m_robot->limits(); },
          m_settings.motion.clearance}),
      m_placement(
          m_events,
          [this] {
            const RobotLink* link = m_link.get();
            return link && !link->simulated();
          },
          [this](StopReason reason) { stopFor(reason); }),
      m_guard(
          SessionGuardContext{m_events, m_placement, [this] { return m_control.controller(); },
                              [this] { return m_control.holding() ? m_guidance->heldFrame() : -1; },
                              [this] {
                                if (m_control.holding()) endHold(StopReason::StopCommand);
                              },
                              m_settings.operator_protection, m_settings.motion.clearance}) {
  m_settings.clock = m_clock;
}

Session::~Session() {
  detachLink();
  m_guard.dropCollisionWorld();
}

void Session::stopFor(StopReason reason) {
  if (reason == StopReason::WorldReset) ++m_counters.world_resets;
  if (reason == StopReason::Drift) ++m_counters.drift_stops;
  stop(reason);
}

Result<void> Session::switchRobot(std::shared_ptr<const SessionRobot> robot) {
  if (!robot) return invalid("robot", "there is no robot to switch to");
  if (m_control.controls(kReplayInput))
    return fail(ErrorKind::Refused, "robot",
                "a replay has control: end it before switching the robot");
  if (m_link.recording())
    return fail(ErrorKind::Refused, "robot",
                "a recording is running: stop it before switching the robot (its waypoints are "
                "the current robot's joints)");
  // As a new session starts: nothing moves, nobody controls, no link, no place.
  if (m_control_state.holding || m_link.hasLink()) brake(StopReason::StopCommand);
  if (m_control_state.controller)
    m_control.releaseControl(*m_control_state.controller, StopReason::StopCommand);
  if (m_link.hasLink()) {
    detachLink();
    emitEvent(SessionEvent::Kind::RobotLinkChanged, StopReason::StopCommand,
              std::string(linkStateName(LinkState::Disconnected)) + ": the robot was switched");
  }
  m_link_slot.stopping = false;
  m_guard.dropCollisionWorld();  // its world holds the old robot's links
  m_placement.reset();
  m_robot = std::move(robot);
  m_guidance = std::make_unique<GuidanceEngine>(m_robot->model(), m_robot->kinematics(),
                                                m_settings.guidance);
  m_settings.model_file = m_robot->modelFile();
  m_settings.model = m_robot->loadSettings();
  const RobotModel& model = m_robot->model();
  m_settings.base_link = model.links[m_robot->chain().base_link].name;
  m_settings.tip_link = model.links[m_robot->chain().tip_link].name;
  m_resync_on_next_hold = false;
  m_adopt_collision_stop = false;
  m_collision_stops_seen = m_settings.motion.clearance->stops();
  m_reported_operator_stop = -1;
  m_operator_resume_said = false;
  emitEvent(SessionEvent::Kind::RobotChanged, StopReason::StopCommand, m_robot->describe());
  return ok();
}

// --- The robot link ---------------------------------------------------------------------------

Result<void> Session::attachLink(std::unique_ptr<RobotLink> link) {
  detachLink();
  if (Result<void> connected = link->connect(); !connected) return connected;
  m_link_slot.link = std::move(link);
  ++m_link_slot.epoch;
  m_link_slot.link->setTcpSpeedCap(m_link.tcpSpeedCap());
  m_link_slot.link->setVelocityScale(m_link.velocityScale());
  m_link_slot.last_state = m_link_slot.link->status().state;
  m_link_slot.stopping = false;
  // A controller that has not answered yet (RSI waits for its first packet): the first hold
  // starts from where the robot turns out to be.
  m_resync_on_next_hold = !m_link.syncGuidanceToRobot();
  return ok();
}

void Session::detachLink() {
  RobotLink* link = m_link_slot.link.get();
  if (!link) return;
  if (m_control_state.holding) endHold(StopReason::StopCommand);
  m_control.releaseControl(kReplayInput);  // a replay streams through this link only
  link->requestStop();
  link->disconnect();
  m_link_slot.link.reset();
  m_link_slot.last_state = LinkState::Disconnected;
}

Result<void> Session::robotReady() const {
  // The robot's pose is not known yet: a push or an approach would start from a guess.
  if (m_link.awaitingJoints()) return fail(ErrorKind::Unavailable, "", kNoJointsYet);
  if (!m_guard.motionHold().empty()) return fail(ErrorKind::Refused, "", m_guard.motionHold());
  return ok();
}

// --- Holds ------------------------------------------------------------------------------------

Result<void> Session::admitHeld(InputId who) {
  ControlState& control = m_control_state;
  if (control.controller && !control.controls(who))
    return fail(ErrorKind::Refused, "",
                control.controller->name() + " has control; " + who.name() + " observes");
  const RobotLink* link = m_link.get();
  if (link && isDown(link->status().state))
    return fail(ErrorKind::Unavailable, "",
                std::string("the robot link is ") + linkStateName(link->status().state));
  if (Result<void> ready = robotReady(); !ready) return ready;
  if (!control.controller) (void)m_control.acquireControl(who, /*persistent=*/false);  // free
  if (!control.holding) {
    control.holding = true;
    control.streaming_hold = who.streaming();
    // After a stop the robot halted short of the old targets: this hold starts from there.
    if (m_resync_on_next_hold) {
      m_link.syncGuidanceToRobot();
      m_resync_on_next_hold = false;
    }
  }
  m_link_slot.stopping = false;
  control.last_input_s = m_clock->now_s();
  return ok();
}

void Session::endHold(StopReason reason) {
  ControlState& control = m_control_state;
  control.holding = false;
  m_guidance->release();
  if (m_link_slot.link) m_link_slot.link->requestStop();
  m_link_slot.stopping = true;
  m_resync_on_next_hold = true;
  if (reason == StopReason::Released) ++m_counters.releases;
  if (reason == StopReason::TrackingLost || reason == StopReason::ConnectionLost)
    ++m_counters.input_losses;
  // The input's own doing (it let go, its tracking or connection was lost) names it.
  const bool by_the_input = reason == StopReason::Released || reason == StopReason::TrackingLost ||
                            reason == StopReason::ConnectionLost;
  emitEvent(SessionEvent::Kind::Stopped, reason, stopReasonName(reason),
            by_the_input ? control.controller : std::nullopt);
  if (control.controller && !control.persistent) {
    const InputId who = *control.controller;
    control.controller.reset();
    emitEvent(SessionEvent::Kind::ControlReleased, reason, who.name(), who);
  }
}

// --- Inputs -----------------------------------------------------------------------------------

SessionInput Session::handFrameInBase(InputId who, const HandFrame& frame) {
  SessionInput result;
  const bool from_controller = m_control.controls(who);
  if (!frame.hold) {
    if (from_controller || !m_control_state.controller) {
      if (from_controller) m_control_state.last_input_s = m_clock->now_s();
      if (m_control_state.holding && from_controller) endHold(StopReason::Released);
      result.guidance = m_guidance->processHand(frame);
    }
    return result;
  }
  if (Result<void> admitted = admitHeld(who); !admitted) {
    result.refused = true;
    result.why = admitted.error().text();
    ++m_counters.refused_frames;
    return result;
  }
  // Held back by a collision stop: push from where the robot is, so that backing out moves it.
  const KinematicModel& kinematics = m_robot->kinematics();
  RobotState state;
  if (m_settings.motion.clearance->readVerdict().blocked && m_link.robotState(state) &&
      state.commanded.size() == kinematics.dof())
    m_guidance->syncJoints(kinematics.clampToLimits(state.commanded));
  result.guidance = m_guidance->processHand(frame);
  m_guard.updateOperator();  // the held link is exempt from the operator's pairs at once
  if (result.guidance.moved) forwardTargets();
  return result;
}

SessionInput Session::handFrameInWorld(InputId who, const HandFrame& frame) {
  if (frame.hold) {
    if (std::string why = m_placement.worldInputRefusal(); !why.empty()) {
      ++m_counters.refused_frames;
      return SessionInput{{}, true, std::move(why)};
    }
  }
  HandFrame in_base = frame;
  in_base.position = m_placement.T_world_base().inverse() * frame.position;
  return handFrameInBase(who, in_base);
}

SessionDrag Session::dragInBase(InputId who, const Eigen::Isometry3d& T_base_target, bool hold) {
  SessionDrag result;
  const bool from_controller = m_control.controls(who);
  if (!hold) {
    if (m_control_state.holding && from_controller) endHold(StopReason::Released);
    return result;
  }
  if (Result<void> admitted = admitHeld(who); !admitted) {
    result.refused = true;
    result.why = admitted.error().text();
    ++m_counters.refused_frames;
    return result;
  }
  result.drag = m_guidance->dragEndEffector(T_base_target);
  forwardTargets();
  return result;
}

SessionDrag Session::dragInWorld(InputId who, const Eigen::Isometry3d& T_world_target, bool hold) {
  if (hold) {
    if (std::string why = m_placement.worldInputRefusal(); !why.empty()) {
      ++m_counters.refused_frames;
      return SessionDrag{{}, true, std::move(why)};
    }
  }
  return dragInBase(who, m_placement.T_world_base().inverse() * T_world_target, hold);
}

Result<void> Session::commandJoints(const JointVector& q) {
  if (m_control_state.holding)
    return fail(ErrorKind::Refused, "", m_control_state.holderHoldsTheRobot());
  // One controller: a headset keeps control between its pinches, a replay while it runs.
  if (m_control_state.controller)
    return fail(ErrorKind::Refused, "", m_control_state.controller->name() + " has control");
  const KinematicModel& kinematics = m_robot->kinematics();
  if (q.size() != kinematics.dof() || !kinematics.withinLimits(q))
    return invalid("the joints lie outside the limits");
  // Before the robot reports, a controller drops what it is sent (RSI answers its first packet
  // with the robot where it stands): the next hold must start from the robot, not from q.
  if (Result<void> ready = robotReady(); !ready) return ready;
  m_guidance->reset(q);
  m_resync_on_next_hold = false;
  m_adopt_collision_stop = false;  // the operator's new command wins
  m_link_slot.stopping = false;
  RobotLink* link = m_link_slot.link.get();
  if (link && !link->setTarget(q))
    return fail(ErrorKind::Refused, "", "the robot link refused the target");
  return ok();
}

void Session::release(InputId who, StopReason reason) {
  if (!m_control.controls(who)) return;
  if (m_control_state.holding) endHold(reason);
  if (reason == StopReason::ConnectionLost) m_control.releaseControl(who, reason);
}

void Session::stop(StopReason reason) {
  if (reason == StopReason::StopCommand) ++m_counters.stops;
  brake(reason);
}

void Session::brake(StopReason reason) {
  if (m_control_state.holding) {
    endHold(reason);
    return;
  }
  m_guidance->release();
  if (m_link_slot.link) m_link_slot.link->requestStop();
  m_link_slot.stopping = true;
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
  if (m_control_state.holding && m_control_state.streaming_hold && !grace &&
      now - m_control_state.last_input_s > m_settings.hand_timeout_s)
    release(*m_control_state.controller, StopReason::TrackingLost);
  watchLink();
  m_guard.updateOperator();
  watchCollision();
  m_link.feedRecording();
}

void Session::watchLink() {
  RobotLink* link = m_link_slot.link.get();
  if (!link) return;
  const LinkStatus status = link->status();
  if (m_link_slot.stopping && !status.moving) m_link_slot.stopping = false;
  if (status.state == m_link_slot.last_state) return;
  const bool went_down = isDown(status.state) && !isDown(m_link_slot.last_state);
  if (status.state == LinkState::Connected) ++m_link_slot.epoch;
  m_link_slot.last_state = status.state;
  std::string message = linkStateName(status.state);
  if (!status.message.empty()) message += ": " + status.message;
  emitEvent(SessionEvent::Kind::RobotLinkChanged, StopReason::RobotLinkLost, message);
  if (went_down) {
    ++m_counters.link_losses;
    stop(StopReason::RobotLinkLost);
  }
}

// --- Collision --------------------------------------------------------------------------------

void Session::watchCollision() {
  const ClearanceFeed& feed = *m_settings.motion.clearance;
  const CollisionMonitor* collision = m_guard.collision();
  m_counters.collision_slowdowns = feed.slowdowns();
  const std::uint64_t stops = feed.stops();
  m_counters.collision_stops = stops;
  adoptCollisionStop();
  const ClearanceVerdict verdict = feed.readVerdict();
  if (m_reported_operator_stop >= 0 && !verdict.blocked && !m_operator_resume_said &&
      stops == m_collision_stops_seen && collision) {
    // The operator stepped back: the motion goes on (said once for the stop).
    m_operator_resume_said = true;
    const CollisionWorld& world = collision->world();
    const ClearanceReport latest = collision->latest();  // by value: kept for `closest`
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
  const bool for_operator = collision && collision->world().isOperatorObject(blocked.object_b);
  m_adopt_collision_stop = !for_operator;
  if (for_operator) {
    if (blocked.object_b == m_reported_operator_stop) return;  // the same stop, creeping in
    m_reported_operator_stop = blocked.object_b;
    m_operator_resume_said = false;
  }
  std::string message;
  if (collision && blocked.object_a >= 0) {
    // The clearance measured at the latest query, not the prediction the brake acted on.
    double distance = std::max(blocked.distance_m, 0.0);
    for (const PairClearance& pair : collision->latest().pairs)
      if (pair.object_a == blocked.object_a && pair.object_b == blocked.object_b)
        distance = std::max(pair.distance_m, 0.0);
    message = describeStop(collision->world(), blocked.object_a, blocked.object_b, distance);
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
  const KinematicModel& kinematics = m_robot->kinematics();
  RobotState state;
  if (!m_link.robotState(state) || state.commanded.size() != kinematics.dof()) return;
  if (state.velocity.size() == state.commanded.size() &&
      state.velocity.cwiseAbs().maxCoeff() > 1e-3)
    return;  // still braking
  m_adopt_collision_stop = false;
  const JointVector stopped_at = kinematics.clampToLimits(state.commanded);
  m_guidance->syncJoints(stopped_at);
  const bool replaying = m_control.controls(kReplayInput);
  if (!m_control_state.holding && !replaying && m_link_slot.link)
    m_link_slot.link->setTarget(stopped_at);
}

void Session::forwardTargets() {
  RobotLink* link = m_link_slot.link.get();
  if (!link) return;
  JointVector q = m_guidance->joints();
  const MotionLimits& limits = m_robot->limits();
  RobotState state;
  if (m_settings.leash_s > 0.0 && m_link.robotState(state) && state.commanded.size() == q.size()) {
    bool held_back = false;
    for (int i = 0; i < q.size(); ++i) {
      const double lead = m_settings.leash_s * limits.max_velocity[i] * m_link.velocityScale();
      const double leashed = std::clamp(q[i], state.commanded[i] - lead, state.commanded[i] + lead);
      held_back = held_back || leashed != q[i];
      q[i] = leashed;
    }
    // As the limit clamp passes a push on: the next frame continues from the held-back target.
    if (held_back) m_guidance->syncJoints(q);
  }
  link->setTarget(q);
}

}  // namespace hg
