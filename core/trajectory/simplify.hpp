#pragma once
/// Path simplification (Ramer–Douglas–Peucker in joint or TCP space) and jerk-minimising
/// smoothing of a trajectory's joints. Pure functions; edit_commands.hpp wraps them as undoable
/// commands.

#include <string>
#include <vector>

#include "core/common/result.hpp"
#include "core/kinematics/kinematic_model.hpp"
#include "core/trajectory/trajectory.hpp"

namespace hg {

enum class SimplifySpace {
  Joint,  ///< Euclidean distance in joint space, rad
  Tcp     ///< distance of the tip position, m
};

struct SimplifySettings {
  SimplifySpace space = SimplifySpace::Joint;
  double tolerance = 0.01;     ///< rad (Joint) or m (Tcp)
  int tcp_curve_samples = 32;  ///< Tcp: samples of the tip curve along each joint-space chord
};

struct SimplifyResult {
  std::vector<int> kept;       ///< indices of the waypoints kept, increasing; first and last
  double max_deviation = 0.0;  ///< largest distance of a dropped waypoint from the new path
};

/// Succeeds when simplifyTrajectory() can run; Tcp needs a model whose joints match.
Result<void> validateSimplify(const Trajectory& trajectory, const SimplifySettings& settings,
                              const KinematicModel* model);

/// Ramer–Douglas–Peucker: keeps the fewest waypoints (greedy, as RDP does) such that every
/// dropped waypoint lies within the tolerance of the path through the kept ones. The path
/// between kept waypoints is the straight joint-space chord (Joint), or the tip curve that chord
/// traces (Tcp, sampled at tcp_curve_samples and measured to the sampled polyline). Times of the
/// kept waypoints are unchanged. Precondition: validateSimplify() succeeds.
SimplifyResult simplifyTrajectory(const Trajectory& trajectory, const SimplifySettings& settings,
                                  const KinematicModel* model = nullptr);

/// The trajectory with only the waypoints at `kept` (increasing indices).
Trajectory keepWaypoints(const Trajectory& trajectory, const std::vector<int>& kept);

/// What trimIdleEnds() cut: the waypoints and the seconds of standing still at each end.
struct IdleTrim {
  int front_waypoints = 0, back_waypoints = 0;
  double front_s = 0.0, back_s = 0.0;
  bool any() const { return front_waypoints > 0 || back_waypoints > 0; }
};

/// Cuts the standing still at both ends of a recording: the waypoints before the last one at
/// which no joint has yet moved more than `tolerance_rad` from the first waypoint, and the
/// waypoints after the first one from which no joint moves more than that to the last. Times
/// are shifted so the trajectory still starts at its first time. A trajectory that never moves
/// is left as it is. Returns what was cut.
IdleTrim trimIdleEnds(Trajectory& trajectory, double tolerance_rad = 1e-4);

struct SmoothSettings {
  double strength = 10.0;  ///< λ in min Σ|q − q₀|² + λ·Σ|Δ³q|² (per joint); larger is smoother
  Eigen::VectorXd lower, upper;  ///< clamp the result into these limits (empty: no clamp), rad
};

/// Succeeds when smoothJoints() can run.
Result<void> validateSmooth(const Trajectory& trajectory, const SmoothSettings& settings);

/// Jerk-minimising smoothing: per joint, the positions minimising the distance to the originals
/// plus λ times the squared third differences (the discrete jerk of evenly spaced waypoints),
/// with the first and last waypoint fixed. Returns dof × n positions; fewer than 4 waypoints are
/// returned unchanged. Precondition: validateSmooth() succeeds.
Eigen::MatrixXd smoothJoints(const Trajectory& trajectory, const SmoothSettings& settings);

}  // namespace hg
