#pragma once
/// The robot link a Session drives, as the session's part: the link's state as inputs should
/// see it, the operator's speed limits (kept for every link attached), and the recorder tap on
/// the robot's states. Commands go through the Session's inputs, never to the link directly.
///
/// Why a LinkSlot: drivers hold the Session and reach this part through Session::link(), so it
/// must not command the robot. The Session owns the slot (the attached RobotLink and what its
/// rules note about it) and is the only one that writes it; this part reads it, and its own
/// writes are the operator's speed limits and the recorder. Built alone (a test) it reads a
/// slot its owner fills.
///
/// Threading: the session's owner thread, like the Session; the link runs its own cycle thread
/// behind the RobotLink contract.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "core/link/robot_link.hpp"
#include "core/session/session_types.hpp"
#include "core/trajectory/recorder.hpp"

namespace hg {

class KinematicModel;

/// The attached robot link and what the Session notes about it; the Session writes it.
struct LinkSlot {
  std::unique_ptr<RobotLink> link;  ///< null: no link
  /// Counts the times the robot started reporting its joints afresh (SessionLink::robotEpoch).
  std::uint64_t epoch = 0;
  LinkState last_state = LinkState::Disconnected;  ///< as the last tick saw it
  bool stopping = false;  ///< a stop was requested and the link still moves
};

/// What the link part reads of the robot driven now (the Session switches robots).
struct SessionLinkContext {
  const LinkSlot& slot;
  std::function<const KinematicModel&()> kinematics;  ///< the chain's limits, the recorder's FK
  std::function<void(const JointVector&)> reset_guidance;  ///< the guidance targets take q
  double tcp_cap_mps = 0.0;                                ///< the cap until setTcpSpeedCap()
};

class SessionLink {
 public:
  explicit SessionLink(SessionLinkContext context);
  ~SessionLink();
  SessionLink(const SessionLink&) = delete;
  SessionLink& operator=(const SessionLink&) = delete;

  /// Read-only access for drivers (state, status, statistics); null without a link.
  const RobotLink* get() const { return m_context.slot.link.get(); }
  bool hasLink() const { return get() != nullptr; }
  /// Counts the times the robot started reporting its joints afresh: a link attached, or a link
  /// back in Connected after Waiting or Lost (an RSI controller restarted, maybe elsewhere).
  std::uint64_t robotEpoch() const { return m_context.slot.epoch; }
  /// The latest measured state; false without a link or before its first state.
  bool robotState(RobotState& out) const;
  /// A link is attached but the robot has not reported its joints yet.
  bool awaitingJoints() const;
  /// The link's state as inputs should see it: Waiting while the link is up but the robot has
  /// not reported its joints yet (nothing can be guided then); Disconnected without a link.
  LinkState robotLinkState() const;
  /// The robot rests on its setpoint: generator settled, |q̇| < 1e-3, |q − q_cmd| < 1e-4.
  bool settled() const;
  MotionState motionState() const;

  /// Operator speed override (0, 1] and the TCP cap (m/s, ≤ 0: off), now and at every attach.
  void setVelocityScale(double scale);
  void setTcpSpeedCap(double cap_mps);
  double tcpSpeedCap() const { return m_tcp_cap_mps; }
  double velocityScale() const { return m_velocity_scale; }

  /// Re-aligns the guidance targets with the robot's setpoint (after a stop, at connect); false
  /// while the robot has not reported a state yet.
  bool syncGuidanceToRobot();

  /// Starts the recorder tap (fed by Session::tick()); the settings' error when they are bad.
  Result<void> startRecording(const RecorderSettings& settings);
  /// Adds the robot's latest state to a running recording (Session::tick() does, every tick).
  void feedRecording();
  /// Ends the recording with the latest state and returns it; nullopt when none is running.
  std::optional<Trajectory> stopRecording();
  bool recording() const { return m_recorder != nullptr; }
  /// The waypoints the running recording holds so far (0 when none runs).
  std::size_t recordedWaypoints() const;

 private:
  /// The attached link, for the operator's speed limits only; null without a link.
  RobotLink* limited() const { return m_context.slot.link.get(); }

  SessionLinkContext m_context;
  std::unique_ptr<TrajectoryRecorder> m_recorder;
  double m_tcp_cap_mps;
  double m_velocity_scale = 1.0;
};

}  // namespace hg
