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
    : PathStream(trajectory, rates, nullptr) {}

PathStream::PathStream(const Trajectory& trajectory, const PathRateLimits& rates,
                       std::shared_ptr<const ClearanceFeed> clearance)
    : m_path(trajectory), m_rates(rates), m_feed(std::move(clearance)) {
  m_dq.setZero(m_path.dof());
  m_ddq.setZero(m_path.dof());
  m_q_ahead.setZero(m_path.dof());
  m_dq_scratch.setZero(m_path.dof());
  m_ddq_scratch.setZero(m_path.dof());
  m_governor.pairs = GovernedPairs::Operator;
  m_governor.stop_position.setZero(m_path.dof());
  restart(m_path.startTime());
}

void PathStream::restart(double u_s) {
  const double u = std::clamp(u_s, m_path.startTime(), m_path.endTime());
  m_rate_plan = JerkProfile({u, 0.0, 0.0});
  m_plan_s = 0.0;
  m_planned_rate = 0.0;
  m_moved = false;
  m_finished = false;
  m_operator_hold = false;
  m_operator_scale = 1.0;
  m_operator_verdict = {};
  m_published_hold.store(false, std::memory_order_release);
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

namespace {

/// Jerk-limited change of σ̇ from `state` to (target, 0): ramp σ̈ to the peak at jerk J, hold
/// it, ramp it to zero. The direction is the one the rate still has to go after the current σ̈
/// is ramped to zero; the peak solves G = (2·a_p² − a0²)/(2J) + a_p·t_hold.
JerkProfile ratePlan(const AxisState& state, double target, const PathRateLimits& rates) {
  JerkProfile plan(state);
  const double A = rates.acceleration, J = rates.jerk;
  const double v_free = state.v + state.a * std::abs(state.a) / (2.0 * J);
  const double d = target >= v_free ? 1.0 : -1.0;
  const double a0 = d * state.a, gain = d * (target - state.v);
  double peak = std::sqrt(std::max(0.0, (2.0 * J * gain + a0 * a0) / 2.0));
  double hold = 0.0;
  if (peak > A) {
    peak = A;
    hold = std::max(0.0, (gain - (2.0 * A * A - a0 * a0) / (2.0 * J)) / A);
  }
  plan.append((peak - a0) / J, d * J);
  plan.append(hold, 0.0);
  plan.append(peak / J, -d * J);
  plan.settle(target, 0.0);
  return plan;
}

}  // namespace

AxisState PathStream::rateAt(double t_s) const {
  AxisState sigma = m_rate_plan.at(t_s);
  if (const double cruise = t_s - m_rate_plan.duration(); cruise > 0.0)
    sigma = {sigma.p + m_planned_rate * cruise, m_planned_rate, 0.0};
  return sigma;
}

void PathStream::planRate(double target) {
  const AxisState state = rateAt(m_plan_s);
  m_plan_s = 0.0;
  m_planned_rate = target;
  if (!m_moved && state.v == 0.0 && state.a == 0.0 && state.p <= m_path.startTime()) {
    // At the path's start q' = q'' = 0, so q̇ = q̈ = 0 whatever σ̇ is: the rate applies at once.
    m_rate_plan = JerkProfile({state.p, target, 0.0});
    return;
  }
  m_rate_plan = ratePlan(state, target, m_rates);
}

double PathStream::brakeEnd(const AxisState& sigma) const {
  if (sigma.v == 0.0 && sigma.a == 0.0) return std::min(sigma.p, m_path.endTime());
  return std::min(ratePlan(sigma, 0.0, m_rates).end().p, m_path.endTime());
}

ClearanceVerdict PathStream::governOperator(const AxisState& sigma, double margin_m,
                                            double cycle_s) {
  // Looking ahead along the path gives the direction the motion goes, at rest too.
  constexpr double kLookaheadS = 0.25;
  const double end = m_path.endTime();
  const double u = std::clamp(sigma.p, m_path.startTime(), end);
  const double stop = std::max(brakeEnd(sigma), u);
  m_path.evaluate(u, m_governor.q, m_dq_scratch, m_ddq_scratch);
  m_governor.velocity = m_dq_scratch * sigma.v;
  m_path.evaluate(stop, m_governor.stop_position, m_dq_scratch, m_ddq_scratch);
  m_path.evaluate(std::min(std::max(stop, u + kLookaheadS), end), m_q_ahead, m_dq_scratch,
                  m_ddq_scratch);
  m_governor.target = m_q_ahead;
  m_governor.cycle_s = cycle_s;
  m_governor.stop_margin_m = margin_m;
  m_governor.second_order = false;  // the filter's check at the shortest stop keeps the bound
  return governClearance(m_snapshot, m_governor);
}

bool PathStream::next(double cycle_s, Setpoint& out) {
  if (m_finished) return false;
  const double requested = m_requested_rate.load(std::memory_order_acquire);
  if (m_feed) m_feed->readSnapshot(m_snapshot, m_snapshot_seq);
  const bool governed = m_feed && m_snapshot.valid && m_snapshot.q.size() == m_path.dof();
  const auto stepped = [](double scale) {
    return std::min(std::floor(scale / kOperatorScaleStep) * kOperatorScaleStep, 1.0);
  };
  // The operator's pairs where the last setpoint went: the speed scale, or a hold.
  const AxisState sent = rateAt(m_plan_s);
  if (!governed) {
    m_operator_hold = false;
    m_operator_scale = 1.0;
    m_operator_verdict = {};
  } else if (!m_operator_hold || m_resting.load(std::memory_order_relaxed)) {
    // Held at rest, it goes on once the pairs clear the stop by the resume margin.
    const bool clear =
        !m_operator_hold || !governOperator(sent, kOperatorResumeMarginM, cycle_s).blocked;
    if (clear) {
      const ClearanceVerdict here = governOperator(sent, kOperatorBrakeMarginM, cycle_s);
      m_operator_scale = stepped(here.scale);
      m_operator_verdict = here;
      // A block without a pair is a snapshot measured elsewhere: the filter refuses on it.
      m_operator_hold = here.object_a >= 0 && (here.blocked || m_operator_scale <= 0.0);
    }
  }
  // The plan that brought the last setpoint: a brake for the operator starts from it.
  const JerkProfile sent_plan = m_rate_plan;
  const double sent_plan_s = m_plan_s, sent_rate = m_planned_rate;
  const auto target = [&] { return m_operator_hold ? 0.0 : requested * m_operator_scale; };
  if (target() != m_planned_rate) planRate(target());
  AxisState sigma = rateAt(m_plan_s + cycle_s);
  if (governed && !m_operator_hold) {
    // Would braking along the path from the next setpoint still end clear of the operator?
    const ClearanceVerdict ahead = governOperator(sigma, kOperatorBrakeMarginM, cycle_s);
    if (ahead.object_a >= 0 && ahead.blocked) {
      m_operator_hold = true;  // no: brake from the last one, whose brake was clear
      m_operator_verdict = ahead;
      m_rate_plan = sent_plan;
      m_plan_s = sent_plan_s;
      m_planned_rate = sent_rate;
      planRate(0.0);
      sigma = rateAt(m_plan_s + cycle_s);
    }
  }
  if (m_operator_hold) {
    m_operator_verdict.scale = 0.0;
    m_operator_verdict.blocked = true;
  } else {
    m_operator_verdict.scale = m_operator_scale;
    m_operator_verdict.blocked = false;
  }
  m_plan_s += cycle_s;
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
  out.clearance = governed ? m_operator_verdict : ClearanceVerdict{};
  m_published_u.store(u, std::memory_order_release);
  m_published_rate.store(at_end ? 0.0 : sigma.v, std::memory_order_release);
  m_resting.store(at_end || (sigma.v == 0.0 && sigma.a == 0.0), std::memory_order_release);
  m_published_hold.store(m_operator_hold, std::memory_order_release);
  if (at_end) m_ended.store(true, std::memory_order_release);
  return true;
}

}  // namespace hg
