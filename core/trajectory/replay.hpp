#pragma once
/// Replays a trajectory on a robot (simulated or real) through its RobotLink, so every setpoint
/// passes the link's online generator and keeps its limits. Controls: play, pause, resume,
/// single step (waypoint by waypoint, both ways), scrub and speed override.
///
/// Sequence: start() moves the robot to the first waypoint with a slow joint move (the link's
/// velocity scale lowered to approach_velocity_scale), as KRL runs a PTP before a path; once it
/// is there the replay waits in AwaitingConfirmation until the UI calls confirmStart(). Playing
/// then advances the trajectory clock by the elapsed time × the speed override and hands the
/// link the interpolated joints every update(). The clock waits for a robot that falls behind
/// wherever running ahead would make it cut a corner (ReplaySettings::max_path_deviation_rad),
/// so the robot stays on the path even when its link is slower than planned. Pause freezes the
/// clock (the generator stops the robot on the paused point); single steps and scrubbing move
/// between points off the path, so they use the approach scale too.
///
/// Threading: no threads of its own. The owner ticks update(now) (e.g. from a GUI timer or the
/// CLI loop; the link's cycle runs elsewhere or is stepped) and calls the controls, all from one
/// thread. The link must outlive the replay; the trajectory is copied.

#include <string>

#include "core/link/robot_link.hpp"
#include "core/trajectory/interpolation.hpp"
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
  /// Path following: the target runs ahead of the robot's own progress along the path only as
  /// far as the path between them stays this close to the straight joint-space line the
  /// generator takes towards it, so a robot slower than planned (TCP speed cap, lower limits)
  /// still follows the path instead of cutting corners (∞-norm), rad.
  double max_path_deviation_rad = 0.005;
};

/// Empty when usable; otherwise the field and value.
std::string validateReplaySettings(const ReplaySettings& settings);

class TrajectoryReplay {
 public:
  /// Throws LoadError when the settings or the trajectory are unusable (no waypoints,
  /// structural problems).
  TrajectoryReplay(RobotLink& link, const Trajectory& trajectory,
                   const ReplaySettings& settings = {});

  /// Starts the approach to the first waypoint. False (state Fault) when the link is not
  /// connected or refuses the target (e.g. outside its limits).
  bool start(double now_s);
  /// From AwaitingConfirmation: play (or, with paused = true, wait Paused at the first waypoint
  /// for single steps). False in any other state.
  bool confirmStart(bool paused = false);
  /// Playing → Paused. False in any other state.
  bool pause();
  /// Paused → Playing from the paused point. False in any other state.
  bool resume();
  /// Paused → Stepping to the next (+1) or previous (−1) waypoint. False at the ends or when not
  /// Paused or Stepping.
  bool step(int direction);
  /// Paused/Stepping → Stepping to the trajectory point at time t_s (clamped).
  bool scrub(double t_s);
  /// Changes the clock rate, (0, 1]; false (unchanged) outside.
  bool setSpeedOverride(double fraction);
  /// Stops the robot (shortest jerk-limited stop) and returns to Idle.
  void stop();

  /// Advances the replay to the owner's time now_s (seconds, any monotonic clock) and sends the
  /// link its next target. Returns the new state.
  ReplayState update(double now_s);

  ReplayState state() const { return m_state; }
  /// Trajectory clock, s (from the first waypoint's time): the point the link is sent to.
  double trajectoryTime() const { return m_clock_s; }
  /// Where the robot is along the path, s of trajectory time (≤ trajectoryTime()).
  double progressTime() const { return m_progress_s; }
  /// The last waypoint whose time the clock has passed.
  int currentWaypoint() const;
  double speedOverride() const { return m_settings.speed_override; }
  /// Why the replay is in Fault.
  const std::string& message() const { return m_message; }
  const Trajectory& trajectory() const { return m_trajectory; }

 private:
  bool send(const Eigen::VectorXd& q);
  /// Largest distance (∞-norm) of the path between times a and b from the chord between them.
  double chordDeviation(double a_s, double b_s) const;
  /// Moves m_progress_s to the path point nearest the link's setpoint (between it and the clock).
  void trackProgress();
  bool reached(const Eigen::VectorXd& q) const;
  void fault(const std::string& message);

  RobotLink& m_link;
  Trajectory m_trajectory;
  TrajectoryInterpolant m_interpolant;
  ReplaySettings m_settings;
  ReplayState m_state = ReplayState::Idle;
  double m_clock_s = 0.0;
  double m_progress_s = 0.0;  ///< the robot's own progress along the path (≤ m_clock_s)
  double m_last_now_s = 0.0;
  bool m_have_now = false;
  Eigen::VectorXd m_hold;  ///< the target while MovingToStart, Stepping and Paused
  std::string m_message;
};

/// "idle", "moving_to_start", "awaiting_confirmation", "playing", "paused", "stepping",
/// "finished" or "fault".
const char* replayStateName(ReplayState state);

}  // namespace hg
