#pragma once
/// Single-axis jerk-limited motion: profiles of up to seven constant-jerk segments, the planner
/// to a rest target (time-optimal from rest, near-optimal from a moving state), its stretched
/// variant for time synchronisation, and the shortest stop. Allocation-free; never throws.
///
/// Every profile here starts from the given state, keeps |a| ≤ max(|a0|, a_max) and
/// |jerk| ≤ j_max, and keeps |v| ≤ max(velocityEnvelope(start), limits.velocity): a velocity limit
/// below the current speed is reached by braking, never by a velocity jump.

#include <array>

namespace hg {

/// Position, velocity and acceleration of one axis.
struct AxisState {
  double p = 0.0;  ///< rad (m for prismatic joints)
  double v = 0.0;  ///< rad/s
  double a = 0.0;  ///< rad/s²
};

/// The limits one plan respects.
struct AxisLimits {
  double velocity = 0.0;      ///< rad/s; may be below the current speed (the plan then brakes)
  double acceleration = 0.0;  ///< rad/s², > 0
  double jerk = 0.0;          ///< rad/s³, > 0
};

/// A closed interval of positions, rad.
struct PositionRange {
  double min = 0.0;
  double max = 0.0;
};

/// Up to kMaxSegments constant-jerk segments from a start state; holds the end state afterwards.
class JerkProfile {
 public:
  static constexpr int kMaxSegments = 7;

  /// A profile of no segments from `start` (meaningful on its own only at rest).
  explicit JerkProfile(const AxisState& start);
  JerkProfile() = default;
  /// Appends a segment of constant jerk (rad/s³); ignored when duration_s ≤ 0 or full.
  void append(double duration_s, double jerk);
  /// Sets the end velocity and acceleration to the values the segments were solved for, which
  /// removes their rounding (a residual 1e-15 rad/s² would drift over a long cruise).
  void settle(double velocity, double acceleration);
  /// Ends the profile at rest at `position` (removes rounding of the integrated end state).
  void endAtRest(double position);

  /// State at time t_s after the start (clamped to [0, duration()]).
  AxisState at(double t_s) const;
  double duration() const { return m_start_s[m_count]; }  ///< s
  const AxisState& start() const { return m_state[0]; }
  const AxisState& end() const { return m_state[m_count]; }
  int segmentCount() const { return m_count; }
  /// Smallest and largest position over the whole profile (exact, not sampled).
  PositionRange positionRange() const;
  /// Largest |v| on the profile from time from_s on (exact), rad/s.
  double peakSpeed(double from_s = 0.0) const;

 private:
  std::array<double, kMaxSegments> m_jerk{};
  std::array<double, kMaxSegments + 1> m_start_s{};
  std::array<AxisState, kMaxSegments + 1> m_state{};
  int m_count = 0;
};

/// Largest |v| that any continuation of `state` with |jerk| ≤ jerk must reach: the speed after
/// ramping the acceleration to zero at full jerk, or the current speed, rad/s.
double velocityEnvelope(const AxisState& state, double jerk);

/// The shortest (time-optimal) stop to v = a = 0.
JerkProfile planStop(const AxisState& state, const AxisLimits& limits);

/// Where the shortest stop ends, rad.
double stopPosition(const AxisState& state, const AxisLimits& limits);

/// Plans to rest at a target from one state, within the family "change to one velocity peak
/// |v_p| ≤ limits.velocity, cruise at it, stop". The fastest member is time-optimal from rest and
/// from most moving states (from an accelerating state whose target lies between its shortest
/// stop and its natural stop, the braking is split in two). Construct once per replan: the
/// stretched plan reuses the fastest plan's solution.
class RestTargetPlanner {
 public:
  RestTargetPlanner(const AxisState& state, double target, const AxisLimits& limits);
  RestTargetPlanner() = default;

  /// The fastest profile. Returns false, and the shortest stop, when the target needs motion but
  /// limits.velocity ≤ 0.
  bool planFastest(JerkProfile& profile);
  /// A profile of duration_s (≥ the fastest duration) that cruises slower. Returns false and
  /// leaves `profile` untouched when the family has none (then the fastest one is the choice).
  bool planStretched(double duration_s, JerkProfile& profile);

 private:
  bool needsMotion() const;
  double displacement(double peak) const;
  double cruiseDuration(double speed, bool& feasible) const;
  void solveFastest();
  void build(double peak, double cruise_s, JerkProfile& profile) const;

  AxisState m_start;
  double m_target = 0.0;
  double m_velocity_limit = 0.0, m_A = 1.0, m_J = 1.0;
  double m_sign = 1.0;  ///< −1: the problem is mirrored so that every peak is ≥ 0
  double m_v0 = 0.0, m_a0 = 0.0, m_distance = 0.0;  ///< mirrored start and target − start
  bool m_solved = false;
  double m_peak = 0.0, m_cruise_s = 0.0;  ///< the fastest profile's peak and cruise
};

/// RestTargetPlanner(state, target, limits).planFastest(profile).
bool planToTarget(const AxisState& state, double target, const AxisLimits& limits,
                  JerkProfile& profile);

/// RestTargetPlanner(state, target, limits).planStretched(duration_s, profile).
bool planToTargetIn(const AxisState& state, double target, const AxisLimits& limits,
                    double duration_s, JerkProfile& profile);

}  // namespace hg
