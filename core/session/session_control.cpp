#include "core/session/session_control.hpp"

#include "core/session/session.hpp"
#include "core/trajectory/replay.hpp"
#include "core/trajectory/retime.hpp"

namespace hg {

Result<void> SessionControl::acquireControl(InputId who, bool persistent) {
  if (m_controller && !(*m_controller == who))
    return fail(ErrorKind::Refused, "", m_controller->name() + " has control");
  const bool changed = !m_controller;
  m_controller = who;
  m_persistent = m_persistent || persistent;
  if (changed)
    m_session.emitEvent(SessionEvent::Kind::ControlAcquired, StopReason::Released, who.name(), who);
  return ok();
}

void SessionControl::releaseControl(InputId who, StopReason reason) {
  if (!controls(who)) return;
  if (m_holding) m_session.endHold(reason);
  m_controller.reset();
  m_persistent = false;
  m_session.emitEvent(SessionEvent::Kind::ControlReleased, reason, who.name(), who);
}

RobotLink* SessionControl::beginReplay(std::string& why) {
  RobotLink* link = m_session.m_link.m_robot_link.get();
  if (!link) {
    why = "there is no robot link";
    return nullptr;
  }
  if (m_holding && !controls(kReplayInput)) {
    why = m_session.holderHoldsTheRobot();
    return nullptr;
  }
  if (m_session.awaitingJoints()) {  // the approach would start from a guess
    why = Session::kNoJointsYet;
    return nullptr;
  }
  if (const std::string& held = m_session.guard().motionHold(); !held.empty()) {
    why = held;
    return nullptr;
  }
  if (const Result<void> acquired = acquireControl(kReplayInput, /*persistent=*/true); !acquired) {
    why = acquired.error().text();
    return nullptr;
  }
  return link;
}

void SessionControl::endReplay() {
  if (!controls(kReplayInput)) return;
  releaseControl(kReplayInput);
  m_session.link().syncGuidanceToRobot();
}

ReplaySettings SessionControl::replaySettings() const {
  ReplaySettings settings;
  // Override changes, pauses and the operator's slow-downs brake along the path within the
  // limits the retime left free.
  settings.path_rates =
      pathStreamRates(m_session.robot().limits(), RetimeSettings{}.transition_margin);
  settings.clearance = m_session.settings().motion.clearance;
  return settings;
}

}  // namespace hg
