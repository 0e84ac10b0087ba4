#pragma once
/// The one-controller arbiter of a Session ("One controller", session.hpp): who controls the
/// robot, whether that input holds it now, and a trajectory replay's turn at control. The
/// Session's inputs ask it before anything moves; its state changes are Control events.
///
/// Why a ControlState: drivers reach this part through Session::control(), and a hold is the
/// Session's to begin and end (its admission checks, its smooth stop, the watchdog). So the
/// Session owns the state and writes the hold; this part writes only who controls, and reaches
/// the rest through its context (the event queue, the Session's end of a hold, the link a
/// replay streams to). Built alone (a test) it is given plain functions.
///
/// Threading: the session's owner thread, like the Session.

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "core/common/result.hpp"
#include "core/session/session_types.hpp"

namespace hg {

class ClearanceFeed;
class RobotLink;
class SessionEvents;
struct MotionLimits;
struct ReplaySettings;

/// Who controls and the hold in progress; the Session owns it and begins and ends the holds.
struct ControlState {
  std::optional<InputId> controller;
  bool persistent = false;      ///< kept until releaseControl() (a headset connection)
  bool holding = false;         ///< the controller holds the robot now
  bool streaming_hold = false;  ///< the hold comes from a streaming input (watchdog applies)
  double last_input_s = 0.0;    ///< the controller's last frame, on the session's clock

  bool controls(InputId who) const { return controller && *controller == who; }
  /// "<controller> holds the robot" (or "an input …"), the refusal while a hold runs.
  std::string holderHoldsTheRobot() const;
};

/// What the arbiter tells and asks the Session, and what a replay starts from.
struct SessionControlContext {
  ControlState& state;
  SessionEvents& events;                     ///< ControlAcquired, ControlReleased
  std::function<void(StopReason)> end_hold;  ///< a smooth stop of the hold in progress
  /// The link a replay streams to; null without one.
  std::function<RobotLink*()> replay_link;
  /// Whether the robot may be moved now: refused before it reported its joints or while motion
  /// is held.
  std::function<Result<void>()> robot_ready;
  std::function<void()> sync_guidance;          ///< the guidance targets take the robot's setpoint
  std::function<const MotionLimits&()> limits;  ///< the generator's limits of the robot now
  std::shared_ptr<ClearanceFeed> clearance;     ///< the collision feed a replay slows on
};

class SessionControl {
 public:
  explicit SessionControl(SessionControlContext context) : m_context(std::move(context)) {}
  SessionControl(const SessionControl&) = delete;
  SessionControl& operator=(const SessionControl&) = delete;

  /// Makes `who` the controller. Refused ("headset 1 has control") while another input
  /// controls. `persistent`: kept until releaseControl() (a headset connection); otherwise
  /// given back on the next release of the hold (the mouse, a track).
  Result<void> acquireControl(InputId who, bool persistent);
  /// Gives control back; a hold in progress ends with a smooth stop (`reason`).
  void releaseControl(InputId who, StopReason reason = StopReason::Released);
  std::optional<InputId> controller() const { return state().controller; }
  bool holding() const { return state().holding; }
  /// `who` is the controller.
  bool controls(InputId who) const { return state().controls(who); }

  /// The link for a trajectory replay (core/trajectory/replay.hpp), which streams joint-space
  /// setpoints through the link's own generator and so needs no registration; stop() still
  /// ends it (requestStop() ends a stream). The replay takes control as kReplayInput: while it
  /// runs, held frames of every other input and joint commands are refused ("replay has
  /// control"). Refused (kind Unavailable or Refused, the text as the user reads it) when there
  /// is no link, the robot has not reported its joints yet, motion is held, or another input
  /// has control.
  Result<RobotLink*> beginReplay();
  /// Gives control back after a replay; the guidance targets take the robot's setpoint.
  void endReplay();
  /// What every replay on this session starts from (drivers set the speeds): the path-rate
  /// bounds of the generator's limits with the retime's margin, and the collision feed, so the
  /// replay slows and stops along its path for the operator and resumes once they step back.
  ReplaySettings replaySettings() const;

 private:
  const ControlState& state() const { return m_context.state; }

  SessionControlContext m_context;
};

}  // namespace hg
