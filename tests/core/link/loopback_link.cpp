#include "tests/core/link/loopback_link.hpp"

namespace hg::test {

LoopbackLink::LoopbackLink(const KinematicModel& model, const LoopbackLinkSettings& settings)
    : CyclicLink(model, settings.motion, settings.real_time ? "hg-loopback" : nullptr),
      m_settings(settings),
      m_timer(settings.motion.cycle_s) {}

LoopbackLink::~LoopbackLink() { disconnect(); }

Result<void> LoopbackLink::open() {
  const MotionLimits& limits = motion().limits();
  if (m_settings.start.size() != limits.lower.size() ||
      !(m_settings.start.array() >= limits.lower.array()).all() ||
      !(m_settings.start.array() <= limits.upper.array()).all()) {
    return invalid("loopback link", "the start pose must have ", limits.lower.size(),
                   " joints within the joint limits");
  }
  // At rest at the start pose: the generator starts there, earlier commands are void.
  m_drives = m_settings.start;
  motion().restart(m_drives);
  m_state.stamp_s = 0.0;
  m_state.position = m_state.commanded = m_drives;
  m_state.velocity.setZero(m_drives.size());
  m_state.valid = true;
  publish(m_state, /*may_wait=*/true);
  publishState(LinkState::Connected, "");
  m_timer.start();
  return ok();
}

void LoopbackLink::close() {}  // nothing to release: no socket, no ROS node

CycleOutcome LoopbackLink::exchange() {
  CycleOutcome outcome;
  if (m_settings.real_time) {  // the link's clock: its own deadlines
    const CycleTimer::Tick tick = m_timer.wait();
    outcome.timed = true;
    outcome.began = tick.deadline;
    outcome.missed = tick.missed;
  }
  // read: the drives stand where the last command put them.
  const JointVector measured = m_drives;
  // One generator step: the posted targets and stops, or the attached stream's setpoint.
  motion().advance();
  // write: the drives take the new command.
  m_drives = motion().controller().position();

  const double cycle_s = cycleSeconds();
  m_state.velocity = (measured - m_state.position) / cycle_s;
  m_state.position = measured;
  m_state.commanded = m_drives;
  m_state.stamp_s += cycle_s;
  publish(m_state, /*may_wait=*/!m_settings.real_time);
  outcome.counted = true;
  return outcome;
}

void LoopbackLink::step() {
  if (!m_settings.real_time && linkState() == LinkState::Connected) cycleOnce();
}

}  // namespace hg::test
