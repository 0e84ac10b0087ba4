#include "core/motion/jerk_profile.hpp"

#include <algorithm>
#include <cmath>

namespace hg {
namespace {

/// Positions closer than this count as equal when deciding that the shortest stop ends on the
/// target, rad. Far below any position tolerance, far above the rounding of a plan.
constexpr double kSameDistance = 1e-12;

/// Three constant-jerk segments that change (v0, a0) into (vf, 0).
struct Phase {
  std::array<double, 3> duration{};
  std::array<double, 3> jerk{};
};

/// Distance and time covered by a phase.
struct Travel {
  double distance = 0.0;
  double time = 0.0;
};

/// The velocity reached by ramping the acceleration to zero at full jerk.
double naturalVelocity(double v, double a, double jerk) {
  return v + a * std::abs(a) / (2.0 * jerk);
}

/// Minimum-time change from (v0, a0) to (vf, 0) with |a| ≤ A and |jerk| ≤ J: ramp the
/// acceleration towards ±a_p, hold it, ramp it back to zero. a_p follows from the velocity
/// change vf − v0 = (2·a_p² − a0²) / (2J) + a_p·t_hold.
Phase velocityChange(double v0, double a0, double vf, double A, double J) {
  const double s = vf >= naturalVelocity(v0, a0, J) ? 1.0 : -1.0;
  v0 *= s;
  vf *= s;
  a0 = std::clamp(s * a0, -A, A);
  Phase phase;
  const double peak = std::sqrt(std::max((vf - v0) * J + 0.5 * a0 * a0, 0.0));
  if (peak <= A) {
    phase.duration = {std::max((peak - a0) / J, 0.0), 0.0, peak / J};
  } else {
    const double hold = (vf - v0 - (2.0 * A * A - a0 * a0) / (2.0 * J)) / A;
    phase.duration = {std::max((A - a0) / J, 0.0), std::max(hold, 0.0), A / J};
  }
  phase.jerk = {s * J, 0.0, -s * J};
  return phase;
}

Travel travel(const Phase& phase, double v, double a) {
  Travel result;
  for (int k = 0; k < 3; ++k) {
    const double t = phase.duration[k], j = phase.jerk[k];
    result.distance += t * (v + t * (0.5 * a + t * j / 6.0));
    v += t * (a + 0.5 * t * j);
    a += t * j;
    result.time += t;
  }
  return result;
}

/// Distance of the shortest stop from (v ≥ 0, a = 0): the symmetric profile covers v·T/2.
double restStopDistance(double v, double A, double J) {
  return v <= A * A / J ? v * std::sqrt(v / J) : 0.5 * v * (A / J + v / A);
}

/// Duration of the shortest stop from (v ≥ 0, a = 0).
double restStopTime(double v, double A, double J) {
  return v <= A * A / J ? 2.0 * std::sqrt(v / J) : A / J + v / A;
}

/// Root of f, given f(lo) ≤ 0 < f(hi), by the Illinois variant of regula falsi (superlinear,
/// bracket kept). Stops when the bracket is narrower than x_tolerance (returns its end with
/// f ≤ 0) or when |f| ≤ f_tolerance (returns that point).
template <typename F>
double solveBracketed(const F& f, double lo, double f_lo, double hi, double f_hi,
                      double x_tolerance, double f_tolerance) {
  int kept = 0;  // +1: hi was kept by the last step, −1: lo was
  for (int iteration = 0; iteration < 100 && hi - lo > x_tolerance; ++iteration) {
    double x = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
    if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
    const double fx = f(x);
    if (std::abs(fx) <= f_tolerance) return x;
    if (fx < 0.0) {
      lo = x;
      f_lo = fx;
      if (kept == 1) f_hi *= 0.5;
      kept = 1;
    } else {
      hi = x;
      f_hi = fx;
      if (kept == -1) f_lo *= 0.5;
      kept = -1;
    }
  }
  return lo;
}

}  // namespace

JerkProfile::JerkProfile(const AxisState& start) { m_state[0] = start; }

void JerkProfile::append(double duration_s, double jerk) {
  if (!(duration_s > 0.0) || m_count == kMaxSegments) return;
  const AxisState& s = m_state[m_count];
  const double t = duration_s;
  AxisState& e = m_state[m_count + 1];
  e.p = s.p + t * (s.v + t * (0.5 * s.a + t * jerk / 6.0));
  e.v = s.v + t * (s.a + 0.5 * t * jerk);
  e.a = s.a + t * jerk;
  m_jerk[m_count] = jerk;
  m_start_s[m_count + 1] = m_start_s[m_count] + t;
  ++m_count;
}

void JerkProfile::settle(double velocity, double acceleration) {
  m_state[m_count].v = velocity;
  m_state[m_count].a = acceleration;
}

void JerkProfile::endAtRest(double position) { m_state[m_count] = {position, 0.0, 0.0}; }

AxisState JerkProfile::at(double t_s) const {
  if (!(t_s > 0.0)) return m_state[0];
  if (t_s >= duration()) return m_state[m_count];
  int k = 0;
  while (t_s >= m_start_s[k + 1]) ++k;
  const AxisState& s = m_state[k];
  const double t = t_s - m_start_s[k], j = m_jerk[k];
  return {s.p + t * (s.v + t * (0.5 * s.a + t * j / 6.0)), s.v + t * (s.a + 0.5 * t * j),
          s.a + t * j};
}

PositionRange JerkProfile::positionRange() const {
  PositionRange range{m_state[0].p, m_state[0].p};
  auto include = [&range](double p) {
    range.min = std::min(range.min, p);
    range.max = std::max(range.max, p);
  };
  for (int k = 0; k < m_count; ++k) {
    const AxisState& s = m_state[k];
    const double duration = m_start_s[k + 1] - m_start_s[k], j = m_jerk[k];
    auto includeAt = [&](double t) {
      if (t > 0.0 && t < duration) include(s.p + t * (s.v + t * (0.5 * s.a + t * j / 6.0)));
    };
    // Extremes where v(t) = v + a·t + j·t²/2 crosses zero.
    if (j != 0.0) {
      const double disc = s.a * s.a - 2.0 * j * s.v;
      if (disc >= 0.0) {
        const double root = std::sqrt(disc);
        includeAt((-s.a - root) / j);
        includeAt((-s.a + root) / j);
      }
    } else if (s.a != 0.0) {
      includeAt(-s.v / s.a);
    }
    include(m_state[k + 1].p);
  }
  return range;
}

double JerkProfile::peakSpeed(double from_s) const {
  double peak = std::abs(at(from_s).v);
  for (int k = 0; k < m_count; ++k) {
    if (m_start_s[k + 1] <= from_s) continue;
    const AxisState& s = m_state[k];
    const double j = m_jerk[k];
    peak = std::max(peak, std::abs(m_state[k + 1].v));
    // |v| peaks inside a segment where a(t) = a + j·t crosses zero.
    if (j != 0.0) {
      const double t = -s.a / j;
      if (t > 0.0 && m_start_s[k] + t > from_s && m_start_s[k] + t < m_start_s[k + 1])
        peak = std::max(peak, std::abs(s.v + t * (s.a + 0.5 * t * j)));
    }
  }
  return peak;
}

double velocityEnvelope(const AxisState& state, double jerk) {
  return std::max(std::abs(state.v), std::abs(naturalVelocity(state.v, state.a, jerk)));
}

JerkProfile planStop(const AxisState& state, const AxisLimits& limits) {
  JerkProfile profile(state);
  const Phase stop = velocityChange(state.v, state.a, 0.0, limits.acceleration, limits.jerk);
  for (int k = 0; k < 3; ++k) profile.append(stop.duration[k], stop.jerk[k]);
  profile.endAtRest(profile.end().p);
  return profile;
}

double stopPosition(const AxisState& state, const AxisLimits& limits) {
  const Phase stop = velocityChange(state.v, state.a, 0.0, limits.acceleration, limits.jerk);
  return state.p + travel(stop, state.v, state.a).distance;
}

RestTargetPlanner::RestTargetPlanner(const AxisState& state, double target,
                                     const AxisLimits& limits)
    : m_start(state),
      m_target(target),
      m_velocity_limit(limits.velocity > 0.0 ? limits.velocity : 0.0),
      m_A(limits.acceleration),
      m_J(limits.jerk) {
  // Mirror when the target lies behind the shortest stop: then every profile of the family has a
  // peak v_p ≥ 0 and m_distance ≥ displacement(0), the shortest stop's distance.
  const double stop =
      travel(velocityChange(state.v, state.a, 0.0, m_A, m_J), state.v, state.a).distance;
  const double to_target = target - state.p;
  m_sign = to_target >= stop ? 1.0 : -1.0;
  m_v0 = m_sign * state.v;
  m_a0 = m_sign * state.a;
  m_distance = m_sign * to_target;
}

bool RestTargetPlanner::needsMotion() const {
  return m_distance - displacement(0.0) > kSameDistance;
}

double RestTargetPlanner::displacement(double peak) const {
  return travel(velocityChange(m_v0, m_a0, peak, m_A, m_J), m_v0, m_a0).distance +
         restStopDistance(peak, m_A, m_J);
}

double RestTargetPlanner::cruiseDuration(double speed, bool& feasible) const {
  const Travel change = travel(velocityChange(m_v0, m_a0, speed, m_A, m_J), m_v0, m_a0);
  const double rest = m_distance - change.distance - restStopDistance(speed, m_A, m_J);
  feasible = rest >= -kSameDistance;
  return change.time + restStopTime(speed, m_A, m_J) + std::max(rest, 0.0) / speed;
}

void RestTargetPlanner::solveFastest() {
  m_solved = true;
  m_cruise_s = 0.0;
  const double limit = m_velocity_limit;
  const double at_limit = displacement(limit);
  if (at_limit <= m_distance) {
    m_peak = limit;
    m_cruise_s = (m_distance - at_limit) / limit;
    return;
  }
  // displacement(0) ≤ distance < displacement(limit): bracket a root. Where the acceleration
  // ramps to zero at w (0 < w < limit), the family splits into the braking branch [0, w] and the
  // accelerating branch [w, limit]; the latter is monotonic and faster, so prefer it.
  double lo = 0.0, hi = limit;
  const double w = naturalVelocity(m_v0, m_a0, m_J);
  if (w > 0.0 && w < limit) {
    if (displacement(w) <= m_distance)
      lo = w;
    else
      hi = w;
  }
  auto excess = [this](double peak) { return displacement(peak) - m_distance; };
  m_peak = solveBracketed(excess, lo, excess(lo), hi, excess(hi), 1e-13 * limit,
                          1e-14 * (1.0 + m_distance));
  // A residual distance becomes a short cruise, so the profile ends on the target exactly.
  const double rest = m_distance - displacement(m_peak);
  if (rest > 0.0 && m_peak > 1e-9 * limit) m_cruise_s = rest / m_peak;
}

void RestTargetPlanner::build(double peak, double cruise_s, JerkProfile& profile) const {
  profile = JerkProfile(m_start);
  const Phase change = velocityChange(m_v0, m_a0, peak, m_A, m_J);
  for (int k = 0; k < 3; ++k) profile.append(change.duration[k], m_sign * change.jerk[k]);
  profile.settle(m_sign * peak, 0.0);
  profile.append(cruise_s, 0.0);
  const Phase stop = velocityChange(peak, 0.0, 0.0, m_A, m_J);
  for (int k = 0; k < 3; ++k) profile.append(stop.duration[k], m_sign * stop.jerk[k]);
  profile.endAtRest(m_target);
}

bool RestTargetPlanner::planFastest(JerkProfile& profile) {
  if (!needsMotion()) {
    build(0.0, 0.0, profile);  // the shortest stop ends on the target
    return true;
  }
  if (m_velocity_limit <= 0.0) {
    profile = planStop(m_start, {0.0, m_A, m_J});
    return false;
  }
  if (!m_solved) solveFastest();
  build(m_peak, m_cruise_s, profile);
  return true;
}

bool RestTargetPlanner::planStretched(double duration_s, JerkProfile& profile) {
  if (m_velocity_limit <= 0.0 || !needsMotion()) return false;
  if (!m_solved) solveFastest();
  bool feasible = true;
  const double fastest = m_peak;
  if (cruiseDuration(fastest, feasible) >= duration_s) return false;
  // Duration as a function of the cruise speed u is close to c + distance/u: solve in s = 1/u,
  // where it is nearly linear. From rest it decreases strictly with u; elsewhere the bracket
  // still holds. First lower u until the profile is long enough (first guess distance/T).
  double hi = fastest, lo = 0.5 * fastest, lo_duration = 0.0;
  if (const double guess = m_distance / duration_s; guess > 1e-9 * fastest)
    lo = std::min(lo, guess);
  for (int halving = 0; halving < 80; ++halving, lo *= 0.5) {
    lo_duration = cruiseDuration(lo, feasible);
    if (!feasible) return false;
    if (lo_duration >= duration_s) break;
    hi = lo;
  }
  if (lo_duration < duration_s) return false;
  bool all_feasible = true;
  auto excess = [&](double slowness) {  // duration(1/s) − T, increasing in s = 1/u
    bool ok = true;
    const double d = cruiseDuration(1.0 / slowness, ok);
    all_feasible = all_feasible && ok;
    return d - duration_s;
  };
  const double slowness = solveBracketed(excess, 1.0 / hi, excess(1.0 / hi), 1.0 / lo,
                                         lo_duration - duration_s, 1e-14 / lo, 1e-10 * duration_s);
  if (!all_feasible) return false;
  const double speed = 1.0 / slowness;
  const Travel change = travel(velocityChange(m_v0, m_a0, speed, m_A, m_J), m_v0, m_a0);
  const double rest = m_distance - change.distance - restStopDistance(speed, m_A, m_J);
  build(speed, std::max(rest, 0.0) / speed, profile);
  return true;
}

bool planToTarget(const AxisState& state, double target, const AxisLimits& limits,
                  JerkProfile& profile) {
  return RestTargetPlanner(state, target, limits).planFastest(profile);
}

bool planToTargetIn(const AxisState& state, double target, const AxisLimits& limits,
                    double duration_s, JerkProfile& profile) {
  return RestTargetPlanner(state, target, limits).planStretched(duration_s, profile);
}

}  // namespace hg
