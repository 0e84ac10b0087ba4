#include "core/session/session_link.hpp"

#include "core/kinematics/kinematic_model.hpp"

namespace hg {

SessionLink::SessionLink(SessionLinkContext context)
    : m_context(std::move(context)), m_tcp_cap_mps(m_context.tcp_cap_mps) {}

SessionLink::~SessionLink() = default;

bool SessionLink::robotState(RobotState& out) const {
  const RobotLink* link = get();
  return link && link->latestState(out) && out.valid;
}

bool SessionLink::awaitingJoints() const {
  RobotState state;
  return hasLink() && !robotState(state);
}

LinkState SessionLink::robotLinkState() const {
  if (!hasLink()) return LinkState::Disconnected;
  const LinkState state = get()->status().state;
  if (state == LinkState::Connected && awaitingJoints()) return LinkState::Waiting;
  return state;
}

bool SessionLink::settled() const {
  if (!hasLink()) return true;
  RobotState state;
  if (get()->status().moving || !robotState(state)) return false;
  return state.velocity.cwiseAbs().maxCoeff() < 1e-3 &&
         (state.position - state.commanded).cwiseAbs().maxCoeff() < 1e-4;
}

MotionState SessionLink::motionState() const {
  if (!hasLink()) return MotionState::Idle;
  const LinkStatus status = get()->status();
  if (status.state == LinkState::Lost || status.state == LinkState::Fault)
    return MotionState::Fault;
  if (!status.moving) return MotionState::Idle;
  return m_context.slot.stopping ? MotionState::Stopping : MotionState::Moving;
}

void SessionLink::setVelocityScale(double scale) {
  if (!(scale > 0.0 && scale <= 1.0)) return;
  m_velocity_scale = scale;
  if (RobotLink* link = limited()) link->setVelocityScale(scale);
}

void SessionLink::setTcpSpeedCap(double cap_mps) {
  if (cap_mps != cap_mps) return;  // NaN
  m_tcp_cap_mps = cap_mps;
  if (RobotLink* link = limited()) link->setTcpSpeedCap(cap_mps);
}

bool SessionLink::syncGuidanceToRobot() {
  // The generator's setpoint, not the lagging measurement: that is where motion continues from.
  RobotState state;
  if (!robotState(state)) return false;
  const KinematicModel& kinematics = m_context.kinematics();
  const JointVector& q =
      state.commanded.size() == kinematics.dof() ? state.commanded : state.position;
  if (q.size() != kinematics.dof()) return false;
  m_context.reset_guidance(kinematics.clampToLimits(q));
  return true;
}

Result<void> SessionLink::startRecording(const RecorderSettings& settings) {
  if (Result<void> valid = validateRecorderSettings(settings); !valid) return valid;
  m_recorder = std::make_unique<TrajectoryRecorder>(m_context.kinematics(), settings);
  RobotState state;
  if (robotState(state)) m_recorder->addState(state);
  return ok();
}

void SessionLink::feedRecording() {
  RobotState state;
  if (m_recorder && robotState(state)) m_recorder->addState(state);
}

std::optional<Trajectory> SessionLink::stopRecording() {
  if (!m_recorder) return std::nullopt;
  RobotState state;
  if (robotState(state)) m_recorder->addState(state);
  Trajectory taught = m_recorder->finish();
  m_recorder.reset();
  return taught;
}

std::size_t SessionLink::recordedWaypoints() const {
  return m_recorder ? m_recorder->trajectory().size() : 0;
}

}  // namespace hg
