#include "core/session/session.hpp"

namespace hg {

Session::Session(const SessionSettings& settings)
    : m_settings(settings),
      m_model(loadRobotModel(settings.model_file, settings.model)),
      m_chain(findChain(m_model, settings.base_link, settings.tip_link)),
      m_kinematics(KinematicModel::build(m_model, m_chain)),
      m_guidance(std::make_unique<GuidanceEngine>(m_model, m_kinematics, settings.guidance)) {}

Session::~Session() { detachLink(); }

bool Session::attachLink(std::unique_ptr<RobotLink> link, std::string& error) {
  detachLink();
  if (!link->connect(error)) return false;
  m_link = std::move(link);
  m_link->setTcpSpeedCap(m_settings.motion.tcp_speed_cap_mps);
  syncGuidanceToRobot();
  return true;
}

void Session::detachLink() {
  if (!m_link) return;
  m_link->requestStop();
  m_link->disconnect();
  m_link.reset();
}

void Session::forwardTargets() {
  if (m_link) m_link->setTarget(m_guidance->joints());
}

GuidanceOutput Session::handFrameInBase(const HandFrame& frame) {
  // After a stop the robot halted short of the old targets: the next hold starts from there.
  if (m_resync_on_next_hold && frame.hold) {
    syncGuidanceToRobot();
    m_resync_on_next_hold = false;
  }
  const GuidanceOutput out = m_guidance->processHand(frame);
  if (out.moved) forwardTargets();
  return out;
}

GuidanceOutput Session::handFrameInWorld(const HandFrame& frame) {
  HandFrame in_base = frame;
  in_base.position = m_T_world_base.inverse() * frame.position;
  return handFrameInBase(in_base);
}

EndEffectorDragResult Session::dragEndEffector(const Eigen::Isometry3d& T_base_target) {
  if (m_resync_on_next_hold) {
    syncGuidanceToRobot();
    m_resync_on_next_hold = false;
  }
  const EndEffectorDragResult result = m_guidance->dragEndEffector(T_base_target);
  forwardTargets();
  return result;
}

bool Session::commandJoints(const JointVector& q) {
  if (!m_kinematics.withinLimits(q)) return false;
  m_guidance->reset(q);
  if (!m_link) return true;
  return m_link->setTarget(q);
}

void Session::release() { m_guidance->release(); }

void Session::inputLost() { stop(); }

void Session::stop() {
  m_guidance->release();
  if (m_link) m_link->requestStop();
  m_resync_on_next_hold = true;
}

void Session::syncGuidanceToRobot() {
  // The generator's setpoint, not the lagging measurement: that is where motion continues from.
  RobotState state;
  if (!m_link || !m_link->latestState(state) || !state.valid) return;
  const JointVector& q =
      state.commanded.size() == m_kinematics.dof() ? state.commanded : state.position;
  if (q.size() == m_kinematics.dof()) m_guidance->reset(m_kinematics.clampToLimits(q));
}

}  // namespace hg
