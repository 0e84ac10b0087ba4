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
#include "core/kinematics/kinematic_model.hpp"
#include "core/link/robot_link.hpp"
#include "core/model/chain.hpp"
#include "core/model/model_loader.hpp"
#include "core/model/robot_model.hpp"
#include "core/motion/clearance_feed.hpp"
#include "core/motion/motion_controller.hpp"
#include "core/session/session_clock.hpp"
#include "core/session/session_types.hpp"
#include "core/trajectory/recorder.hpp"

namespace hg {

class CollisionMonitor;
class CycleClearanceCheck;
class CollisionWorld;
struct ReplaySettings;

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
  /// Loads the model and builds kinematics and guidance. Throws LoadError.
  explicit Session(const SessionSettings& settings);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  // --- The robot link -------------------------------------------------------------------------
  /// Takes ownership of a robot link (simulated, RSI, ...) and connects it. Returns false and
  /// fills `error` when it cannot start; the session keeps running without a robot. Drivers
  /// attach through SessionRunner::attach(), which builds the link from its spec.
  bool attachLink(std::unique_ptr<RobotLink> link, std::string& error);
  /// Counts the times the robot started reporting its joints afresh: a link attached, or a link
  /// back in Connected after Waiting or Lost (an RSI controller restarted, maybe elsewhere).
  std::uint64_t robotEpoch() const { return m_robot_epoch; }
  /// Stops and drops the link.
  void detachLink();
  bool hasLink() const { return m_link != nullptr; }
  /// Read-only access for drivers (state, status, statistics). Commands go through the session.
  const RobotLink* link() const { return m_link.get(); }
  /// The link for a trajectory replay (core/trajectory/replay.hpp), which streams joint-space
  /// setpoints through the link's own generator and so needs no registration; stop() still
  /// ends it (requestStop() ends a stream). The replay takes control as kReplayInput: while it
  /// runs, held frames of every other input and joint commands are refused ("replay has
  /// control"). Null with `why` when there is no link, the robot has not reported its joints
  /// yet, or another input has control.
  RobotLink* beginReplay(std::string& why);
  /// Gives control back after a replay; the guidance targets take the robot's setpoint.
  void endReplay();
  /// What every replay on this session starts from (drivers set the speeds): the path-rate
  /// bounds of the generator's limits with the retime's margin, and the collision feed, so the
  /// replay slows and stops along its path for the operator and resumes once they step back.
  ReplaySettings replaySettings() const;
  /// The latest measured state; false without a link or before its first state.
  bool robotState(RobotState& out) const;
  /// The link's state as inputs should see it: Waiting while the link is up but the robot has
  /// not reported its joints yet (nothing can be guided then); Disconnected without a link.
  LinkState robotLinkState() const;
  /// Operator speed override (0, 1] and the TCP cap (m/s, ≤ 0: off), now and at every attach.
  void setVelocityScale(double scale);
  void setTcpSpeedCap(double cap_mps);
  double tcpSpeedCap() const { return m_tcp_cap_mps; }

  // --- Control --------------------------------------------------------------------------------
  /// Makes `who` the controller. Refused (false, `why` filled) while another input controls.
  /// `persistent`: kept until releaseControl() (a headset connection); otherwise given back on
  /// the next release of the hold (the mouse, a track).
  bool acquireControl(InputId who, bool persistent, std::string* why = nullptr);
  /// Gives control back; a hold in progress ends with a smooth stop (`reason`).
  void releaseControl(InputId who, StopReason reason = StopReason::Released);
  std::optional<InputId> controller() const { return m_controller; }
  bool holding() const { return m_holding; }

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
  /// joints, or outside the limits.
  bool commandJoints(const JointVector& q, std::string* why = nullptr);
  /// `who` lets go (the mouse button is released): smooth stop if it was holding.
  void release(InputId who);
  /// The input's tracking or connection was lost: smooth stop if it was holding.
  void inputLost(InputId who, StopReason reason);
  /// Stop everything now (the Stop action, a headset's `stop`): smooth jerk-limited stop.
  void stop(StopReason reason = StopReason::StopCommand);
  /// Runs the watchdog, watches the link, feeds the recorder. Call at ≥ 50 Hz.
  void tick();

  // --- Placement (T_world_base) ---------------------------------------------------------------
  // Each change is a PlacementChanged event, so every driver hears of a headset's accepted
  // registration (core/headset calls acceptRegistration) as of its own.
  /// An accepted registration: headset input may now move the real robot.
  void acceptRegistration(const Eigen::Isometry3d& T_world_base, const std::string& quality,
                          const PlacementBound& bound = {});
  /// The operator's manual placement (teleoperation mode); unlocks headset input too.
  void placeManually(const Eigen::Isometry3d& T_world_base);
  /// A registration restored from a cell file: places the hologram, unlocks nothing until it is
  /// accepted again (Placement::Unverified).
  void restoreRegistration(const Eigen::Isometry3d& T_world_base, const std::string& quality,
                           const PlacementBound& bound = {});
  /// The headset's world frame was reset (`why`): a smooth stop, and a placement in that frame
  /// (accepted, restored or manual) becomes Stale until a new accept or placement.
  void worldReset(const std::string& why);
  /// A drift check of the accepted registration (core/headset's drift watch): recorded as
  /// lastDrift() with a DriftChecked event (`summary`); when it drifted, a smooth stop
  /// (StopReason::Drift) and the placement becomes Stale (`summary` says by how much). Ignored
  /// unless the placement is Registered.
  void noteDrift(const DriftFigure& figure, const std::string& summary);
  /// The last drift check since the placement was made; nullopt before one.
  const std::optional<DriftFigure>& lastDrift() const { return m_last_drift; }
  /// Why a Stale placement went stale: the reset's or the drift's message, and which it was.
  const std::string& staleReason() const { return m_stale_reason; }
  StopReason staleCause() const { return m_stale_cause; }
  /// Moves the hologram without unlocking anything (e.g. the GUI's display before a decision);
  /// resets the placement to None when it changes T_world_base.
  void setT_world_base(const Eigen::Isometry3d& T);
  const Eigen::Isometry3d& T_world_base() const { return m_T_world_base; }
  Placement placement() const { return m_placement; }
  /// Counts the placement's changes (each one a PlacementChanged event): a driver that remembers
  /// it knows whether anything changed since, whoever changed it and whatever events it missed.
  std::uint64_t placementGeneration() const { return m_placement_generation; }
  const std::string& registrationQuality() const { return m_registration_quality; }
  /// The registration's 95 % bound, kept with an accepted or restored registration (zero for
  /// any other placement); the collision scene adds it only while the placement is Registered.
  const PlacementBound& placementBound() const { return m_placement_bound; }
  /// Why headset (world-frame) input may not move the robot now; empty when it may.
  std::string worldInputRefusal() const;

  // --- Collision (core/collision) ------------------------------------------------------------
  /// Puts `world` (the links and a scene in the base frame) in charge: the first one starts the
  /// collision worker, a later one replaces the world the worker queries between two queries,
  /// so the old world guards the motion until the new one is in (CollisionMonitor::
  /// replaceWorld). The scene policy (which scan, posed where, without which points) is the
  /// runner's: CollisionScene (collision_scene.hpp).
  void setCollisionWorld(std::unique_ptr<CollisionWorld> world);
  /// The scan's check on every controller cycle for the world in charge (CollisionScene builds
  /// it beside the world); null withdraws it at once. A new world drops it.
  void setCollisionCycleCheck(std::shared_ptr<CycleClearanceCheck> check);
  /// Holds every motion command (holds, joint commands, replays) with `why` as the refusal,
  /// while what should guard the motion is not there yet (the first collision world with the
  /// scan being built: CollisionScene); releaseMotionHold() lifts it.
  void holdMotion(const std::string& why);
  void releaseMotionHold() { m_motion_hold.clear(); }
  /// Why motion is held now (empty: it is not).
  const std::string& motionHold() const { return m_motion_hold; }
  /// Collision scaling on or off (on once a world is given); off withdraws every scaling.
  void setCollisionEnabled(bool on);
  bool collisionEnabled() const;
  /// The worker (null before any scene): its world, latest report and statistics.
  const CollisionMonitor* collision() const { return m_collision.get(); }

  // --- Operator protection (core/collision/operator_obstacles.hpp) -------------------------
  /// Where a headset sees the operator's `part` now, in its world frame (z up); nullopt: not
  /// tracked (or the hand that guides), it leaves the collision world at once. Without a valid
  /// placement (None, Stale) nothing can be posed: an OperatorUnprotected event says so once.
  void trackOperator(OperatorPart part, const std::optional<Eigen::Vector3d>& p_world);
  /// A headset has tracked the operator in this session (the collision scene then builds a
  /// world even without a scan).
  bool operatorSeen() const { return m_operator_seen; }
  /// The operator's obstacles as last handed to the collision worker (base frame).
  const OperatorObstacles& operatorObstacles() const { return m_operator; }

  // --- Recording ------------------------------------------------------------------------------
  /// Starts the recorder tap (fed by tick()). False with `error` on bad settings.
  bool startRecording(const RecorderSettings& settings, std::string& error);
  /// Ends the recording with the latest state and returns it; nullopt when none is running.
  std::optional<Trajectory> stopRecording();
  bool recording() const { return m_recorder != nullptr; }
  /// The waypoints the running recording holds so far (0 when none runs).
  std::size_t recordedWaypoints() const;

  // --- State ----------------------------------------------------------------------------------
  /// The robot rests on its setpoint: generator settled, |q̇| < 1e-3, |q − q_cmd| < 1e-4.
  bool settled() const;
  MotionState motionState() const;
  /// Events since the last call (stops with their reason, control changes, refusals).
  std::vector<SessionEvent> takeEvents();
  const SessionCounters& counters() const { return m_counters; }
  double now_s() const { return m_clock->now_s(); }

  const RobotModel& model() const { return m_model; }
  const Chain& chain() const { return m_chain; }
  const KinematicModel& kinematics() const { return m_kinematics; }
  GuidanceEngine& guidance() { return *m_guidance; }
  const GuidanceEngine& guidance() const { return *m_guidance; }
  const SessionSettings& settings() const { return m_settings; }
  /// Re-aligns the guidance targets with the robot's setpoint (after a stop, at connect); false
  /// while the robot has not reported a state yet.
  bool syncGuidanceToRobot();

 private:
  bool admitHeld(InputId who, std::string& why);
  /// A link is attached but the robot has not reported its joints yet.
  bool awaitingJoints() const;
  /// "<controller> holds the robot" (or "an input …"), the refusal while a hold runs.
  std::string holderHoldsTheRobot() const;
  void endHold(StopReason reason);
  /// Holds the guidance targets on the leash and hands them to the link.
  void forwardTargets();
  void emitEvent(SessionEvent::Kind kind, StopReason reason, std::string message);
  void emitPlacementChanged();
  void watchLink();
  void watchCollision();
  void adoptCollisionStop();
  /// Poses the fresh operator parts in the base frame with the mode's band and hands them to the
  /// collision worker; drops the stale ones.
  void updateOperator();

  SessionSettings m_settings;
  SteadySessionClock m_steady_clock;
  const SessionClock* m_clock;
  RobotModel m_model;
  Chain m_chain;
  KinematicModel m_kinematics;
  MotionLimits m_limits;  ///< the generator's, for the leash
  std::unique_ptr<GuidanceEngine> m_guidance;
  std::unique_ptr<RobotLink> m_link;
  std::unique_ptr<TrajectoryRecorder> m_recorder;
  Eigen::Isometry3d m_T_world_base = Eigen::Isometry3d::Identity();
  Placement m_placement = Placement::None;
  std::uint64_t m_placement_generation = 0;
  std::uint64_t m_robot_epoch = 0;
  std::string m_registration_quality;
  PlacementBound m_placement_bound;
  std::string m_stale_reason;                         ///< why the placement went stale
  StopReason m_stale_cause = StopReason::WorldReset;  ///< WorldReset or Drift
  std::optional<DriftFigure> m_last_drift;
  double m_tcp_cap_mps;
  double m_velocity_scale = 1.0;

  std::optional<InputId> m_controller;
  bool m_controller_persistent = false;
  bool m_holding = false;
  bool m_streaming_hold = false;  ///< the hold comes from a streaming input (watchdog applies)
  double m_last_input_s = 0.0;
  double m_last_tick_s = 0.0;
  bool m_previous_tick_late = false;  ///< the watchdog's grace is one late tick, never two
  bool m_resync_on_next_hold = false;
  bool m_stopping = false;
  LinkState m_last_link_state = LinkState::Disconnected;
  std::vector<SessionEvent> m_events;
  SessionCounters m_counters;
  std::unique_ptr<CollisionMonitor> m_collision;
  bool m_collision_enabled = true;
  std::uint64_t m_collision_stops_seen = 0;
  bool m_adopt_collision_stop = false;  ///< a collision stop's setpoint is still to be adopted
  std::string m_motion_hold;            ///< holdMotion()'s reason; empty: not held
  struct TrackedPart {
    std::optional<Eigen::Vector3d> p_world;
    double time_s = 0.0;  ///< when it was heard of
  };
  std::array<TrackedPart, 3> m_operator_parts;  ///< by OperatorPart
  OperatorObstacles m_operator;
  bool m_operator_seen = false;
  bool m_operator_unprotected_said = false;
  /// The operator part whose stop was reported, until the motion runs free again: a stop that
  /// creeps in (blocked, a cycle free, blocked) is one event.
  int m_reported_operator_stop = -1;
  bool m_operator_resume_said = false;  ///< the reported stop's resume was said
};

}  // namespace hg
