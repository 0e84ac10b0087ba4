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
/// The operator (core/collision/README.md, "The operator"): with a clearance feed, the stream
/// slows and stops for the operator's pairs itself, by the same time scaling, so the path stays
/// the same and the limits above hold while it slows, stops and speeds up again. Every cycle it
/// weighs the operator's pairs of the latest snapshot (governClearance(), first order) at the
/// last setpoint: the rate's target is the speed override times their speed scale (in steps of
/// kOperatorScaleStep, falling from 1 at the slow-down distance to 0 at the stop distance plus
/// kOperatorBrakeMarginM). When the scale reaches 0, or braking along the path from the next
/// setpoint would come to rest within that distance, it brakes along the path from the last
/// setpoint instead and holds there; it goes on once the pairs clear the stop distance by
/// kOperatorResumeMarginM. The link's safety filter still checks every pair at the generator's
/// shortest stop, with the second-order bound: an operator who comes closer than the path's
/// brake allows is braked for the shortest way, which ends the stream (a refusal). Each setpoint
/// carries the stream's verdict (Setpoint::clearance), so the session reports the stop and the
/// resume once each.
///
/// Threading: the owner calls setRate() and the readers from its thread; the link calls next()
/// and refused() on its cycle thread (atomics between them; nothing allocates there).

#include <atomic>
#include <memory>

#include "core/link/setpoint_source.hpp"
#include "core/motion/clearance_feed.hpp"
#include "core/motion/clearance_governor.hpp"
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

/// The operator's speed scale is applied in steps of this size (rounded down).
inline constexpr double kOperatorScaleStep = 0.05;
/// The stream brakes for the operator this far before the filter's stop distance would, m.
inline constexpr double kOperatorBrakeMarginM = 0.02;
/// A stream held for the operator goes on once they are this far beyond the stop distance, m.
inline constexpr double kOperatorResumeMarginM = 0.10;

class PathStream final : public SetpointSource {
 public:
  /// Starts at rest at the path's start. Throws LoadError when the trajectory cannot be streamed
  /// (validateTimedPath()).
  PathStream(const Trajectory& trajectory, const PathRateLimits& rates);
  /// The same, slowing and stopping for the operator's pairs on `clearance` (null: it does not).
  PathStream(const Trajectory& trajectory, const PathRateLimits& rates,
             std::shared_ptr<const ClearanceFeed> clearance);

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
  /// True while the stream brakes or holds for the operator (until they step back).
  bool heldForOperator() const { return m_published_hold.load(std::memory_order_acquire); }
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
  /// σ, σ̇, σ̈ at time t_s of the current plan (cruising at the planned rate past its end).
  AxisState rateAt(double t_s) const;
  /// Where braking along the path from `sigma` comes to rest, s of path time (≤ the end).
  double brakeEnd(const AxisState& sigma) const;
  /// The operator's pairs weighed at `sigma`, braking along the path as the stop.
  ClearanceVerdict governOperator(const AxisState& sigma, double margin_m, double cycle_s);
  std::shared_ptr<const ClearanceFeed> m_feed;
  ClearanceSnapshot m_snapshot;
  std::uint64_t m_snapshot_seq = 0;
  GovernorInput m_governor;
  JointVector m_q_ahead, m_dq_scratch, m_ddq_scratch;
  ClearanceVerdict m_operator_verdict;  ///< this cycle's, for the setpoint
  bool m_operator_hold = false;
  double m_operator_scale = 1.0;
  std::atomic<bool> m_published_hold{false};
  JerkProfile m_rate_plan;  ///< σ, σ̇, σ̈ as position, velocity, acceleration
  double m_plan_s = 0.0;    ///< time since the plan's start, s
  double m_planned_rate = 0.0;
  bool m_moved = false;
  bool m_finished = false;  ///< the end setpoint went out
  JointVector m_dq, m_ddq;
};

}  // namespace hg
