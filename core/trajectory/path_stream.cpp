#include "core/trajectory/path_stream.hpp"

#include <algorithm>
#include <cmath>

namespace hg {

PathRateLimits pathStreamRates(const MotionLimits& limits, double margin) {
  const double eta = std::clamp(margin, 1e-6, 1.0);
  PathRateLimits rates;
  double a_over_v = INFINITY;
  for (int i = 0; i < limits.dof(); ++i)
    a_over_v = std::min(a_over_v, limits.max_acceleration[i] / limits.max_velocity[i]);
  rates.acceleration = eta * a_over_v;
  // Halve A until the jerk budget left for σ⃛ is a fair share of η·j.
  for (int attempt = 0; attempt < 30; ++attempt) {
    double jerk = INFINITY, share = INFINITY;
    for (int i = 0; i < limits.dof(); ++i) {
      const double v = limits.max_velocity[i];
      jerk = std::min(jerk, (eta * limits.max_jerk[i] -
                             3.0 * (1.0 - eta) * limits.max_acceleration[i] * rates.acceleration) /
                                v);
      share = std::min(share, 0.25 * eta * limits.max_jerk[i] / v);
    }
    rates.jerk = jerk;
    if (jerk >= share) break;
    rates.acceleration *= 0.5;
  }
  return rates;
}

PathStream::PathStream(const Trajectory& trajectory, const PathRateLimits& rates)
    : m_path(trajectory), m_rates(rates) {
  m_dq.setZero(m_path.dof());
  m_ddq.setZero(m_path.dof());
  restart(m_path.startTime());
}

void PathStream::restart(double u_s) {
  const double u = std::clamp(u_s, m_path.startTime(), m_path.endTime());
  m_rate_plan = JerkProfile({u, 0.0, 0.0});
  m_plan_s = 0.0;
  m_planned_rate = 0.0;
  m_moved = false;
  m_finished = false;
  m_published_u.store(u, std::memory_order_release);
  m_published_rate.store(0.0, std::memory_order_release);
  m_ended.store(false, std::memory_order_release);
  m_refused.store(false, std::memory_order_release);
  m_resting.store(true, std::memory_order_release);
}

void PathStream::setRate(double rate) {
  m_requested_rate.store(std::clamp(std::isfinite(rate) ? rate : 0.0, 0.0, 1.0),
                         std::memory_order_release);
}

bool PathStream::refusal(FollowVerdict& out) const {
  if (!m_refused.load(std::memory_order_acquire)) return false;
  out.result = static_cast<FollowResult>(m_refusal_result.load(std::memory_order_relaxed));
  out.joint = m_refusal_joint.load(std::memory_order_relaxed);
  return true;
}

void PathStream::refused(const FollowVerdict& verdict) {
  m_refusal_result.store(static_cast<int>(verdict.result), std::memory_order_relaxed);
  m_refusal_joint.store(verdict.joint, std::memory_order_relaxed);
  m_refused.store(true, std::memory_order_release);
}

void PathStream::planRate(double target) {
  const AxisState now = m_rate_plan.at(m_plan_s);
  const double cruise = m_plan_s - m_rate_plan.duration();
  // State now: past the plan's end the rate cruises at the planned value.
  AxisState state = now;
  if (cruise > 0.0) state = {now.p + m_planned_rate * cruise, m_planned_rate, 0.0};
  m_rate_plan = JerkProfile(state);
  m_plan_s = 0.0;
  m_planned_rate = target;
  if (!m_moved && state.v == 0.0 && state.a == 0.0 && state.p <= m_path.startTime()) {
    // At the path's start q' = q'' = 0, so q̇ = q̈ = 0 whatever σ̇ is: the rate applies at once.
    m_rate_plan = JerkProfile({state.p, target, 0.0});
    return;
  }
  // Jerk-limited change of σ̇ from (v0, a0) to (target, 0): ramp σ̈ to the peak at jerk J,
  // hold it, ramp it to zero. The direction is the one the rate still has to go after the
  // current σ̈ is ramped to zero; the peak solves G = (2·a_p² − a0²)/(2J) + a_p·t_hold.
  const double A = m_rates.acceleration, J = m_rates.jerk;
  const double v_free = state.v + state.a * std::abs(state.a) / (2.0 * J);
  const double d = target >= v_free ? 1.0 : -1.0;
  const double a0 = d * state.a, gain = d * (target - state.v);
  double peak = std::sqrt(std::max(0.0, (2.0 * J * gain + a0 * a0) / 2.0));
  double hold = 0.0;
  if (peak > A) {
    peak = A;
    hold = std::max(0.0, (gain - (2.0 * A * A - a0 * a0) / (2.0 * J)) / A);
  }
  m_rate_plan.append((peak - a0) / J, d * J);
  m_rate_plan.append(hold, 0.0);
  m_rate_plan.append(peak / J, -d * J);
  m_rate_plan.settle(target, 0.0);
}

bool PathStream::next(double cycle_s, Setpoint& out) {
  if (m_finished) return false;
  const double requested = m_requested_rate.load(std::memory_order_acquire);
  if (requested != m_planned_rate) planRate(requested);
  m_plan_s += cycle_s;
  AxisState sigma = m_rate_plan.at(m_plan_s);
  if (const double cruise = m_plan_s - m_rate_plan.duration(); cruise > 0.0)
    sigma = {sigma.p + m_planned_rate * cruise, m_planned_rate, 0.0};
  m_moved = true;
  const double end = m_path.endTime();
  const bool at_end = !(sigma.p < end);
  const double u = std::clamp(sigma.p, m_path.startTime(), end);
  // q̇ = q'·σ̇, q̈ = q''·σ̇² + q'·σ̈ (chain rule along the path).
  m_path.evaluate(u, out.position, m_dq, m_ddq);
  if (at_end) {
    out.velocity.setZero(m_path.dof());
    out.acceleration.setZero(m_path.dof());
    m_finished = true;
  } else {
    out.velocity = m_dq * sigma.v;
    out.acceleration = m_ddq * (sigma.v * sigma.v) + m_dq * sigma.a;
  }
  m_published_u.store(u, std::memory_order_release);
  m_published_rate.store(at_end ? 0.0 : sigma.v, std::memory_order_release);
  m_resting.store(at_end || (sigma.v == 0.0 && sigma.a == 0.0), std::memory_order_release);
  if (at_end) m_ended.store(true, std::memory_order_release);
  return true;
}

}  // namespace hg
