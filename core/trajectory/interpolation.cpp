#include "core/trajectory/interpolation.hpp"

#include <algorithm>
#include <cmath>

#include "core/common/error.hpp"

namespace hg {
namespace {

/// Cubic Hermite coefficients on s ∈ [0, 1]: q(s) = q0 + c1·s + c2·s² + c3·s³.
struct Cubic {
  double c1, c2, c3;
};

Cubic hermite(double q0, double q1, double v0, double v1, double h) {
  const double d = q1 - q0;
  return {h * v0, 3.0 * d - 2.0 * h * v0 - h * v1, -2.0 * d + h * v0 + h * v1};
}

void requireUsable(const Trajectory& trajectory) {
  if (trajectory.waypoints.empty()) throw LoadError("", 0, "trajectory", "has no waypoints");
  const auto problems = validateTrajectory(trajectory);
  if (!problems.empty()) throw LoadError("", 0, "trajectory", describe(problems.front()));
}

}  // namespace

Eigen::MatrixXd pchipVelocities(const Eigen::MatrixXd& positions,
                                const std::vector<double>& durations) {
  const Eigen::Index n = positions.cols();
  Eigen::MatrixXd velocities = Eigen::MatrixXd::Zero(positions.rows(), n);
  for (Eigen::Index k = 1; k + 1 < n; ++k) {
    const double h0 = durations[static_cast<std::size_t>(k - 1)];
    const double h1 = durations[static_cast<std::size_t>(k)];
    // Brodlie's weighted harmonic mean of the neighbouring secants (Fritsch & Butland 1984):
    // it keeps |v_k| ≤ 3·min(|δ0|, |δ1|), inside the Fritsch–Carlson monotonicity region.
    const double w0 = 2.0 * h1 + h0, w1 = h1 + 2.0 * h0;
    for (Eigen::Index j = 0; j < positions.rows(); ++j) {
      const double delta0 = (positions(j, k) - positions(j, k - 1)) / h0;
      const double delta1 = (positions(j, k + 1) - positions(j, k)) / h1;
      if (delta0 * delta1 > 0.0) velocities(j, k) = (w0 + w1) / (w0 / delta0 + w1 / delta1);
    }
  }
  return velocities;
}

Eigen::MatrixXd quinticVelocities(const Eigen::MatrixXd& positions,
                                  const std::vector<double>& durations) {
  Eigen::MatrixXd velocities = pchipVelocities(positions, durations);
  for (Eigen::Index k = 1; k + 1 < positions.cols(); ++k) {
    const double h0 = durations[static_cast<std::size_t>(k - 1)];
    const double h1 = durations[static_cast<std::size_t>(k)];
    for (Eigen::Index j = 0; j < positions.rows(); ++j) {
      // With zero knot accelerations, the quintic Hermite segment is monotone when both end
      // slopes lie within [0, 2] secants (its slope at s = 1/2 is 1.875 − 0.4375·(α + β) and
      // stays positive over [0, 2]²); PCHIP's are within [0, 3].
      const double bound = 2.0 * std::min(std::abs(positions(j, k) - positions(j, k - 1)) / h0,
                                          std::abs(positions(j, k + 1) - positions(j, k)) / h1);
      velocities(j, k) = std::clamp(velocities(j, k), -bound, bound);
    }
  }
  return velocities;
}

SegmentPeaks quinticHermitePeaks(double q0, double q1, double v0, double v1, double duration_s) {
  const double h = duration_s;
  const QuinticSegment c = quinticSegment(q0, q1, h * v0, h * v1);
  // Candidates: the ends and the real roots in (0, 1) of a·s² + b·s + c.
  const auto extremes = [](double a, double b, double cc, auto&& value) {
    double peak = std::max(std::abs(value(0.0)), std::abs(value(1.0)));
    const auto consider = [&](double s) {
      if (s > 0.0 && s < 1.0) peak = std::max(peak, std::abs(value(s)));
    };
    if (std::abs(a) < 1e-300) {
      if (b != 0.0) consider(-cc / b);
    } else {
      const double disc = b * b - 4.0 * a * cc;
      if (disc >= 0.0) {
        const double root = std::sqrt(disc);
        consider((-b + root) / (2.0 * a));
        consider((-b - root) / (2.0 * a));
      }
    }
    return peak;
  };
  // d³q/ds³ = 6c3 + 24c4·s + 60c5·s² peaks at the ends or at its vertex.
  double peak_third = std::max(std::abs(c.third(0.0)), std::abs(c.third(1.0)));
  if (c.c5 != 0.0) {
    const double s = -24.0 * c.c4 / (120.0 * c.c5);
    if (s > 0.0 && s < 1.0) peak_third = std::max(peak_third, std::abs(c.third(s)));
  }
  // d²q/ds² peaks where the third derivative vanishes; dq/ds where d²q/ds² = s·(6c3 + 12c4·s +
  // 20c5·s²) does (s = 0 is an end).
  const double peak_curvature =
      extremes(60.0 * c.c5, 24.0 * c.c4, 6.0 * c.c3, [&](double s) { return c.curvature(s); });
  const double peak_slope =
      extremes(20.0 * c.c5, 12.0 * c.c4, 6.0 * c.c3, [&](double s) { return c.slope(s); });
  return {peak_slope / h, peak_curvature / (h * h), peak_third / (h * h * h)};
}

SegmentPeaks hermitePeaks(double q0, double q1, double v0, double v1, double duration_s) {
  const double h = duration_s;
  const Cubic c = hermite(q0, q1, v0, v1, h);
  // dq/ds = c1 + 2c2·s + 3c3·s²: extreme at the ends or at the vertex s* = −c2 / (3c3).
  double peak_ds = std::max(std::abs(c.c1), std::abs(c.c1 + 2.0 * c.c2 + 3.0 * c.c3));
  if (c.c3 != 0.0) {
    const double s = -c.c2 / (3.0 * c.c3);
    if (s > 0.0 && s < 1.0)
      peak_ds = std::max(peak_ds, std::abs(c.c1 + 2.0 * c.c2 * s + 3.0 * c.c3 * s * s));
  }
  // d²q/ds² = 2c2 + 6c3·s is linear: extreme at an end.
  const double peak_dds = std::max(std::abs(2.0 * c.c2), std::abs(2.0 * c.c2 + 6.0 * c.c3));
  return {peak_ds / h, peak_dds / (h * h), std::abs(6.0 * c.c3) / (h * h * h)};
}

SegmentPeaks quinticPeaks(double distance, double duration_s) {
  const double d = std::abs(distance), h = duration_s;
  return {kQuinticPeakVelocity * d / h, kQuinticPeakAcceleration * d / (h * h),
          kQuinticPeakJerk * d / (h * h * h)};
}

TrajectoryInterpolant::TrajectoryInterpolant(const Trajectory& trajectory)
    : m_interpolation(trajectory.interpolation) {
  requireUsable(trajectory);
  const auto n = static_cast<Eigen::Index>(trajectory.waypoints.size());
  m_positions.resize(trajectory.dof(), n);
  m_times.reserve(static_cast<std::size_t>(n));
  for (Eigen::Index k = 0; k < n; ++k) {
    m_positions.col(k) = trajectory.waypoints[static_cast<std::size_t>(k)].q;
    m_times.push_back(trajectory.waypoints[static_cast<std::size_t>(k)].t_s);
  }
  std::vector<double> durations;
  for (std::size_t k = 1; k < m_times.size(); ++k) durations.push_back(m_times[k] - m_times[k - 1]);
  if (m_interpolation == Interpolation::Pchip)
    m_velocities = pchipVelocities(m_positions, durations);
  else if (m_interpolation == Interpolation::Quintic)
    m_velocities = quinticVelocities(m_positions, durations);
  else
    m_velocities = Eigen::MatrixXd::Zero(m_positions.rows(), n);
}

int TrajectoryInterpolant::segmentAt(double t_s) const {
  if (m_times.size() < 2) return 0;
  const auto it = std::upper_bound(m_times.begin(), m_times.end(), t_s);
  const auto index = static_cast<int>(it - m_times.begin()) - 1;
  return std::clamp(index, 0, static_cast<int>(m_times.size()) - 2);
}

TrajectorySample TrajectoryInterpolant::at(double t_s) const {
  const Eigen::Index dof = m_positions.rows();
  TrajectorySample sample{m_positions.col(0), Eigen::VectorXd::Zero(dof),
                          Eigen::VectorXd::Zero(dof), Eigen::VectorXd::Zero(dof)};
  if (m_times.size() < 2 || !(t_s > startTime())) return sample;
  if (t_s >= endTime()) {
    sample.q = m_positions.col(m_positions.cols() - 1);
    return sample;
  }
  const int k = segmentAt(t_s);
  const double h = m_times[k + 1] - m_times[k];
  const double s = (t_s - m_times[k]) / h;
  for (Eigen::Index j = 0; j < dof; ++j) {
    const double q0 = m_positions(j, k), q1 = m_positions(j, k + 1);
    if (m_interpolation == Interpolation::Pchip) {
      const Cubic c = hermite(q0, q1, m_velocities(j, k), m_velocities(j, k + 1), h);
      sample.q[j] = q0 + s * (c.c1 + s * (c.c2 + s * c.c3));
      sample.v[j] = (c.c1 + s * (2.0 * c.c2 + 3.0 * c.c3 * s)) / h;
      sample.a[j] = (2.0 * c.c2 + 6.0 * c.c3 * s) / (h * h);
      sample.j[j] = 6.0 * c.c3 / (h * h * h);
    } else if (m_interpolation == Interpolation::Quintic) {
      const QuinticSegment c =
          quinticSegment(q0, q1, h * m_velocities(j, k), h * m_velocities(j, k + 1));
      sample.q[j] = c.position(s);
      sample.v[j] = c.slope(s) / h;
      sample.a[j] = c.curvature(s) / (h * h);
      sample.j[j] = c.third(s) / (h * h * h);
    } else {
      const double d = q1 - q0, s2 = s * s;
      sample.q[j] = q0 + d * s2 * s * (10.0 + s * (-15.0 + 6.0 * s));
      sample.v[j] = d * 30.0 * s2 * (1.0 + s * (-2.0 + s)) / h;
      sample.a[j] = d * 60.0 * s * (1.0 + s * (-3.0 + 2.0 * s)) / (h * h);
      sample.j[j] = d * 60.0 * (1.0 + s * (-6.0 + 6.0 * s)) / (h * h * h);
    }
  }
  return sample;
}

Eigen::VectorXd TrajectoryInterpolant::positionAt(double t_s) const { return at(t_s).q; }

std::vector<Waypoint> sampleUniformly(const Trajectory& trajectory, double dt_s) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s))
    throw LoadError("", 0, "sampling", "step " + std::to_string(dt_s) + " s must be positive");
  const TrajectoryInterpolant interpolant(trajectory);
  const double start = interpolant.startTime(), end = interpolant.endTime();
  const double count = std::floor((end - start) / dt_s);
  if (count > 1e8) throw LoadError("", 0, "sampling", "step is too small: over 1e8 samples");
  std::vector<Waypoint> samples;
  samples.reserve(static_cast<std::size_t>(count) + 2);
  for (long i = 0;; ++i) {
    const double t = start + static_cast<double>(i) * dt_s;
    // Within 1e-9 s of the end, the end sample stands in for it (no sliver of a last step).
    if (t >= end - 1e-9) break;
    samples.push_back({t, interpolant.positionAt(t), {}});
  }
  samples.push_back({end, interpolant.positionAt(end), {}});
  return samples;
}

}  // namespace hg
