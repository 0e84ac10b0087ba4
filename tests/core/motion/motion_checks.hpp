#pragma once
// Ground truth and invariant checks shared by the motion tests: the analytic jerk-limited
// minimum times (written out here, independently of core/motion) and a per-cycle limit checker.

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "core/motion/joint_vector.hpp"
#include "core/motion/motion_types.hpp"

namespace hg::test {

/// Minimum time of a rest-to-rest move over `distance` with limits v, a, j (the classic
/// 7-segment profile): accelerate to the peak, cruise, decelerate.
inline double restToRestTime(double distance, double v, double a, double j) {
  distance = std::abs(distance);
  if (distance == 0.0) return 0.0;
  // Time to reach speed w from rest (and back): 2·sqrt(w/j) without, w/a + a/j with a plateau.
  auto ramp = [&](double w) { return w <= a * a / j ? 2.0 * std::sqrt(w / j) : w / a + a / j; };
  if (v * ramp(v) <= distance) return 2.0 * ramp(v) + (distance - v * ramp(v)) / v;
  // No cruise: the peak w covers w·ramp(w) = distance.
  double w = std::cbrt(distance * distance * j / 4.0);  // w^{3/2}·2/sqrt(j) = distance
  if (w > a * a / j) w = 0.5 * a * (-a / j + std::sqrt(a * a / (j * j) + 4.0 * distance / a));
  return 2.0 * ramp(w);
}

/// Upper bound of the shortest stop from (v, acc): ramp the acceleration to −a_max, hold,
/// release: (|acc| + a)/j + (|v| + acc²/(2j))/a.
inline double stopTimeBound(double v, double acc, double a, double j) {
  return (std::abs(acc) + a) / j + (std::abs(v) + acc * acc / (2.0 * j)) / a;
}

/// Checks one setpoint per cycle against the limits; the jerk from finite differences of the
/// acceleration. Records the first violation.
class LimitChecker {
 public:
  LimitChecker(const MotionLimits& limits, double cycle_s) : m_limits(limits), m_cycle_s(cycle_s) {}

  void restart() { m_has_previous = false; }

  /// Returns false (and remembers why) on the first violation.
  bool check(const JointVector& p, const JointVector& v, const JointVector& a) {
    if (!m_failure.empty()) return false;
    const int n = static_cast<int>(m_limits.lower.size());
    if (p.size() != n || v.size() != n || a.size() != n) return fail("wrong size", 0, 0, 0);
    for (int i = 0; i < n; ++i) {
      if (!std::isfinite(p[i]) || !std::isfinite(v[i]) || !std::isfinite(a[i]))
        return fail("not finite", i, p[i], 0);
      if (p[i] < m_limits.lower[i] || p[i] > m_limits.upper[i])
        return fail("position", i, p[i],
                    p[i] < m_limits.lower[i] ? m_limits.lower[i] : m_limits.upper[i]);
      const double vmax = m_limits.max_velocity[i], amax = m_limits.max_acceleration[i],
                   jmax = m_limits.max_jerk[i];
      if (std::abs(v[i]) > vmax * (1.0 + 1e-9)) return fail("velocity", i, v[i], vmax);
      if (std::abs(a[i]) > amax * (1.0 + 1e-9)) return fail("acceleration", i, a[i], amax);
      if (m_has_previous) {
        const double jerk = (a[i] - m_previous_a[i]) / m_cycle_s;
        if (std::abs(jerk) > jmax * (1.0 + 1e-9) + 1e-9 * amax / m_cycle_s)
          return fail("jerk", i, jerk, jmax);
      }
      m_worst_velocity = std::max(m_worst_velocity, std::abs(v[i]) / vmax);
      m_worst_acceleration = std::max(m_worst_acceleration, std::abs(a[i]) / amax);
      if (m_has_previous)
        m_worst_jerk =
            std::max(m_worst_jerk, std::abs(a[i] - m_previous_a[i]) / (m_cycle_s * jmax));
    }
    m_previous_a = a;
    m_has_previous = true;
    return true;
  }

  bool failed() const { return !m_failure.empty(); }
  const std::string& failure() const { return m_failure; }
  /// Largest |v|/v_max, |a|/a_max, |jerk|/j_max seen (1 = at the limit).
  double worstVelocity() const { return m_worst_velocity; }
  double worstAcceleration() const { return m_worst_acceleration; }
  double worstJerk() const { return m_worst_jerk; }

 private:
  bool fail(const char* what, int joint, double value, double limit) {
    std::ostringstream text;
    text.precision(17);
    text << what << " limit broken at joint " << joint << ": " << value << " vs " << limit;
    m_failure = text.str();
    return false;
  }

  const MotionLimits& m_limits;
  double m_cycle_s;
  JointVector m_previous_a;
  bool m_has_previous = false;
  std::string m_failure;
  double m_worst_velocity = 0.0, m_worst_acceleration = 0.0, m_worst_jerk = 0.0;
};

}  // namespace hg::test
