#pragma once
/// The collision speed override of one cycle (used by MotionController), from the worker's
/// latest ClearanceSnapshot and the generator's state. Pure; allocation-free.
///
/// For every pair the motion approaches (its distance gradient g falls along the velocity or
/// along the way to the target):
/// - the distance now is predicted from the snapshot: d + g·(q − q_snap), less the second-order
///   term reach·‖q − q_snap‖₁² (a robot point's second derivative by the joints is bounded by its
///   distance from the axes);
/// - the override is (d_now − stop) / (slow_down − stop), clamped to [0, 1], with the pair's own
///   slow-down distance when it has one (the operator's pairs), else the snapshot's;
/// - the pair blocks (brake now) when the same prediction at the generator's shortest stop, less
///   two cycles of approach, falls below the pair's stop distance.
/// Pairs the motion leaves (g·v ≥ 0 and g·(target − q) ≥ 0) never slow it: backing out is free.
/// A snapshot measured farther than kStaleRad from q blocks every motion until it catches up.
/// The pairs the cycle measured at its own setpoint (`cycle`, the scan's distance field) are
/// governed the same way, with q − q_snap = 0, whether or not a snapshot is valid.

#include "core/motion/clearance_feed.hpp"
#include "core/motion/cycle_clearance.hpp"
#include "core/motion/joint_vector.hpp"

namespace hg {

/// Which of the snapshot's pairs a verdict weighs.
enum class GovernedPairs {
  All,
  Operator,  ///< only the operator's (a path stream slows for those along its path)
};

/// The generator's state and intent in one cycle.
struct GovernorInput {
  JointVector q;              ///< setpoint, rad
  JointVector velocity;       ///< rad/s
  JointVector target;         ///< rad (where the plan goes)
  JointVector stop_position;  ///< where each joint's shortest stop ends, rad
  double cycle_s = 0.004;
  GovernedPairs pairs = GovernedPairs::All;
  double stop_margin_m = 0.0;  ///< added to every pair's stop distance (decide early), m
  /// Less the second-order bound (true), or first order only: for a source whose brake is long
  /// and backed by this check at the generator's shortest stop (the link's safety filter).
  bool second_order = true;
};

/// A snapshot older than this (max-norm distance of its joints from q, rad) blocks motion.
inline constexpr double kClearanceStaleRad = 0.05;
/// Safety margin on every predicted distance, m (covers a closest feature that changes
/// between two measurements).
inline constexpr double kClearancePredictionMargin = 0.005;

/// The override and the limiting pair; scale 1 and no pair when neither the snapshot is valid
/// nor the cycle measured a pair.
ClearanceVerdict governClearance(const ClearanceSnapshot& snapshot, const GovernorInput& in,
                                 const CycleClearance* cycle = nullptr);

}  // namespace hg
