#include "core/trajectory/timed_path.hpp"

#include <algorithm>

#include "core/common/error.hpp"

namespace hg {

Result<void> validateTimedPath(const Trajectory& trajectory) {
  if (trajectory.empty()) return invalid("the trajectory has no waypoints");
  if (const auto problems = validateTrajectory(trajectory); !problems.empty())
    return invalid(describe(problems.front()));
  if (trajectory.dof() > kMaxJoints)
    return invalid("the trajectory has " + std::to_string(trajectory.dof()) + " joints; at most " +
                   std::to_string(kMaxJoints) + " are streamed");
  if (trajectory.interpolation == Interpolation::Pchip)
    return invalid(
        "its pchip time law steps the acceleration at every waypoint, so no robot follows it "
        "exactly; retime it first (handguide-cli trajectory retime writes the quintic law)");
  return ok();
}

TimedPath::TimedPath(const Trajectory& trajectory) : m_dof(trajectory.dof()) {
  if (const Result<void> valid = validateTimedPath(trajectory); !valid)
    throw LoadError("", 0, "timed path", valid.error().text());
  const std::size_t n = trajectory.size();
  m_first = trajectory.waypoints.front().q;
  m_last = trajectory.waypoints.back().q;
  Eigen::MatrixXd positions(m_dof, static_cast<Eigen::Index>(n));
  for (std::size_t k = 0; k < n; ++k) {
    positions.col(static_cast<Eigen::Index>(k)) = trajectory.waypoints[k].q;
    m_times.push_back(trajectory.waypoints[k].t_s);
  }
  std::vector<double> durations;
  for (std::size_t k = 1; k < n; ++k) durations.push_back(m_times[k] - m_times[k - 1]);
  const Eigen::MatrixXd velocities = trajectory.interpolation == Interpolation::Quintic
                                         ? quinticVelocities(positions, durations)
                                         : Eigen::MatrixXd::Zero(m_dof, positions.cols());
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const auto c = static_cast<Eigen::Index>(k);
    for (Eigen::Index j = 0; j < m_dof; ++j)
      m_segments.push_back(quinticSegment(positions(j, c), positions(j, c + 1),
                                          durations[k] * velocities(j, c),
                                          durations[k] * velocities(j, c + 1)));
  }
}

void TimedPath::evaluate(double u_s, JointVector& q, JointVector& dq, JointVector& ddq) const {
  q.resize(m_dof);
  dq.setZero(m_dof);
  ddq.setZero(m_dof);
  if (m_times.size() < 2 || !(u_s > startTime())) {
    q = m_first;
    return;
  }
  if (!(u_s < endTime())) {
    q = m_last;  // exactly the last waypoint, at rest
    return;
  }
  const auto it = std::upper_bound(m_times.begin(), m_times.end(), u_s);
  const std::size_t k =
      std::min(static_cast<std::size_t>(it - m_times.begin()) - 1, m_times.size() - 2);
  const double s = (u_s - m_times[k]) / (m_times[k + 1] - m_times[k]);
  const double h = m_times[k + 1] - m_times[k];
  for (int j = 0; j < m_dof; ++j) {
    const QuinticSegment& c = m_segments[k * static_cast<std::size_t>(m_dof) + j];
    q[j] = c.position(s);
    dq[j] = c.slope(s) / h;
    ddq[j] = c.curvature(s) / (h * h);
  }
}

}  // namespace hg
