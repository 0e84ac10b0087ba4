#pragma once
/// A trajectory's time law as piecewise quintic Hermite segments, evaluated without allocating:
/// what a link's cycle thread samples in setpoint-stream mode (path_stream.hpp). Holds the
/// Quintic law and StopAtWaypoints (the same segments with zero knot velocities); PCHIP's
/// acceleration steps at the waypoints, so a robot cannot follow it exactly and it is refused.

#include <string>
#include <vector>

#include "core/common/result.hpp"
#include "core/motion/joint_vector.hpp"
#include "core/trajectory/interpolation.hpp"
#include "core/trajectory/trajectory.hpp"

namespace hg {

/// Succeeds when TimedPath can hold the trajectory; otherwise why not.
Result<void> validateTimedPath(const Trajectory& trajectory);

class TimedPath {
 public:
  /// Throws LoadError when validateTimedPath() finds a problem.
  explicit TimedPath(const Trajectory& trajectory);

  /// Position, first and second derivative by the path's own time u (clamped to
  /// [startTime(), endTime()]); never allocates.
  void evaluate(double u_s, JointVector& q, JointVector& dq, JointVector& ddq) const;
  double startTime() const { return m_times.front(); }  ///< s
  double endTime() const { return m_times.back(); }     ///< s
  int dof() const { return m_dof; }

 private:
  int m_dof = 0;
  std::vector<double> m_times;
  JointVector m_first, m_last;             ///< the first and last waypoints
  std::vector<QuinticSegment> m_segments;  ///< segment k, joint j at k·dof + j
};

}  // namespace hg
