#include "core/guidance/guidance_engine.hpp"

#include "core/common/error.hpp"

namespace hg {
namespace {

std::optional<OpwSolver> opwFor(const RobotModel& robot, const KinematicModel& kinematics) {
  if (!robot.opw) return std::nullopt;
  return OpwSolver::create(kinematics, *robot.opw);
}

}  // namespace

GuidanceEngine::GuidanceEngine(const RobotModel& robot, const KinematicModel& kinematics,
                               const GuidanceSettings& settings)
    : m_model(kinematics),
      m_settings(settings),
      m_zones(robot, kinematics, settings.zone_factor),
      m_filter(settings.filter),
      m_drag(kinematics, opwFor(robot, kinematics), settings.drag),
      m_data(kinematics) {
  if (kinematics.dof() > kMaxJoints)
    throw LoadError(robot.source_file.string(), 0, "chain",
                    "guidance supports at most " + std::to_string(kMaxJoints) +
                        " movable joints, the chain has " + std::to_string(kinematics.dof()));
  reset(kinematics.clampToLimits(Eigen::VectorXd::Zero(kinematics.dof())));
}

void GuidanceEngine::reset(const JointVector& q) {
  m_q = q;
  forwardKinematics(m_model, m_data, m_q);
  release();
}

void GuidanceEngine::syncJoints(const JointVector& q) {
  if (q.size() != m_q.size()) return;
  m_q = q;
  forwardKinematics(m_model, m_data, m_q);
}

void GuidanceEngine::release() {
  m_held = -1;
  m_has_previous = false;
  m_filter.reset();
}

void GuidanceEngine::setGain(double gain) {
  if (std::isfinite(gain)) m_settings.push_pull.gain = gain;
}

void GuidanceEngine::setZoneFactor(double factor) {
  m_zones.setZoneFactor(factor);
  m_settings.zone_factor = m_zones.zoneFactor();
}

void GuidanceEngine::setFilterSettings(const HandFilterSettings& filter) {
  m_settings.filter = filter;
  m_filter.setSettings(filter);
}

GuidanceOutput GuidanceEngine::processHand(const HandFrame& frame) {
  GuidanceOutput out;
  if (!frame.hold) {  // motion only while the hand holds
    release();
    return out;
  }
  Eigen::Vector3d hand;
  out.sample = m_filter.filter(frame.time_s, frame.position, hand);
  if (out.sample != HandSample::Accepted) {  // ignored and counted, never turned into motion
    out.held_frame = m_held;
    return out;
  }

  const int link = frame.link_frame >= 0 ? frame.link_frame
                   : m_held >= 0         ? m_held  // hysteresis: a hold stays on its link
                                         : m_zones.hitTest(m_data, hand).frame;
  if (link < 0) {
    release();
    return out;
  }
  // A frame moves the robot only when it and the previous frame are held on the same link.
  if (link != m_held || !m_has_previous) {
    m_held = link;
    m_has_previous = true;
    m_previous = hand;
    out.held_frame = link;
    return out;
  }
  const JointVector before = m_q;
  out.report =
      applyLinkPushPull(m_model, m_data, link, m_previous, hand, m_q, m_settings.push_pull);
  m_previous = hand;
  out.held_frame = link;
  out.moved = m_q != before;
  if (out.moved) forwardKinematics(m_model, m_data, m_q);
  return out;
}

EndEffectorDragResult GuidanceEngine::dragEndEffector(const Eigen::Isometry3d& T_base_target) {
  release();
  return m_drag.step(m_data, T_base_target, m_q);
}

}  // namespace hg
