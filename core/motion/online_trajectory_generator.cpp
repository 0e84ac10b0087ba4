#include "core/motion/online_trajectory_generator.hpp"

#include <algorithm>
#include <cmath>

#include "core/common/error.hpp"

namespace hg {
namespace {

/// Slack of the position checks, rad: absorbs the rounding of plans that end exactly on a limit
/// (the setpoint itself is clamped into the limits).
constexpr double kLimitSlack = 1e-10;
/// Plans shorter than the slowest joint's by less than this are not stretched, s.
constexpr double kSyncTolerance = 1e-9;

}  // namespace

bool isValidTarget(const MotionLimits& limits, const JointVector& target) {
  if (target.size() != limits.lower.size()) return false;
  for (int i = 0; i < target.size(); ++i)
    if (!std::isfinite(target[i]) || target[i] < limits.lower[i] || target[i] > limits.upper[i])
      return false;
  return true;
}

OnlineTrajectoryGenerator::OnlineTrajectoryGenerator(const MotionLimits& limits, double cycle_s,
                                                     double position_tolerance_rad)
    : m_limits(limits),
      m_cycle_s(cycle_s),
      m_tolerance_rad(position_tolerance_rad),
      m_dof(limits.dof()) {
  if (const Result<void> valid = limits.validate(); !valid)
    throw LoadError("", 0, "motion limits", valid.error().text());
  if (!(cycle_s > 0.0 && std::isfinite(cycle_s)))
    throw LoadError("", 0, "motion limits",
                    "cycle_s = " + std::to_string(cycle_s) + " must be positive");
  reset(JointVector::Zero(m_dof));
}

void OnlineTrajectoryGenerator::reset(const JointVector& position) {
  if (position.size() != m_dof || !position.allFinite()) return;
  m_position = position.cwiseMax(m_limits.lower).cwiseMin(m_limits.upper);
  m_velocity.setZero(m_dof);
  m_acceleration.setZero(m_dof);
  m_target = m_position;
  for (int i = 0; i < m_dof; ++i) {
    m_plan[i] = JerkProfile(state(i));
    m_plan_start_s[i] = 0.0;
    m_complete[i] = true;
  }
  m_cycles = 0;
  m_needs_replan = false;
  m_stop_requested = false;
  m_status = MotionStatus::Reached;
}

bool OnlineTrajectoryGenerator::setTarget(const JointVector& target) {
  if (!isValidTarget(m_limits, target)) return false;
  if (m_stop_requested || target != m_target) {
    m_target = target;
    m_stop_requested = false;
    m_needs_replan = true;
  }
  return true;
}

void OnlineTrajectoryGenerator::requestStop() {
  if (m_stop_requested) return;
  m_stop_requested = true;
  brake();
  m_needs_replan = false;
  updateStatus();
}

void OnlineTrajectoryGenerator::setVelocityScale(double scale) {
  if (!(scale > 0.0)) return;
  scale = std::min(scale, 1.0);
  if (scale == m_scale) return;
  m_scale = scale;
  m_needs_replan = true;
}

JointVector OnlineTrajectoryGenerator::scaledVelocityLimits() const {
  return m_scale * m_limits.max_velocity;
}

void OnlineTrajectoryGenerator::brake() {
  for (int i = 0; i < m_dof; ++i) {
    m_plan[i] = planStop(state(i), axisLimits(i, 0.0));
    m_plan_start_s[i] = 0.0;
    m_complete[i] = false;
  }
  m_cycles = 0;
  m_needs_replan = true;
}

void OnlineTrajectoryGenerator::replan(const JointVector& velocity_limit) {
  if (m_stop_requested) {
    brake();
    m_needs_replan = false;
    updateStatus();
    return;
  }
  m_cycles = 0;
  m_needs_replan = false;
  std::array<AxisLimits, kMaxJoints> limits;
  std::array<RestTargetPlanner, kMaxJoints> planners;
  double slowest_s = 0.0;
  for (int i = 0; i < m_dof; ++i) {
    const double u = velocity_limit.size() == m_dof ? velocity_limit[i] : 0.0;
    limits[i] = axisLimits(i, u > 0.0 ? std::min(u, m_scale * m_limits.max_velocity[i]) : 0.0);
    planners[i] = RestTargetPlanner(state(i), m_target[i], limits[i]);
    m_plan_start_s[i] = 0.0;
    m_complete[i] = planners[i].planFastest(m_plan[i]);
    if (m_complete[i])
      slowest_s = std::max(slowest_s, m_plan[i].duration());
    else
      m_needs_replan = true;  // starved of speed: retry next cycle
  }
  // Synchronise: stretch the faster joints to the slowest joint's duration.
  for (int i = 0; i < m_dof; ++i)
    if (m_complete[i] && m_plan[i].duration() < slowest_s - kSyncTolerance)
      planners[i].planStretched(slowest_s, m_plan[i]);
  // A plan that would leave the position limits (a target jump against a fast motion) brakes
  // first; the joint replans from rest once stopped.
  for (int i = 0; i < m_dof; ++i) {
    const PositionRange range = m_plan[i].positionRange();
    if (range.min < m_limits.lower[i] - kLimitSlack ||
        range.max > m_limits.upper[i] + kLimitSlack) {
      m_plan[i] = planStop(state(i), limits[i]);
      m_complete[i] = false;
      ++m_position_brakes;
    }
  }
  updateStatus();
}

void OnlineTrajectoryGenerator::advance() {
  ++m_cycles;
  const double t = planTime();
  for (int i = 0; i < m_dof; ++i) {
    AxisState next = m_plan[i].at(t - m_plan_start_s[i]);
    if (!stopsWithinLimits(i, next)) {
      // The current setpoint's shortest stop stays within the limits (this check, one cycle
      // earlier), and so does every state along it: brake from here instead.
      m_plan[i] = planStop(state(i), axisLimits(i, 0.0));
      m_plan_start_s[i] = t - m_cycle_s;
      m_complete[i] = false;
      ++m_position_brakes;
      next = m_plan[i].at(m_cycle_s);
    }
    m_position[i] = std::clamp(next.p, m_limits.lower[i], m_limits.upper[i]);
    m_velocity[i] = next.v;
    m_acceleration[i] = next.a;
  }
  if (!m_stop_requested)
    for (int i = 0; i < m_dof; ++i)
      if (!m_complete[i] && t >= m_plan_start_s[i] + m_plan[i].duration()) m_needs_replan = true;
  updateStatus();
}

MotionStatus OnlineTrajectoryGenerator::step() {
  if (m_needs_replan) replan(scaledVelocityLimits());
  advance();
  return m_status;
}

FollowVerdict OnlineTrajectoryGenerator::checkFollow(const Setpoint& setpoint) const {
  constexpr double kSlack = 1e-9;      // relative, of each bound
  constexpr double kAbsolute = 1e-12;  // rad (and per second): rounding of the path's samples
  const JointVector& p = setpoint.position;
  const JointVector& v = setpoint.velocity;
  const JointVector& a = setpoint.acceleration;
  if (p.size() != m_dof || v.size() != m_dof || a.size() != m_dof || !p.allFinite() ||
      !v.allFinite() || !a.allFinite())
    return {FollowResult::WrongSize, -1};
  const double T = m_cycle_s;
  const auto within = [](double value, double bound) {
    return std::abs(value) <= bound * (1.0 + kSlack) + kAbsolute;
  };
  for (int i = 0; i < m_dof; ++i) {
    if (p[i] < m_limits.lower[i] - kLimitSlack || p[i] > m_limits.upper[i] + kLimitSlack)
      return {FollowResult::OutsideLimits, i};
    if (!within(v[i], m_scale * m_limits.max_velocity[i])) return {FollowResult::TooFast, i};
    if (!within(a[i], m_limits.max_acceleration[i])) return {FollowResult::TooMuchAcceleration, i};
    const double j = m_limits.max_jerk[i];
    const double p0 = m_position[i], v0 = m_velocity[i], a0 = m_acceleration[i];
    if (!within(a[i] - a0, j * T) || !within(v[i] - v0 - a0 * T, j * T * T / 2.0) ||
        !within(p[i] - p0 - v0 * T - a0 * T * T / 2.0, j * T * T * T / 6.0))
      return {FollowResult::Discontinuous, i};
    if (!stopsWithinLimits(i, {p[i], v[i], a[i]})) return {FollowResult::NoStopInLimits, i};
  }
  return {};
}

void OnlineTrajectoryGenerator::adopt(const Setpoint& setpoint) {
  m_position = setpoint.position.cwiseMax(m_limits.lower).cwiseMin(m_limits.upper);
  m_velocity = setpoint.velocity;
  m_acceleration = setpoint.acceleration;
  m_target = m_position;
  for (int i = 0; i < m_dof; ++i) {
    m_plan[i] = JerkProfile(state(i));
    m_plan_start_s[i] = 0.0;
    m_complete[i] = true;
  }
  m_cycles = 0;
  m_stop_requested = false;
  const bool at_rest = m_velocity.isZero(0.0) && m_acceleration.isZero(0.0);
  m_needs_replan = !at_rest;  // should no setpoint follow: brake and settle on this one
  m_status = at_rest ? MotionStatus::Reached : MotionStatus::Moving;
}

double OnlineTrajectoryGenerator::remainingPeakSpeed(int joint) const {
  return m_plan[joint].peakSpeed(planTime() - m_plan_start_s[joint]);
}

double OnlineTrajectoryGenerator::planPeakSpeed(int joint) const {
  return m_plan[joint].peakSpeed(0.0);
}

double OnlineTrajectoryGenerator::velocityEnvelope(int joint) const {
  return hg::velocityEnvelope(state(joint), m_limits.max_jerk[joint]);
}

double OnlineTrajectoryGenerator::stopPosition(int joint) const {
  return hg::stopPosition(state(joint), axisLimits(joint, 0.0));
}

void OnlineTrajectoryGenerator::requestReplan() { m_needs_replan = true; }

AxisState OnlineTrajectoryGenerator::state(int joint) const {
  return {m_position[joint], m_velocity[joint], m_acceleration[joint]};
}

AxisLimits OnlineTrajectoryGenerator::axisLimits(int joint, double velocity) const {
  return {velocity, m_limits.max_acceleration[joint], m_limits.max_jerk[joint]};
}

bool OnlineTrajectoryGenerator::stopsWithinLimits(int joint, const AxisState& state) const {
  const double lower = m_limits.lower[joint], upper = m_limits.upper[joint];
  if (!std::isfinite(lower) && !std::isfinite(upper)) return true;
  const PositionRange range = planStop(state, axisLimits(joint, 0.0)).positionRange();
  return range.min >= lower - kLimitSlack && range.max <= upper + kLimitSlack;
}

void OnlineTrajectoryGenerator::updateStatus() {
  const double t = planTime();
  bool ended = true, complete = true;
  for (int i = 0; i < m_dof; ++i) {
    ended = ended && t >= m_plan_start_s[i] + m_plan[i].duration();
    complete = complete && m_complete[i];
  }
  if (m_stop_requested) {
    m_status = ended ? MotionStatus::Stopped : MotionStatus::Stopping;
  } else if (ended && complete && !m_needs_replan &&
             (m_position - m_target).cwiseAbs().maxCoeff() <= m_tolerance_rad) {
    m_status = MotionStatus::Reached;
  } else {
    m_status = MotionStatus::Moving;
  }
}

}  // namespace hg
