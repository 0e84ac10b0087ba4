#include "core/trajectory/trace_check.hpp"

#include <algorithm>
#include <cmath>

namespace hg {
namespace {

/// ∞-norm distance from p to the nearest point (Euclidean projection) of the segment a–b.
double distanceToSegment(const Eigen::VectorXd& p, const Eigen::VectorXd& a,
                         const Eigen::VectorXd& b) {
  const Eigen::VectorXd ab = b - a;
  const double length2 = ab.squaredNorm();
  const double u = length2 > 0.0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (a + u * ab - p).cwiseAbs().maxCoeff();
}

}  // namespace

TraceCheck checkTrace(const Trajectory& taught, const std::vector<Eigen::VectorXd>& trace,
                      double cycle_s, const MotionLimits& limits, const KinematicModel& model) {
  TraceCheck check;
  if (trace.empty() || taught.empty()) return check;
  for (std::size_t w = 0; w < taught.size(); ++w) {
    const Eigen::VectorXd& q = taught.waypoints[w].q;
    double best = (trace.front() - q).cwiseAbs().maxCoeff();
    for (std::size_t k = 0; k + 1 < trace.size(); ++k)
      best = std::min(best, distanceToSegment(q, trace[k], trace[k + 1]));
    check.waypoint_distance_rad.push_back(best);
    if (best >= check.worst_waypoint_distance_rad) {
      check.worst_waypoint_distance_rad = best;
      check.worst_waypoint = static_cast<int>(w);
    }
  }
  check.end_error_rad = (trace.back() - taught.waypoints.back().q).cwiseAbs().maxCoeff();
  const double T = cycle_s;
  KinematicData data(model);
  Eigen::Vector3d previous_tcp = tipPose(model, data, trace.front()).translation();
  for (std::size_t k = 0; k < trace.size(); ++k) {
    const Eigen::VectorXd& q = trace[k];
    for (Eigen::Index j = 0; j < q.size(); ++j)
      if (q[j] < limits.lower[j] - 1e-9 || q[j] > limits.upper[j] + 1e-9)
        check.within_position_limits = false;
    if (k >= 1) {
      const Eigen::VectorXd d1 = (q - trace[k - 1]) / T;
      check.velocity_ratio = std::max(check.velocity_ratio,
                                      d1.cwiseAbs().cwiseQuotient(limits.max_velocity).maxCoeff());
      const Eigen::Vector3d tcp = tipPose(model, data, q).translation();
      check.peak_tcp_speed_mps =
          std::max(check.peak_tcp_speed_mps, (tcp - previous_tcp).norm() / T);
      previous_tcp = tcp;
    }
    if (k >= 2) {
      const Eigen::VectorXd d2 = (q - 2.0 * trace[k - 1] + trace[k - 2]) / (T * T);
      check.acceleration_ratio =
          std::max(check.acceleration_ratio,
                   d2.cwiseAbs().cwiseQuotient(limits.max_acceleration).maxCoeff());
    }
    if (k >= 3) {
      const Eigen::VectorXd d3 =
          (q - 3.0 * trace[k - 1] + 3.0 * trace[k - 2] - trace[k - 3]) / (T * T * T);
      check.jerk_ratio =
          std::max(check.jerk_ratio, d3.cwiseAbs().cwiseQuotient(limits.max_jerk).maxCoeff());
    }
  }
  return check;
}

}  // namespace hg
