#pragma once
/// The time law between waypoints (Trajectory::interpolation), evaluated exactly: positions,
/// velocities and accelerations at any time, and the per-segment peaks the retimer and the checks
/// use. The formulas are the ones FORMAT.md documents, so another tool can reproduce the motion.

#include <Eigen/Core>
#include <vector>

#include "core/trajectory/trajectory.hpp"

namespace hg {

/// Joint state on the interpolated trajectory.
struct TrajectorySample {
  Eigen::VectorXd q;  ///< rad
  Eigen::VectorXd v;  ///< rad/s
  Eigen::VectorXd a;  ///< rad/s² (one-sided at waypoints, where PCHIP's acceleration may step)
  Eigen::VectorXd j;  ///< rad/s³ (one-sided at waypoints)
};

/// Peak magnitudes of one joint over one segment (exact, not sampled).
struct SegmentPeaks {
  double velocity = 0.0;      ///< rad/s
  double acceleration = 0.0;  ///< rad/s²
  double jerk = 0.0;          ///< rad/s³
};

/// PCHIP knot velocities (Fritsch–Carlson with the Brodlie weights, zero at both ends), one column
/// per waypoint: `positions` is dof × n, `durations` the n − 1 segment durations (> 0), s.
Eigen::MatrixXd pchipVelocities(const Eigen::MatrixXd& positions,
                                const std::vector<double>& durations);

/// Peaks of the cubic Hermite segment from q0 to q1 in duration_s with end velocities v0, v1.
SegmentPeaks hermitePeaks(double q0, double q1, double v0, double v1, double duration_s);

/// Knot velocities of the Quintic law (FORMAT.md §2): PCHIP's, each limited to twice the smaller
/// neighbouring secant, which keeps every quintic segment monotone per joint.
Eigen::MatrixXd quinticVelocities(const Eigen::MatrixXd& positions,
                                  const std::vector<double>& durations);

/// A quintic Hermite segment with zero end accelerations on s ∈ [0, 1]:
/// q(s) = q0 + c1·s + c3·s³ + c4·s⁴ + c5·s⁵, from q0 to q1 with end slopes dq/ds = V0, V1.
struct QuinticSegment {
  double q0, c1, c3, c4, c5;
  /// q, dq/ds, d²q/ds², d³q/ds³ at s.
  double position(double s) const { return q0 + s * (c1 + s * s * (c3 + s * (c4 + s * c5))); }
  double slope(double s) const { return c1 + s * s * (3.0 * c3 + s * (4.0 * c4 + 5.0 * s * c5)); }
  double curvature(double s) const { return s * (6.0 * c3 + s * (12.0 * c4 + 20.0 * s * c5)); }
  double third(double s) const { return 6.0 * c3 + s * (24.0 * c4 + 60.0 * s * c5); }
};
inline QuinticSegment quinticSegment(double q0, double q1, double V0, double V1) {
  const double d = q1 - q0;
  return {q0, V0, 10.0 * d - 6.0 * V0 - 4.0 * V1, -15.0 * d + 8.0 * V0 + 7.0 * V1,
          6.0 * d - 3.0 * V0 - 3.0 * V1};
}

/// Exact peaks of the Quintic-law segment from q0 to q1 in duration_s with end velocities v0, v1
/// (zero end accelerations): the extremes of the derivative polynomials, found in closed form.
SegmentPeaks quinticHermitePeaks(double q0, double q1, double v0, double v1, double duration_s);

/// Peaks of the quintic rest-to-rest segment (StopAtWaypoints) of displacement `distance`.
SegmentPeaks quinticPeaks(double distance, double duration_s);

/// Peak factors of the quintic rest-to-rest law s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ on τ ∈ [0, 1].
inline constexpr double kQuinticPeakVelocity = 1.875;                  ///< max ds/dτ
inline constexpr double kQuinticPeakAcceleration = 5.773502691896258;  ///< max d²s/dτ² = 10/√3
inline constexpr double kQuinticPeakJerk = 60.0;                       ///< max |d³s/dτ³|

/// Evaluates a trajectory's time law. Built once (O(n·dof)); at() is O(log n).
class TrajectoryInterpolant {
 public:
  /// Throws LoadError when validateTrajectory() finds a problem or there are no waypoints.
  explicit TrajectoryInterpolant(const Trajectory& trajectory);

  /// The state at time t_s (clamped to [startTime(), endTime()]; at rest outside).
  TrajectorySample at(double t_s) const;
  /// Positions only (cheaper), rad.
  Eigen::VectorXd positionAt(double t_s) const;
  double startTime() const { return m_times.front(); }  ///< s
  double endTime() const { return m_times.back(); }     ///< s
  /// Index of the segment holding t_s (0 … n − 2; 0 for a single waypoint).
  int segmentAt(double t_s) const;
  /// Knot velocities, dof × n (zero for StopAtWaypoints), rad/s.
  const Eigen::MatrixXd& knotVelocities() const { return m_velocities; }

 private:
  Interpolation m_interpolation;
  std::vector<double> m_times;
  Eigen::MatrixXd m_positions;   ///< dof × n
  Eigen::MatrixXd m_velocities;  ///< dof × n
};

/// Samples at start, start + dt, … and always at the end time (the last step may be shorter).
/// Throws LoadError when dt_s is not positive and finite or the trajectory is unusable.
std::vector<Waypoint> sampleUniformly(const Trajectory& trajectory, double dt_s);

}  // namespace hg
