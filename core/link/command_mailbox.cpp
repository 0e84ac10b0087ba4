#include "core/link/command_mailbox.hpp"

#include "core/motion/motion_controller.hpp"

namespace hg {

CommandMailbox::CommandMailbox(double tcp_speed_cap_mps) {
  m_posted.tcp_speed_cap_mps = tcp_speed_cap_mps;
  m_delivered = m_posted;
}

void CommandMailbox::postTarget(const JointVector& target, double arrival_s) {
  const std::lock_guard lock(m_mutex);
  m_posted.target = target;
  m_posted.target_arrival_s = arrival_s;
  m_posted.target_event = ++m_posted.events;
}

void CommandMailbox::postStop() {
  const std::lock_guard lock(m_mutex);
  m_posted.stop_event = ++m_posted.events;
}

void CommandMailbox::postVelocityScale(double scale) {
  const std::lock_guard lock(m_mutex);
  m_posted.velocity_scale = scale;
  ++m_posted.events;
}

void CommandMailbox::postTcpSpeedCap(double cap_mps) {
  const std::lock_guard lock(m_mutex);
  m_posted.tcp_speed_cap_mps = cap_mps;
  ++m_posted.events;
}

bool CommandMailbox::deliver(MotionController& controller, const JointVector& lower,
                             const JointVector& upper) {
  m_delivered_stop = false;
  m_delivered_target = false;
  m_delivered_arrival_s = 0.0;
  {
    const std::unique_lock lock(m_mutex, std::try_to_lock);
    if (!lock.owns_lock() || m_posted.events == m_delivered.events) return false;
    m_snapshot = m_posted;
  }
  const Commands& now = m_snapshot;
  if (now.velocity_scale != m_delivered.velocity_scale)
    controller.setVelocityScale(now.velocity_scale);
  if (now.tcp_speed_cap_mps != m_delivered.tcp_speed_cap_mps)
    controller.setTcpSpeedCap(now.tcp_speed_cap_mps);
  const bool new_target = now.target_event > m_delivered.target_event;
  const bool new_stop = now.stop_event > m_delivered.stop_event;
  m_delivered_stop = new_stop;
  m_delivered_target = new_target;
  if (new_target) m_delivered_arrival_s = now.target_arrival_s;
  bool clamped = false;
  auto applyTarget = [&] {
    JointVector target = now.target;
    if (lower.size() == target.size() && upper.size() == target.size()) {
      const JointVector inside = target.cwiseMax(lower).cwiseMin(upper);
      clamped = inside != target;
      target = inside;
    }
    controller.setTarget(target);
  };
  // Replay in posting order: a stop after the target wins, a target after the stop resumes.
  if (new_target && new_stop && now.stop_event < now.target_event) {
    controller.requestStop();
    applyTarget();
  } else {
    if (new_target) applyTarget();
    if (new_stop) controller.requestStop();
  }
  m_delivered = now;
  return clamped;
}

void CommandMailbox::discardPending() {
  const std::lock_guard lock(m_mutex);
  const double scale = m_delivered.velocity_scale, cap = m_delivered.tcp_speed_cap_mps;
  m_delivered = m_posted;
  // Scale and cap still have to reach the controller if they changed meanwhile.
  m_delivered.velocity_scale = scale;
  m_delivered.tcp_speed_cap_mps = cap;
  if (m_posted.velocity_scale != scale || m_posted.tcp_speed_cap_mps != cap) --m_delivered.events;
}

}  // namespace hg
