#pragma once
/// A HandGuide session owns the pipeline: the robot model, its kinematics, the guidance engine,
/// the robot link, the registration result T_world_base and the recorder. The desktop app,
/// `handguide-cli serve` and the headset server are thin drivers of one Session, so the safety
/// rules below hold for every one of them and are enforced here only
/// (the headset's view of them: core/headset/PROTOCOL.md, "Safety"):
///
/// - **One controller.** One controlling input at a time (the mouse, one headset, a track, a
///   ROS bridge). The others observe: their hand frames move nothing and are counted refused.
///   A headset takes control for its connection's lifetime; the mouse and a track take it while
///   they hold and give it back on release.
/// - **Enabling.** Motion only while the controller holds.
/// - **Smooth stop** on release, lost tracking (no hand frame for `hand_timeout_s` while holding
///   a streaming input), a lost input connection, a lost robot link, or stop(). The generator
///   brakes on its jerk limits; the next hold starts from where the robot stopped.
/// - **Registration first.** Input in the headset's world frame moves a non-simulated robot only
///   after a registration was accepted or the operator placed the robot by hand (`--world-base`,
///   the app's manual placement). A registration restored from a cell file is *unverified*: it
///   places the hologram, but a headset's world frame is new every session, so it unlocks
///   nothing until it is accepted again. Mouse guidance at the workstation and joint-space or
///   base-frame commands need neither.
/// - **Known robot.** Nothing moves before the robot link has reported the robot's joints: holds,
///   joint commands and replays are refused until then ("the robot link is waiting: …").
/// - **One controller covers joint commands and replays too.** While any input has control (a
///   headset keeps it between pinches), joint commands and replays are refused with the
///   controller's name ("headset 1 has control"), as its held frames are.
/// - **The operator is an obstacle.** The head, body and free hands a headset tracks are posed in
///   the base frame through T_world_base and join the collision world (trackOperator()): the
///   robot slows and stops short of them, with SessionSettings::operator_protection's distances
///   for the mode (a headset guiding, or anything else); a part silent for its `stale_s` leaves.
/// - **The leash.** Hand and drag targets lead the robot's setpoint by at most
///   SessionSettings::leash_s of motion per joint (forwardTargets()).
/// - **Deadman.** A stop starts no later than `hand_timeout_s` plus one tick after the last
///   frame of a streaming hold: the first tick past the timeout stops the robot, unless that
///   tick itself came late (the process was not scheduled, and a frame may still be queued),
///   when the next tick does. Real robot links take `hand_timeout_s` ≤ kMaxRealHandTimeoutS
///   (core/session/session_setup.hpp).
///
/// Every driver that moves a robot (`handguide-cli serve`, `trajectory replay`, `rsi-link`, the
/// desktop app and the headset server inside either) runs its Session through a SessionRunner
/// (session_runner.hpp), which also keeps the collision scene in step with the robot's place.
///
/// Data flow: hand frames (world or base frame) → guidance engine → joint targets → the link's
/// motion generator → robot. tick() (≥ 50 Hz, from the driver's loop or timer) runs the input
/// watchdog, watches the robot link and feeds the recorder.
///
/// The Session composes its parts, each with one job and its own header: the robot it drives
/// (SessionRobot), the link to it (SessionLink), the one-controller arbiter (SessionControl),
/// the placement (PlacementKeeper) and what guards the motion (SessionGuard: collision world,
/// motion hold, the operator). Drivers reach them through robot(), link(), control(),
/// placement() and guard(); the rules between them are enforced here. No part holds the
/// Session: each is given what it needs (the event queue, plain functions, and the LinkSlot and
/// ControlState the Session owns and alone writes: the attached link it commands, the hold it
/// begins and ends), so a driver that reaches a part cannot command the robot past these rules,
/// and each part is built and tested alone (tests/core/session/session_parts_test.cpp).
///
/// Threading: not thread-safe. One owner thread (the GUI thread, the CLI main thread or the
/// server's event loop) calls every method; the link runs its own cycle thread behind the
/// RobotLink contract.

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/collision/operator_obstacles.hpp"
#include "core/guidance/guidance_engine.hpp"
#include "core/link/robot_link.hpp"
#include "core/model/model_loader.hpp"
#include "core/motion/clearance_feed.hpp"
#include "core/motion/motion_controller.hpp"
#include "core/session/placement_keeper.hpp"
#include "core/session/session_clock.hpp"
#include "core/session/session_control.hpp"
#include "core/session/session_events.hpp"
#include "core/session/session_guard.hpp"
#include "core/session/session_link.hpp"
#include "core/session/session_robot.hpp"
#include "core/session/session_types.hpp"

namespace hg {

struct SessionSettings {
  std::filesystem::path model_file;  ///< .urdf or .xacro
  ModelLoadSettings model;
  std::string base_link, tip_link;  ///< empty: root and deepest leaf
  GuidanceSettings guidance;
  /// Generator cycle, limit fractions, TCP cap. The session sets `motion.clearance` (when
  /// null) to its collision feed: links built from settings().motion slow and stop on it.
  MotionSettings motion;
  double hand_timeout_s = 0.1;  ///< streaming input silent this long while holding: tracking lost
  /// The leash: a guidance target leads the generator's setpoint by at most this much motion
  /// at the current velocity limits, per joint, s (0: no leash). What a hand or drag frame
  /// would add beyond it is not applied; the next frame continues from the held-back target,
  /// so a release stops the robot close to where the hologram was let go.
  double leash_s = 0.25;
  /// The operator as obstacles: sizes, staleness, the distances by mode (operator_obstacles.hpp).
  OperatorProtectionSettings operator_protection;
  /// The clock of the safety rules; null: the steady clock. Must outlive the session.
  const SessionClock* clock = nullptr;
};

class Session {
 public:
  /// Drives `robot` (loadSessionRobot(), built from `settings`' model fields) with `settings`.
  Session(std::shared_ptr<const SessionRobot> robot, const SessionSettings& settings);
  /// Loads the robot `settings` names and drives it. Throws LoadError.
  explicit Session(const SessionSettings& settings);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  /// Drives `robot` from now on, as a new Session would: a smooth stop, control given back, the
  /// link detached, the placement reset to None, the guidance engine and the collision world
  /// for the new chain (the runner's scene builds it anew), then a RobotChanged event. Refused
  /// (nothing changes) without a robot, while a replay has control or a recording runs.
  Result<void> switchRobot(std::shared_ptr<const SessionRobot> robot);

  // --- The robot link -------------------------------------------------------------------------
  /// Takes ownership of a robot link (simulated, RSI, ...) and connects it. The link's error
  /// when it cannot start; the session keeps running without a robot. Drivers attach through
  /// SessionRunner::attach(), which builds the link from its spec.
  Result<void> attachLink(std::unique_ptr<RobotLink> link);
  /// Stops and drops the link.
  void detachLink();

  // --- Inputs ---------------------------------------------------------------------------------
  /// Link push/pull for one hand frame in the robot base frame. A held frame from a
  /// non-controller is refused (out.refused) unless nobody controls, when `who` takes transient
  /// control. A release (hold false after a hold) brings the robot to a smooth stop.
  SessionInput handFrameInBase(InputId who, const HandFrame& frame);
  /// The same for a hand frame in the headset's world frame (z up, already converted): uses
  /// T_world_base and obeys "registration first".
  SessionInput handFrameInWorld(InputId who, const HandFrame& frame);
  /// End-effector drag towards a tool pose in the base frame while `hold`; a release stops.
  /// (The input watchdog counts from the arrival, as for hand frames: no sender time is needed.)
  SessionDrag dragInBase(InputId who, const Eigen::Isometry3d& T_base_target, bool hold);
  /// The same for a tool pose in the headset's world frame ("registration first").
  SessionDrag dragInWorld(InputId who, const Eigen::Isometry3d& T_world_target, bool hold);
  /// Joint targets in joint space (the robot panel, rsi-link --target): no registration
  /// needed. Refused while any input has control or holds, before the robot reported its
  /// joints, or outside the limits: the error says which rule (kind Refused, Unavailable or
  /// InvalidArgument; its text as the user reads it).
  Result<void> commandJoints(const JointVector& q);
  /// `who` lets go (`reason` Released: the mouse button is released) or its tracking or
  /// connection was lost: a smooth stop if it was holding; a lost connection also gives its
  /// control back.
  void release(InputId who, StopReason reason = StopReason::Released);
  /// Stop everything now (the Stop action, a headset's `stop`): smooth jerk-limited stop.
  void stop(StopReason reason = StopReason::StopCommand);
  /// Runs the watchdog, watches the link, feeds the recorder. Call at ≥ 50 Hz.
  void tick();

  // --- Events and state -----------------------------------------------------------------------
  /// Events since the last call (stops with their reason, control changes, the link, collision,
  /// placement). A refusal is no event: it is the refused call's return value.
  std::vector<SessionEvent> takeEvents() { return m_events.take(); }
  const SessionCounters& counters() const { return m_counters; }
  /// As given, with the model's settings of the robot driven now; `clock` is never null (the
  /// session's steady clock when none was given): sessionNow_s() reads it.
  const SessionSettings& settings() const { return m_settings; }

  // --- The parts ------------------------------------------------------------------------------
  /// The robot: model, chain, kinematics, the generator's limits.
  const SessionRobot& robot() const { return *m_robot; }
  GuidanceEngine& guidance() { return *m_guidance; }
  const GuidanceEngine& guidance() const { return *m_guidance; }
  /// The robot link's state, the speed limits, the recorder tap.
  SessionLink& link() { return m_link; }
  const SessionLink& link() const { return m_link; }
  /// Who controls the robot; a replay's turn at control.
  SessionControl& control() { return m_control; }
  const SessionControl& control() const { return m_control; }
  /// T_world_base and how it came about.
  PlacementKeeper& placement() { return m_placement; }
  const PlacementKeeper& placement() const { return m_placement; }
  /// The collision world, the motion hold, the operator.
  SessionGuard& guard() { return m_guard; }
  const SessionGuard& guard() const { return m_guard; }

 private:
  static constexpr const char* kNoJointsYet =
      "the robot link is waiting: the robot has not reported its joints yet";

  /// Admits a held frame or drag from `who` and begins (or continues) its hold; the refusal
  /// says which rule.
  Result<void> admitHeld(InputId who);
  /// Whether the robot may be moved now: its joints reported, motion not held.
  Result<void> robotReady() const;
  void endHold(StopReason reason);
  /// stop() without counting a stop() call: ends a hold, or brakes the robot where it is.
  void brake(StopReason reason);
  /// Holds the guidance targets on the leash and hands them to the link.
  void forwardTargets();
  void emitEvent(SessionEvent::Kind kind, StopReason reason, std::string message,
                 std::optional<InputId> origin = std::nullopt) {
    m_events.post(kind, reason, std::move(message), origin);
  }
  /// stop() for a part (a world reset, a drift), counted by its reason.
  void stopFor(StopReason reason);
  void watchLink();
  void watchCollision();
  void adoptCollisionStop();

  SessionSettings m_settings;
  SteadySessionClock m_steady_clock;
  const SessionClock* m_clock;
  SessionEvents m_events;
  std::shared_ptr<const SessionRobot> m_robot;
  std::unique_ptr<GuidanceEngine> m_guidance;
  // What the Session's rules write and its parts read (session_link.hpp, session_control.hpp):
  // the attached link, which only the Session commands, and the hold, which only it begins and
  // ends. Drivers reach the parts, never these.
  LinkSlot m_link_slot;
  ControlState m_control_state;
  SessionLink m_link;
  SessionControl m_control;
  PlacementKeeper m_placement;
  SessionGuard m_guard;
  double m_last_tick_s = 0.0;
  bool m_previous_tick_late = false;  ///< the watchdog's grace is one late tick, never two
  bool m_resync_on_next_hold = false;
  SessionCounters m_counters;
  std::uint64_t m_collision_stops_seen = 0;
  bool m_adopt_collision_stop = false;  ///< a collision stop's setpoint is still to be adopted
  /// The operator part whose stop was reported, until the motion runs free again: a stop that
  /// creeps in (blocked, a cycle free, blocked) is one event.
  int m_reported_operator_stop = -1;
  bool m_operator_resume_said = false;  ///< the reported stop's resume was said
};

/// The time of the session's safety rules now, s (its settings' clock).
inline double sessionNow_s(const Session& session) { return session.settings().clock->now_s(); }

}  // namespace hg
