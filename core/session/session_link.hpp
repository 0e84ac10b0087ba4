#pragma once
/// The robot link a Session drives, as the session's part: the link's state as inputs should
/// see it, the operator's speed limits (kept for every link attached), and the recorder tap on
/// the robot's states. Commands go through the Session's inputs, never to the link directly.
///
/// Threading: the session's owner thread, like the Session; the link runs its own cycle thread
/// behind the RobotLink contract.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "core/link/robot_link.hpp"
#include "core/session/session_types.hpp"
#include "core/trajectory/recorder.hpp"

namespace hg {

class Session;

class SessionLink {
 public:
  /// `session` owns the part; `tcp_cap_mps` is the cap until setTcpSpeedCap().
  SessionLink(Session& session, double tcp_cap_mps);
  ~SessionLink();
  SessionLink(const SessionLink&) = delete;
  SessionLink& operator=(const SessionLink&) = delete;

  /// Read-only access for drivers (state, status, statistics); null without a link.
  const RobotLink* get() const { return m_robot_link.get(); }
  bool hasLink() const { return m_robot_link != nullptr; }
  /// Counts the times the robot started reporting its joints afresh: a link attached, or a link
  /// back in Connected after Waiting or Lost (an RSI controller restarted, maybe elsewhere).
  std::uint64_t robotEpoch() const { return m_epoch; }
  /// The latest measured state; false without a link or before its first state.
  bool robotState(RobotState& out) const;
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
  /// Ends the recording with the latest state and returns it; nullopt when none is running.
  std::optional<Trajectory> stopRecording();
  bool recording() const { return m_recorder != nullptr; }
  /// The waypoints the running recording holds so far (0 when none runs).
  std::size_t recordedWaypoints() const;

 private:
  friend class Session;
  friend class SessionControl;
  /// A link is attached but the robot has not reported its joints yet.
  bool awaitingJoints() const;

  Session& m_session;
  std::unique_ptr<RobotLink> m_robot_link;
  std::unique_ptr<TrajectoryRecorder> m_recorder;
  std::uint64_t m_epoch = 0;
  double m_tcp_cap_mps;
  double m_velocity_scale = 1.0;
  LinkState m_last_state = LinkState::Disconnected;
  bool m_stopping = false;  ///< a stop was requested and the link still moves
};

}  // namespace hg
