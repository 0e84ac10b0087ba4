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

/// The rest-target problem, mirrored (sign = −1) when the target lies behind the shortest stop,
/// so that every profile of the family "change to v_p, cruise at v_p, stop" has v_p ≥ 0 and
/// the target at or beyond the shortest stop: distance ≥ displacement(0).
struct RestTarget {
  double sign = 1.0;
  double v0 = 0.0, a0 = 0.0;  ///< mirrored start velocity and acceleration
  double distance = 0.0;      ///< mirrored target − start
  double A = 0.0, J = 0.0;

  RestTarget(const AxisState& state, double target, const AxisLimits& limits)
      : A(limits.acceleration), J(limits.jerk) {
    const double stop = travel(velocityChange(state.v, state.a, 0.0, A, J), state.v, state.a).distance;
    const double to_target = target - state.p;
    sign = to_target >= stop ? 1.0 : -1.0;
    v0 = sign * state.v;
    a0 = sign * state.a;
    distance = sign * to_target;
  }

  /// Distance of "change to peak, stop" (no cruise), a continuous function of peak.
  double displacement(double peak) const {
    return travel(velocityChange(v0, a0, peak, A, J), v0, a0).distance +
           restStopDistance(peak, A, J);
  }

  /// Peak velocity (≤ limit) of the fastest profile of the family; `cruise_s` its cruise time.
  double fastestPeak(double limit, double& cruise_s) const;

  /// Duration of "change to speed, cruise at speed, stop" covering `distance`; `feasible` is false
  /// when that needs a negative cruise.
  double cruiseDuration(double speed, bool& feasible) const {
    const Travel change = travel(velocityChange(v0, a0, speed, A, J), v0, a0);
    const double rest = distance - change.distance - restStopDistance(speed, A, J);
    feasible = rest >= -kSameDistance;
    return change.time + restStopTime(speed, A, J) + std::max(rest, 0.0) / speed;
  }

  /// Appends the profile with peak `peak` and cruise `cruise_s` to `profile` and ends it at rest on
  /// `target`.
  void build(double peak, double cruise_s, double target, JerkProfile& profile) const {
    const Phase change = velocityChange(v0, a0, peak, A, J);
    for (int k = 0; k < 3; ++k) profile.append(change.duration[k], sign * change.jerk[k]);
    profile.settle(sign * peak, 0.0);
    profile.append(cruise_s, 0.0);
    const Phase stop = velocityChange(peak, 0.0, 0.0, A, J);
    for (int k = 0; k < 3; ++k) profile.append(stop.duration[k], sign * stop.jerk[k]);
    profile.endAtRest(target);
  }
};

/// Root of an increasing-across-the-bracket f with f(lo) ≤ 0 < f(hi) by the Illinois variant of
/// regula falsi (superlinear, bracket kept). Returns a point with f ≤ 0.
template <typename F>
double solveBracketed(const F& f, double lo, double f_lo, double hi, double f_hi,
                      double tolerance) {
  int kept = 0;  // +1: hi was kept by the last step, −1: lo was
  for (int iteration = 0; iteration < 100 && hi - lo > tolerance; ++iteration) {
    double x = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
    if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
    const double fx = f(x);
    if (fx <= 0.0) {
      lo = x;
      f_lo = fx;
      if (kept == 1) f_hi *= 0.5;
      kept = 1;
      if (fx == 0.0) break;
    } else {
      hi = x;
      f_hi = fx;
      if (kept == -1) f_lo *= 0.5;
      kept = -1;
    }
  }
  return lo;
}

double RestTarget::fastestPeak(double limit, double& cruise_s) const {
  cruise_s = 0.0;
  const double at_limit = displacement(limit);
  if (at_limit <= distance) {
    cruise_s = (distance - at_limit) / limit;
    return limit;
  }
  // displacement(0) ≤ distance < displacement(limit): bracket a root. Where the acceleration
  // ramps to zero at w (0 < w < limit), the family splits into the braking branch [0, w] and the
  // accelerating branch [w, limit]; the latter is monotonic and faster, so prefer it.
  double lo = 0.0, hi = limit;
  const double w = naturalVelocity(v0, a0, J);
  if (w > 0.0 && w < limit) (displacement(w) <= distance ? lo : hi) = w;
  auto excess = [this](double peak) { return displacement(peak) - distance; };
  const double peak = solveBracketed(excess, lo, excess(lo), hi, excess(hi), 1e-15 * limit);
  const double rest = distance - displacement(peak);
  if (rest > 0.0 && peak > 1e-9 * limit) cruise_s = rest / peak;
  return peak;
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

bool planToTarget(const AxisState& state, double target, const AxisLimits& limits,
                  JerkProfile& profile) {
  const RestTarget problem(state, target, limits);
  profile = JerkProfile(state);
  if (problem.distance - problem.displacement(0.0) <= kSameDistance) {
    problem.build(0.0, 0.0, target, profile);  // the shortest stop ends on the target
    return true;
  }
  if (!(limits.velocity > 0.0)) {
    profile = planStop(state, limits);
    return false;
  }
  double cruise_s = 0.0;
  const double peak = problem.fastestPeak(limits.velocity, cruise_s);
  problem.build(peak, cruise_s, target, profile);
  return true;
}

bool planToTargetIn(const AxisState& state, double target, const AxisLimits& limits,
                    double duration_s, JerkProfile& profile) {
  const RestTarget problem(state, target, limits);
  if (!(limits.velocity > 0.0) || problem.distance - problem.displacement(0.0) <= kSameDistance)
    return false;
  double cruise_s = 0.0;
  const double fastest = problem.fastestPeak(limits.velocity, cruise_s);
  bool feasible = true;
  if (problem.cruiseDuration(fastest, feasible) >= duration_s) return false;
  // Lower the cruise speed until the profile is long enough, then solve duration(speed) = T.
  // From rest the duration decreases strictly with the speed; elsewhere the bracket still holds.
  double hi = fastest, lo = fastest, lo_duration = 0.0;
  for (int halving = 0; halving < 80; ++halving) {
    lo *= 0.5;
    lo_duration = problem.cruiseDuration(lo, feasible);
    if (!feasible) return false;
    if (lo_duration >= duration_s) break;
    hi = lo;
  }
  if (lo_duration < duration_s) return false;
  bool all_feasible = true;
  auto shortfall = [&](double speed) {
    bool ok = true;
    const double d = problem.cruiseDuration(speed, ok);
    all_feasible = all_feasible && ok;
    return duration_s - d;
  };
  const double speed =
      solveBracketed(shortfall, lo, duration_s - lo_duration, hi, shortfall(hi), 1e-15 * hi);
  if (!all_feasible) return false;
  const Travel change = travel(velocityChange(problem.v0, problem.a0, speed, problem.A, problem.J),
                               problem.v0, problem.a0);
  const double rest =
      problem.distance - change.distance - restStopDistance(speed, problem.A, problem.J);
  profile = JerkProfile(state);
  problem.build(speed, std::max(rest, 0.0) / speed, target, profile);
  return true;
}

}  // namespace hg
