#pragma once
/// Replays a trajectory on a robot (simulated or real) through its RobotLink: the robot follows
/// the time-parameterised path itself, one exact setpoint per cycle (the link's setpoint-stream
/// mode, path_stream.hpp), with the link's online generator as the safety filter. Controls:
/// play, pause, resume, single step (waypoint by waypoint, both ways), scrub and speed override.
///
/// Sequence: start() moves the robot to the first waypoint with a slow joint move (the link's
/// velocity scale lowered to approach_velocity_scale), as KRL runs a PTP before a path; once it
/// is there the replay waits in AwaitingConfirmation until the UI calls confirmStart(). Playing
/// attaches a PathStream to the link: every cycle the link commands q(σ(t)), the path sampled at
/// its own time σ, whose rate is the speed override. The speed override and pause scale time
/// along the path (path-consistent: the same path at another speed; a pause brakes along it
/// within the limits; so does the slow-down and stop for the operator, from which it goes on by
/// itself). The generator never reshapes the path: when it refuses a setpoint (a
/// trajectory not retimed for these limits, another model, the TCP cap) the robot brakes to
/// its shortest stop and the replay goes to Fault saying which check failed. Only the Quintic
/// and StopAtWaypoints laws can be followed exactly; a Pchip trajectory faults at
/// confirmStart() (retime it first). Single steps and scrubbing move between points of the
/// path through the generator (targets) at the approach scale; resume streams on from there.
///
/// Threading: no threads of its own. The owner ticks update(now) (e.g. from a GUI timer or the
/// CLI loop; the link's cycle runs elsewhere or is stepped) and calls the controls, all from one
/// thread. The link must outlive the replay; the trajectory is copied.

#include <memory>
#include <string>

#include "core/common/result.hpp"
#include "core/link/robot_link.hpp"
#include "core/trajectory/interpolation.hpp"
#include "core/trajectory/path_stream.hpp"
#include "core/trajectory/trajectory.hpp"

namespace hg {

enum class ReplayState {
  Idle,                  ///< not started (or stopped)
  MovingToStart,         ///< slow joint move to the first waypoint
  AwaitingConfirmation,  ///< at the first waypoint; confirmStart() goes on
  Playing,               ///< following the trajectory
  Paused,                ///< clock frozen, holding the paused point
  Stepping,              ///< moving to a single-step or scrub target; Paused when there
  Finished,              ///< at the last waypoint
  Fault                  ///< the link failed or refused a target; see message()
};

struct ReplaySettings {
  double approach_velocity_scale = 0.2;  ///< link velocity scale for off-path moves, (0, 1]
  double play_velocity_scale = 1.0;      ///< link velocity scale while playing, (0, 1]
  double speed_override = 1.0;           ///< trajectory clock rate, (0, 1]
  double reached_tolerance_rad = 1e-3;   ///< measured joints this close (∞-norm) count as there
  /// Bounds of the rate of path time for override changes and pauses: pathStreamRates() of the
  /// link's limits with the retime's transition margin.
  PathRateLimits path_rates;
  /// The link's collision feed: the replay slows and stops along its path for the operator and
  /// goes on where it stopped once they step back (path_stream.hpp). Null: the operator's pairs
  /// are the safety filter's alone, whose stop ends the replay as a scene stop does.
  /// SessionControl::replaySettings() fills it.
  std::shared_ptr<const ClearanceFeed> clearance;
};

/// Success when usable; otherwise the Error names the field and value.
Result<void> validateReplaySettings(const ReplaySettings& settings);

class TrajectoryReplay {
 public:
  /// Throws LoadError when the settings or the trajectory are unusable (no waypoints,
  /// structural problems).
  TrajectoryReplay(RobotLink& link, const Trajectory& trajectory,
                   const ReplaySettings& settings = {});
  /// Detaches its stream from the link (the robot holds the last setpoint).
  ~TrajectoryReplay();
  TrajectoryReplay(const TrajectoryReplay&) = delete;
  TrajectoryReplay& operator=(const TrajectoryReplay&) = delete;

  /// Starts the approach to the first waypoint. False (state Fault) when the link is not
  /// connected or refuses the target (e.g. outside its limits).
  bool start(double now_s);
  /// From AwaitingConfirmation: play (or, with paused = true, wait Paused at the first waypoint
  /// for single steps). False in any other state.
  bool confirmStart(bool paused = false);
  /// Playing → Paused: brakes along the path (the state is Paused at once; single steps and
  /// scrubbing wait until the robot has stopped). False in any other state.
  bool pause();
  /// Paused → Playing from the paused point. False in any other state.
  bool resume();
  /// Paused → Stepping to the next (+1) or previous (−1) waypoint. False at the ends or when not
  /// Paused or Stepping.
  bool step(int direction);
  /// Paused/Stepping → Stepping to the trajectory point at time t_s (clamped).
  bool scrub(double t_s);
  /// Changes the rate of path time, (0, 1] (ramped along the path); false (unchanged) outside.
  bool setSpeedOverride(double fraction);
  /// Ends the stream and stops the robot (the generator's shortest jerk-limited stop, which may
  /// leave the path; pause() brakes along it) and returns to Idle.
  void stop();

  /// Advances the replay to the owner's time now_s (seconds, any monotonic clock) and sends the
  /// link its next target. Returns the new state.
  ReplayState update(double now_s);
  /// True while the path stream is attached to the link.
  bool streaming() const { return m_attached; }
  /// True while playing is held (or braking) for the operator: it goes on once they step back.
  bool waitingForOperator() const { return m_attached && m_stream->heldForOperator(); }

  ReplayState state() const { return m_state; }
  /// Trajectory clock, s (from the first waypoint's time): the point the link is sent to.
  double trajectoryTime() const { return m_clock_s; }
  /// Where the robot is along the path, s of trajectory time (the setpoint's path time).
  double progressTime() const { return m_clock_s; }
  /// The last waypoint whose time the clock has passed.
  int currentWaypoint() const;
  double speedOverride() const { return m_settings.speed_override; }
  /// Why the replay is in Fault.
  const std::string& message() const { return m_message; }
  const Trajectory& trajectory() const { return m_trajectory; }

 private:
  bool send(const Eigen::VectorXd& q);
  bool reached(const Eigen::VectorXd& q) const;
  void fault(const std::string& message);
  /// Streams the path from m_clock_s at the speed override (false and Fault when it cannot).
  bool attachStream();
  void detachStream();
  /// Fault when the link refused a setpoint; true then.
  bool checkRefusal();

  RobotLink& m_link;
  Trajectory m_trajectory;
  TrajectoryInterpolant m_interpolant;
  ReplaySettings m_settings;
  ReplayState m_state = ReplayState::Idle;
  double m_clock_s = 0.0;
  std::unique_ptr<PathStream> m_stream;  ///< null when the time law cannot be streamed
  std::string m_stream_problem;          ///< why not
  bool m_attached = false;
  Eigen::VectorXd m_hold;  ///< the target while MovingToStart, Stepping and Paused
  std::string m_message;
};

/// "idle", "moving_to_start", "awaiting_confirmation", "playing", "paused", "stepping",
/// "finished" or "fault".
const char* replayStateName(ReplayState state);

}  // namespace hg
