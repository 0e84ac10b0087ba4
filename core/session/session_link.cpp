#include "core/session/session_link.hpp"

#include "core/session/session.hpp"

namespace hg {

SessionLink::SessionLink(Session& session, double tcp_cap_mps)
    : m_session(session), m_tcp_cap_mps(tcp_cap_mps) {}

SessionLink::~SessionLink() = default;

bool SessionLink::robotState(RobotState& out) const {
  return m_robot_link && m_robot_link->latestState(out) && out.valid;
}

bool SessionLink::awaitingJoints() const {
  RobotState state;
  return m_robot_link && !robotState(state);
}

LinkState SessionLink::robotLinkState() const {
  if (!m_robot_link) return LinkState::Disconnected;
  const LinkState state = m_robot_link->status().state;
  if (state == LinkState::Connected && awaitingJoints()) return LinkState::Waiting;
  return state;
}

bool SessionLink::settled() const {
  if (!m_robot_link) return true;
  RobotState state;
  if (m_robot_link->status().moving || !robotState(state)) return false;
  return state.velocity.cwiseAbs().maxCoeff() < 1e-3 &&
         (state.position - state.commanded).cwiseAbs().maxCoeff() < 1e-4;
}

MotionState SessionLink::motionState() const {
  if (!m_robot_link) return MotionState::Idle;
  const LinkStatus status = m_robot_link->status();
  if (status.state == LinkState::Lost || status.state == LinkState::Fault)
    return MotionState::Fault;
  if (!status.moving) return MotionState::Idle;
  return m_stopping ? MotionState::Stopping : MotionState::Moving;
}

void SessionLink::setVelocityScale(double scale) {
  if (!(scale > 0.0 && scale <= 1.0)) return;
  m_velocity_scale = scale;
  if (m_robot_link) m_robot_link->setVelocityScale(scale);
}

void SessionLink::setTcpSpeedCap(double cap_mps) {
  if (cap_mps != cap_mps) return;  // NaN
  m_tcp_cap_mps = cap_mps;
  if (m_robot_link) m_robot_link->setTcpSpeedCap(cap_mps);
}

bool SessionLink::syncGuidanceToRobot() {
  // The generator's setpoint, not the lagging measurement: that is where motion continues from.
  RobotState state;
  if (!robotState(state)) return false;
  const KinematicModel& kinematics = m_session.robot().kinematics();
  const JointVector& q =
      state.commanded.size() == kinematics.dof() ? state.commanded : state.position;
  if (q.size() != kinematics.dof()) return false;
  m_session.guidance().reset(kinematics.clampToLimits(q));
  return true;
}

Result<void> SessionLink::startRecording(const RecorderSettings& settings) {
  if (Result<void> valid = validateRecorderSettings(settings); !valid) return valid;
  m_recorder = std::make_unique<TrajectoryRecorder>(m_session.robot().kinematics(), settings);
  RobotState state;
  if (robotState(state)) m_recorder->addState(state);
  return ok();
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
