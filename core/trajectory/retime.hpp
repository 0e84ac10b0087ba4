#pragma once
/// Time parametrisation: new waypoint times, as short as the joint velocity and acceleration
/// limits allow (and jerk, for StopAtWaypoints), with a speed override. The waypoints themselves
/// never change. See FORMAT.md for the time laws.
///
/// Algorithm and guarantees (exact arithmetic; the result carries a 1e-9 relative margin):
/// - StopAtWaypoints: each segment is the quintic rest-to-rest law, all joints synchronised on a
///   straight joint-space line. Its duration is the closed-form minimum
///   max_j max(1.875·|Δq_j|/v_j, √(5.774·|Δq_j|/a_j), ∛(60·|Δq_j|/j_j)), so every limit holds
///   and no shorter duration of this law does.
/// - Pchip: the motion passes the waypoints without stopping. Each segment's peaks are exact
///   (hermitePeaks()); its limit ratio r = max_j max(v̂/v_j, √(â/a_j)) scales as 1/k when all
///   durations scale by k. Three stages: (1) TOPP-RA (Pham & Pham 2018) on the waypoint grid,
///   with the joint-space arc length as path parameter and the velocity and acceleration
///   constraints at the waypoints, gives a near time-optimal shape; (2) one uniform scale makes
///   the largest exact ratio 1; (3) refinement alternates Gauss–Seidel sweeps (shorten one
///   segment as far as the three segments its duration influences stay within the limits) with
///   damped global rescaling by r^e that is kept only when the total gets shorter. Every stage
///   ends feasible, so velocity and acceleration limits hold on the continuous motion, positions
///   never leave the interval between neighbouring waypoints (PCHIP is monotone per joint), and
///   refinement never lengthens the result. On sparse waypoints nearly every segment ends up at
///   a limit (ratio ≥ 0.98 for ≥ 95 % of them in the tests, a local optimality condition); on
///   dense recordings a few percent stay below. Not a global optimum. Jerk is not limited: the
///   acceleration may step at interior waypoints (the online generator smooths that on replay).
/// - Quintic (the default): the motion passes the waypoints without stopping and its position,
///   velocity and acceleration are continuous (FORMAT.md §2), so a robot can follow it exactly
///   (replay streams it, path_stream.hpp). Each segment's exact peaks (quinticHermitePeaks())
///   give the ratio r = max_j max(v̂/v_j, √(â/((1−η)·a_j)), ∛(ĵ/((1−η)·j_j))), and with a model
///   the TCP speed from FK along the path, r_tcp = max |J_v(q)·q̇| / ((1 − tcp_margin)·cap)
///   (sampled, 32 points per segment), the Cartesian speed constraint TOPP-RA takes (Pham & Pham
///   2018, §5). Every ratio scales as 1/k under a uniform scale k. Stages (2) and (3) of Pchip,
///   started from the closed-form rest-to-rest durations instead of TOPP-RA's jerk-free grid
///   profile, end with every ratio ≤ 1. The margin η (default 0.2) is
///   the share of acceleration and jerk kept free for time scaling: a speed override change or a
///   pause brakes along the path within the full limits (path_stream.hpp derives the bounds).
///   Knot velocities are limited to two secants, so each joint stays between its waypoints.
/// - Speed override p %: the 100 % durations are multiplied by 100/p, so speeds scale by p/100
///   and accelerations by (p/100)².

#include <string>
#include <vector>

#include "core/common/progress.hpp"
#include "core/common/result.hpp"
#include "core/motion/motion_types.hpp"
#include "core/trajectory/trajectory.hpp"

namespace hg {

class KinematicModel;

struct RetimeSettings {
  double speed_percent = 100.0;  ///< (0, 100]; 50 takes twice as long as 100
  Interpolation interpolation = Interpolation::Quintic;  ///< time law of the result
  /// Quintic: the TCP speed cap along the path, m/s (≤ 0 or no tcp_model: none).
  double tcp_speed_cap_mps = 0.0;
  const KinematicModel* tcp_model = nullptr;  ///< FK for the TCP cap (its tip is the TCP)
  double transition_margin = 0.2;  ///< Quintic: η, the share of a and j left for time scaling
  double tcp_margin = 0.02;        ///< Quintic: share of the cap left for sampling between points
  double min_segment_s = 1e-3;     ///< floor for segments in which no joint moves, s
  int max_iterations = 200;        ///< Pchip refinement passes
};

/// What sets a segment's duration.
enum class LimitKind { Velocity, Acceleration, Jerk, MinDuration, TcpSpeed };

/// The binding limit of one segment.
struct SegmentLimit {
  int joint = -1;  ///< -1 for MinDuration and TcpSpeed
  LimitKind kind = LimitKind::MinDuration;
  double ratio = 0.0;  ///< peak / limit in time units (v̂/v, √(â/a), ∛(ĵ/j)); ≤ 1 is within
};

enum class RetimeStatus {
  Ok,            ///< times assigned
  InvalidInput,  ///< see RetimeResult::message (validateRetime())
  Cancelled      ///< the progress sink asked to stop
};

struct RetimeResult {
  RetimeStatus status = RetimeStatus::InvalidInput;
  std::string message;               ///< why not Ok
  std::vector<double> times;         ///< new t per waypoint, s (first = the old first time)
  std::vector<SegmentLimit> limits;  ///< per segment, at the speed override
  double duration_s = 0.0;
  int iterations = 0;  ///< Pchip refinement passes used
};

/// Succeeds when retimeTrajectory() can run; otherwise the first problem (trajectory structure,
/// limits of the wrong size or not positive, override outside (0, 100], fewer than 1 waypoint).
Result<void> validateRetime(const Trajectory& trajectory, const MotionLimits& limits,
                            const RetimeSettings& settings);

/// Assigns new times (the trajectory is not modified; see applyTimes()).
RetimeResult retimeTrajectory(const Trajectory& trajectory, const MotionLimits& limits,
                              const RetimeSettings& settings = {},
                              ProgressSink* progress = nullptr);

/// The trajectory with `times` and `interpolation` (sizes must match; throws LoadError if not).
Trajectory applyTimes(const Trajectory& trajectory, const std::vector<double>& times,
                      Interpolation interpolation);

/// Each segment's binding limit with the trajectory's own times: ratio > 1 means the segment is
/// too fast for `limits` by that factor (jerk counts for StopAtWaypoints and Quintic; the TCP
/// cap is not checked here).
std::vector<SegmentLimit> segmentLimits(const Trajectory& trajectory, const MotionLimits& limits);

/// "velocity", "acceleration", "jerk", "min_duration" or "tcp_speed".
const char* limitKindName(LimitKind kind);

}  // namespace hg
