#include "core/session/session_control.hpp"

#include "core/session/session_events.hpp"
#include "core/trajectory/replay.hpp"
#include "core/trajectory/retime.hpp"

namespace hg {

std::string ControlState::holderHoldsTheRobot() const {
  return (controller ? controller->name() : std::string("an input")) + " holds the robot";
}

Result<void> SessionControl::acquireControl(InputId who, bool persistent) {
  ControlState& state = m_context.state;
  if (state.controller && !(*state.controller == who))
    return fail(ErrorKind::Refused, "", state.controller->name() + " has control");
  const bool changed = !state.controller;
  state.controller = who;
  state.persistent = state.persistent || persistent;
  if (changed)
    m_context.events.post(SessionEvent::Kind::ControlAcquired, StopReason::Released, who.name(),
                          who);
  return ok();
}

void SessionControl::releaseControl(InputId who, StopReason reason) {
  ControlState& state = m_context.state;
  if (!state.controls(who)) return;
  if (state.holding) m_context.end_hold(reason);
  state.controller.reset();
  state.persistent = false;
  m_context.events.post(SessionEvent::Kind::ControlReleased, reason, who.name(), who);
}

Result<RobotLink*> SessionControl::beginReplay() {
  RobotLink* link = m_context.replay_link();
  if (!link) return fail(ErrorKind::Unavailable, "", "there is no robot link");
  if (state().holding && !controls(kReplayInput))
    return fail(ErrorKind::Refused, "", state().holderHoldsTheRobot());
  // Before the joints are reported the approach would start from a guess.
  if (const Result<void> ready = m_context.robot_ready(); !ready) return ready.error();
  if (const Result<void> acquired = acquireControl(kReplayInput, /*persistent=*/true); !acquired)
    return acquired.error();
  return link;
}

void SessionControl::endReplay() {
  if (!controls(kReplayInput)) return;
  releaseControl(kReplayInput);
  m_context.sync_guidance();
}

ReplaySettings SessionControl::replaySettings() const {
  ReplaySettings settings;
  // Override changes, pauses and the operator's slow-downs brake along the path within the
  // limits the retime left free.
  settings.path_rates = pathStreamRates(m_context.limits(), RetimeSettings{}.transition_margin);
  settings.clearance = m_context.clearance;
  return settings;
}

}  // namespace hg
