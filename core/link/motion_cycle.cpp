#include "core/link/motion_cycle.hpp"

namespace hg {

MotionCycle::MotionCycle(const KinematicModel& model, const MotionSettings& motion)
    : m_limits(MotionLimits::fromModel(model, motion)),
      m_controller(model, m_limits, motion),
      m_mailbox(motion.tcp_speed_cap_mps),
      m_cycle_s(motion.cycle_s) {}

void MotionCycle::restart(const JointVector& position) {
  m_controller.reset(position);
  m_mailbox.discardPending();
  m_source.end({FollowResult::LinkRestarted, -1});
  m_moving.store(false, std::memory_order_relaxed);
}

MotionStep MotionCycle::advance() { return advanceWithin(m_limits.lower, m_limits.upper, {}, {}); }

MotionStep MotionCycle::advance(const JointVector& lower, const JointVector& upper) {
  return advanceWithin(lower, upper, lower, upper);
}

MotionStep MotionCycle::advanceWithin(const JointVector& target_lower,
                                      const JointVector& target_upper,
                                      const JointVector& stream_lower,
                                      const JointVector& stream_upper) {
  MotionStep step;
  step.clamped_target = m_mailbox.deliver(m_controller, target_lower, target_upper);
  if (m_mailbox.deliveredTarget()) m_arrival_s = m_mailbox.deliveredArrival();
  if (m_source.cycle(m_controller, m_cycle_s, m_mailbox.deliveredStop(), stream_lower,
                     stream_upper))
    step.status = settle(m_controller.status());
  else
    step.status = settle(m_controller.step());
  return step;
}

MotionStep MotionCycle::resend(const JointVector& lower, const JointVector& upper) {
  MotionStep step;
  step.clamped_target = m_mailbox.deliver(m_controller, lower, upper);
  if (m_mailbox.deliveredTarget()) m_arrival_s = m_mailbox.deliveredArrival();
  step.status = settle(m_controller.status());
  return step;
}

void MotionCycle::brake() {
  m_controller.requestStop();
  m_source.end({FollowResult::StopRequested, -1});
}

MotionStatus MotionCycle::coast() { return settle(m_controller.step()); }

MotionStatus MotionCycle::settle(MotionStatus status) {
  m_peaks.record(m_controller);
  m_moving.store(status == MotionStatus::Moving || status == MotionStatus::Stopping,
                 std::memory_order_relaxed);
  return status;
}

}  // namespace hg
