#pragma once
/// The one-controller arbiter of a Session ("One controller", session.hpp): who controls the
/// robot, whether that input holds it now, and a trajectory replay's turn at control. The
/// Session's inputs ask it before anything moves; its state changes are Control events.
///
/// Threading: the session's owner thread, like the Session.

#include <optional>
#include <string>

#include "core/common/result.hpp"
#include "core/session/session_types.hpp"

namespace hg {

class RobotLink;
class Session;
struct ReplaySettings;

class SessionControl {
 public:
  /// `session` owns the arbiter (its events, the hold's stop, the link a replay streams to).
  explicit SessionControl(Session& session) : m_session(session) {}
  SessionControl(const SessionControl&) = delete;
  SessionControl& operator=(const SessionControl&) = delete;

  /// Makes `who` the controller. Refused ("headset 1 has control") while another input
  /// controls. `persistent`: kept until releaseControl() (a headset connection); otherwise
  /// given back on the next release of the hold (the mouse, a track).
  Result<void> acquireControl(InputId who, bool persistent);
  /// Gives control back; a hold in progress ends with a smooth stop (`reason`).
  void releaseControl(InputId who, StopReason reason = StopReason::Released);
  std::optional<InputId> controller() const { return m_controller; }
  bool holding() const { return m_holding; }

  /// The link for a trajectory replay (core/trajectory/replay.hpp), which streams joint-space
  /// setpoints through the link's own generator and so needs no registration; stop() still
  /// ends it (requestStop() ends a stream). The replay takes control as kReplayInput: while it
  /// runs, held frames of every other input and joint commands are refused ("replay has
  /// control"). Null with `why` when there is no link, the robot has not reported its joints
  /// yet, motion is held, or another input has control.
  RobotLink* beginReplay(std::string& why);
  /// Gives control back after a replay; the guidance targets take the robot's setpoint.
  void endReplay();
  /// What every replay on this session starts from (drivers set the speeds): the path-rate
  /// bounds of the generator's limits with the retime's margin, and the collision feed, so the
  /// replay slows and stops along its path for the operator and resumes once they step back.
  ReplaySettings replaySettings() const;

 private:
  friend class Session;
  bool controls(InputId who) const { return m_controller && *m_controller == who; }

  Session& m_session;
  std::optional<InputId> m_controller;
  bool m_persistent = false;
  bool m_holding = false;
  bool m_streaming_hold = false;  ///< the hold comes from a streaming input (watchdog applies)
  double m_last_input_s = 0.0;
};

}  // namespace hg
