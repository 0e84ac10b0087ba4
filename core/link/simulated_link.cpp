#include "core/link/simulated_link.hpp"

#include "core/common/error.hpp"

namespace hg {
namespace {

JointVector initialJoints(const KinematicModel& model, const JointVector& requested) {
  if (requested.size() == 0) return model.clampToLimits(Eigen::VectorXd::Zero(model.dof()));
  if (requested.size() != model.dof())
    throw LoadError("", 0, "simulated link",
                    "initial_joints has " + std::to_string(requested.size()) +
                        " values, the robot has " + std::to_string(model.dof()) + " joints");
  if (!model.withinLimits(Eigen::VectorXd(requested)))
    throw LoadError("", 0, "simulated link", "initial_joints lie outside the joint limits");
  return requested;
}

}  // namespace

SimulatedLink::SimulatedLink(const KinematicModel& model, const SimulatedLinkSettings& settings)
    : CyclicLink(model, settings.motion, settings.real_time ? "hg-sim" : nullptr),
      m_settings(settings),
      m_response(settings.natural_frequency_hz, settings.damping_ratio, settings.motion.cycle_s),
      m_timer(settings.motion.cycle_s),
      m_position(initialJoints(model, settings.initial_joints)) {
  m_response.reset(m_position);
}

SimulatedLink::~SimulatedLink() { disconnect(); }

Result<void> SimulatedLink::open() {
  // The arm is at rest where the last session left it; pending commands are forgotten.
  motion().restart(m_position);
  m_response.reset(m_position);
  m_steps = 0;
  m_last_status = MotionStatus::Reached;
  m_state.stamp_s = 0.0;
  m_state.position = m_position;
  m_state.velocity.setZero(m_position.size());
  m_state.commanded = m_position;
  m_state.valid = true;
  publish(m_state, /*may_wait=*/true);
  publishState(LinkState::Connected, "");
  m_timer.start();
  return ok();
}

CycleOutcome SimulatedLink::exchange() {
  CycleOutcome outcome;
  if (m_settings.real_time) {
    const CycleTimer::Tick tick = m_timer.wait();
    outcome.timed = true;
    outcome.began = tick.deadline;
    outcome.missed = tick.missed;
  }
  // One cycle: commands in, one generator step, the joints' response, the state out.
  m_last_status = motion().advance().status;
  m_response.step(motion().controller().position());
  m_response.clamp(motion().limits().lower, motion().limits().upper);
  ++m_steps;
  m_position = m_response.position();
  outcome.counted = true;
  m_state.stamp_s = static_cast<double>(m_steps) * m_settings.motion.cycle_s;
  m_state.position = m_response.position();
  m_state.velocity = m_response.velocity();
  m_state.commanded = motion().controller().position();
  publish(m_state, /*may_wait=*/!m_settings.real_time);
  return outcome;
}

MotionStatus SimulatedLink::step() {
  if (m_settings.real_time || linkState() != LinkState::Connected) return m_last_status;
  cycleOnce();
  return m_last_status;
}

}  // namespace hg
