#pragma once
/// Online trajectory generator for up to kMaxJoints joints: per joint a jerk-limited profile to
/// the target (jerk_profile.hpp), time-synchronised so that all joints arrive together, with a
/// stored plan that is replanned only when something changes. Always valid: whatever the target
/// does, the setpoints keep every position, velocity, acceleration and jerk limit.
///
/// How each limit holds (exact arithmetic; rounding adds ~1e-12):
/// - jerk, acceleration: every setpoint is an exact sample of a constant-jerk profile that starts
///   at the previous setpoint, so |Δa| ≤ j_max·cycle and |a| ≤ a_max;
/// - velocity: plans never exceed max(velocity envelope, velocity limit) and the envelope starts
///   at zero, so |v| ≤ max_velocity; a lowered limit (scale, TCP cap) is reached by braking;
/// - position: each cycle the candidate setpoint is accepted only when its shortest stop stays
///   within the limits; otherwise the joint brakes from the current (safe) setpoint.
///
/// Threading: not thread-safe; one owner calls everything from its cycle thread. No method
/// allocates.

#include <array>

#include "core/motion/jerk_profile.hpp"
#include "core/motion/joint_vector.hpp"
#include "core/motion/motion_types.hpp"
#include "core/motion/setpoint.hpp"

namespace hg {

/// True when `target` has the limits' size, is finite and lies within the position limits.
bool isValidTarget(const MotionLimits& limits, const JointVector& target);

class OnlineTrajectoryGenerator {
 public:
  /// Throws LoadError when the limits or the cycle are unusable (see MotionLimits::validate()).
  /// Starts at rest at zero clamped into the limits.
  OnlineTrajectoryGenerator(const MotionLimits& limits, double cycle_s,
                            double position_tolerance_rad = 1e-6);

  /// At rest at `position` (clamped into the limits), target = position. Ignores a position of
  /// the wrong size or with NaN.
  void reset(const JointVector& position);
  /// Accepts a valid target (isValidTarget()) and returns true; otherwise keeps the old one.
  bool setTarget(const JointVector& target);
  /// Shortest stop of every joint from the current state; the next setTarget() resumes.
  void requestStop();
  /// Speed override in (0, 1] (larger values clamp to 1, others are ignored).
  void setVelocityScale(double scale);

  /// True when the next step must plan anew (new target, scale, unfinished plan, ...).
  bool needsReplan() const { return m_needs_replan; }
  /// Plans from the current state with per-joint velocity limits (rad/s, each capped at the
  /// scaled max_velocity). A joint that needs to move but gets a zero limit brakes and keeps
  /// needsReplan() set.
  void replan(const JointVector& velocity_limit);
  /// Replaces every plan by the shortest stop without ending the current task; needsReplan()
  /// stays set so that the next step retries.
  void brake();
  /// Makes the next step plan anew (e.g. after a change of the caller's velocity limits).
  void requestReplan();
  /// Advances one cycle along the plans (with the per-cycle position check).
  void advance();
  /// replan(scaledVelocityLimits()) when needed, then advance(); returns the new status.
  MotionStatus step();

  /// Safety filter of setpoint streams: whether `setpoint` may be the next cycle's state. It
  /// must lie within the position limits with its shortest stop, keep |v| ≤ the scaled
  /// max_velocity and |a| ≤ max_acceleration, and be reachable from the current state with
  /// |jerk| ≤ max_jerk over one cycle: |a − a0| ≤ j·T, |v − v0 − a0·T| ≤ j·T²/2 and
  /// |p − p0 − v0·T − a0·T²/2| ≤ j·T³/6 (Taylor's remainder), each with a 1e-9 relative slack.
  FollowVerdict checkFollow(const Setpoint& setpoint) const;
  /// Makes `setpoint` the current state exactly, with the target on its position (a later
  /// step() without a new target brakes and settles there). Call after checkFollow() passed.
  void adopt(const Setpoint& setpoint);

  MotionStatus status() const { return m_status; }
  const JointVector& position() const { return m_position; }
  const JointVector& velocity() const { return m_velocity; }
  const JointVector& acceleration() const { return m_acceleration; }
  const JointVector& target() const { return m_target; }
  const MotionLimits& limits() const { return m_limits; }
  double cycle() const { return m_cycle_s; }  ///< s
  double velocityScale() const { return m_scale; }
  int dof() const { return m_dof; }

  /// max_velocity × the speed override, rad/s.
  JointVector scaledVelocityLimits() const;
  /// Largest speed joint i reaches on the rest of its current plan, rad/s (an upper bound of
  /// its speed until the next replan, including any position-limit braking).
  double remainingPeakSpeed(int joint) const;
  /// Largest speed joint i reaches on its current plan, rad/s.
  double planPeakSpeed(int joint) const;
  /// Joint i's velocity envelope (velocityEnvelope()), rad/s.
  double velocityEnvelope(int joint) const;
  /// Where joint i's shortest stop from the current state ends, rad.
  double stopPosition(int joint) const;
  /// How often a position check (at planning or in a cycle) made a joint brake instead of
  /// following its plan to the target (diagnostics).
  long positionBrakes() const { return m_position_brakes; }

 private:
  AxisState state(int joint) const;
  AxisLimits axisLimits(int joint, double velocity) const;
  bool stopsWithinLimits(int joint, const AxisState& state) const;
  double planTime() const { return static_cast<double>(m_cycles) * m_cycle_s; }
  void updateStatus();

  MotionLimits m_limits;
  double m_cycle_s;
  double m_tolerance_rad;
  int m_dof;
  double m_scale = 1.0;
  JointVector m_position, m_velocity, m_acceleration, m_target;
  std::array<JerkProfile, kMaxJoints> m_plan;
  std::array<double, kMaxJoints> m_plan_start_s{};  ///< plan start on the plan clock, s
  std::array<bool, kMaxJoints> m_complete{};        ///< the plan ends on the target
  long m_cycles = 0;                                ///< cycles since the last replan
  bool m_needs_replan = false;
  bool m_stop_requested = false;
  long m_position_brakes = 0;
  MotionStatus m_status = MotionStatus::Reached;
};

}  // namespace hg
