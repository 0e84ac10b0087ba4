#pragma once
/// Streams a time-parameterised path to a robot link, one exact setpoint per cycle
/// (setpoint-stream mode, core/link/setpoint_source.hpp). A speed override or a pause scales
/// time along the path: the link follows q(σ(t)), where σ is the path's own time and its rate
/// σ̇ ∈ [0, 1] moves towards the requested rate with |σ̈| ≤ A and |σ⃛| ≤ J. The path stays the
/// same; only the speed along it changes, and braking for a pause happens along the path.
///
/// Why the limits hold (retime.hpp's margin η): the retimed path keeps |q'| ≤ v, |q''| ≤ (1−η)·a
/// and |q'''| ≤ (1−η)·j per joint, and its TCP speed under the cap. Along q(σ(t)),
///   q̇ = q'·σ̇,  q̈ = q''·σ̇² + q'·σ̈,  q⃛ = q'''·σ̇³ + 3·q''·σ̇·σ̈ + q'·σ⃛,
/// so with 0 ≤ σ̇ ≤ 1: |q̇| ≤ v and the TCP speed stays under the cap; |q̈| ≤ (1−η)·a + v·A ≤ a
/// for A = η·min(a/v); |q⃛| ≤ (1−η)·j + 3·(1−η)·a·A + v·J ≤ j for
/// J = min((η·j − 3·(1−η)·a·A)/v) (pathStreamRates()). Each change of rate is a closed-form
/// constant-jerk profile of σ (ramp σ̈ up, hold, ramp down; a JerkProfile sampled exactly every
/// cycle), so these bounds hold between the cycles too and the rate lands exactly.
///
/// Threading: the owner calls setRate() and the readers from its thread; the link calls next()
/// and refused() on its cycle thread (atomics between them; nothing allocates there).

#include <atomic>

#include "core/link/setpoint_source.hpp"
#include "core/motion/jerk_profile.hpp"
#include "core/motion/motion_types.hpp"
#include "core/trajectory/timed_path.hpp"

namespace hg {

/// Bounds of the rate of path time. The defaults are below pathStreamRates() of the KR 5's
/// default limits (0.8/s and 8.3/s²); other limits need their own (too high: the safety filter
/// refuses the setpoints of a pause or an override change, and the replay stops).
struct PathRateLimits {
  double acceleration = 0.5;  ///< |σ̈|, 1/s
  double jerk = 5.0;          ///< |σ⃛|, 1/s²
};

/// The rate bounds that keep `limits` on any path retimed with margin η (see above).
PathRateLimits pathStreamRates(const MotionLimits& limits, double margin);

class PathStream final : public SetpointSource {
 public:
  /// Starts at rest at the path's start. Throws LoadError when the trajectory cannot be streamed
  /// (validateTimedPath()).
  PathStream(const Trajectory& trajectory, const PathRateLimits& rates);

  /// Owner thread, before attaching: restart at path time u_s (clamped), at rest, unrefused.
  void restart(double u_s);
  /// Owner thread: the requested rate of path time, clamped to [0, 1] (the speed override; 0
  /// pauses along the path). At the path's start (at rest, with nothing moving yet) a rate
  /// applies at once, since the path itself starts from rest; elsewhere it is ramped.
  void setRate(double rate);

  double pathTime() const { return m_published_u.load(std::memory_order_acquire); }  ///< s
  double rate() const { return m_published_rate.load(std::memory_order_acquire); }   ///< σ̇
  /// True when the rate has settled at 0 (paused on the path).
  bool resting() const { return m_resting.load(std::memory_order_acquire); }
  /// True once σ reached the path's end.
  bool ended() const { return m_ended.load(std::memory_order_acquire); }
  /// True (and the verdict) when the link refused a setpoint.
  bool refusal(FollowVerdict& out) const;
  double startTime() const { return m_path.startTime(); }
  double endTime() const { return m_path.endTime(); }

  bool next(double cycle_s, Setpoint& out) override;
  void refused(const FollowVerdict& verdict) override;

 private:
  TimedPath m_path;
  PathRateLimits m_rates;
  std::atomic<double> m_requested_rate{0.0};
  std::atomic<double> m_published_u{0.0}, m_published_rate{0.0};
  std::atomic<bool> m_ended{false}, m_refused{false}, m_resting{true};
  std::atomic<int> m_refusal_result{0}, m_refusal_joint{-1};
  // Cycle thread only (owner thread while detached):
  void planRate(double target);
  JerkProfile m_rate_plan;  ///< σ, σ̇, σ̈ as position, velocity, acceleration
  double m_plan_s = 0.0;    ///< time since the plan's start, s
  double m_planned_rate = 0.0;
  bool m_moved = false;
  bool m_finished = false;  ///< the end setpoint went out
  JointVector m_dq, m_ddq;
};

}  // namespace hg
