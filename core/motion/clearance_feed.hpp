#pragma once
/// The hand-over between the collision worker (core/collision/collision_monitor.hpp) and the
/// motion layer's 4 ms path, in both directions, lock-free:
/// - the cycle thread publishes the setpoint it commands (publishPosition());
/// - the worker reads it, measures the clearances there and publishes a ClearanceSnapshot:
///   the closest pairs within the slow-down distance, each with its distance and its gradient
///   with respect to the joints (publishSnapshot());
/// - the cycle thread reads the latest snapshot (readSnapshot()) and reports what it did with it
///   (the speed override it applied and the pair that blocked it, publishVerdict());
/// - the worker installs a check the cycle thread runs itself at every setpoint
///   (installCycleCheck(), measureCycle(): the scan's distance field, cycle_clearance.hpp).
///
/// Each direction is a seqlock of relaxed atomics: writers never wait, readers never block (a
/// read that meets a write in progress keeps the previous copy and retries next cycle).
/// Threading: one writer per direction (position and verdict: the link's cycle thread; the
/// snapshot: the worker); any number of readers. Nothing allocates after construction. The cycle
/// check is a hazard pointer with one reader (the cycle thread, which never waits); its
/// installers (any other thread) wait for that reader to leave the check they replace.

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>

#include "core/motion/joint_vector.hpp"

namespace hg {

class CycleClearanceCheck;
struct CycleClearance;

/// Distances of the speed scaling. MoveIt Servo starts slowing at 0.02 m (scene) and 0.01 m
/// (self); here the motion has stopped there (stricter), slowing from slow_down_m.
struct ClearanceSettings {
  double slow_down_m = 0.10;   ///< the override falls from 1 below this distance
  double scene_stop_m = 0.02;  ///< to 0 at this distance from the scene
  double self_stop_m = 0.01;   ///< to 0 at this distance between two links
};

/// One closest pair (a link against the scene, the operator or another link).
struct ClearancePair {
  double distance_m = 0.0;   ///< at the snapshot's joints (≤ 0: in contact)
  double stop_m = 0.0;       ///< the pair's stop distance (scene, self or the operator's)
  double slow_down_m = 0.0;  ///< the pair's own slow-down distance (≤ stop_m: the snapshot's)
  JointVector gradient;      ///< ∂distance/∂q at the snapshot's joints, m/rad
  int object_a = -1;         ///< the link (index into CollisionWorld::objectName())
  int object_b = -1;         ///< the other link, the scan or a box (same table)
  /// A pair with the operator (head, body or a hand): a path stream slows and stops for these
  /// along its own path, so it can resume where it stopped (core/trajectory/path_stream.hpp).
  bool for_operator = false;
};

/// What the worker measured at one configuration.
struct ClearanceSnapshot {
  static constexpr int kMaxPairs = 8;
  bool valid = false;         ///< false: no world yet (the scaling is then off)
  JointVector q;              ///< where it was measured, rad
  double slow_down_m = 0.10;  ///< the settings' slow-down distance
  double reach_m = 1.0;       ///< bound of any robot point's distance from any axis (curvature)
  int count = 0;              ///< pairs within their slow-down distance, closest first
  std::array<ClearancePair, kMaxPairs> pairs;
};

/// What the cycle thread did with the latest snapshot.
struct ClearanceVerdict {
  double scale = 1.0;    ///< collision speed override applied, [0, 1]
  bool blocked = false;  ///< braking for a pair (scale 0 or its stop would come too close)
  int object_a = -1, object_b = -1;  ///< the limiting pair (−1: none)
  double distance_m = 0.0;           ///< its predicted distance at the current setpoint
};

class ClearanceFeed {
 public:
  ClearanceFeed();

  /// Cycle thread: the setpoint now commanded.
  void publishPosition(const JointVector& q);
  /// Worker: the latest commanded setpoint; false before the first one.
  bool readPosition(JointVector& q) const;

  /// Worker: a new measurement.
  void publishSnapshot(const ClearanceSnapshot& snapshot);
  /// Cycle thread: the latest measurement into `out` when one newer than `out_sequence` is
  /// complete; returns true when `out` changed. Never blocks.
  bool readSnapshot(ClearanceSnapshot& out, std::uint64_t& out_sequence) const;

  /// Cycle thread: what it applied this cycle.
  void publishVerdict(const ClearanceVerdict& verdict);
  /// Any thread: the latest verdict.
  ClearanceVerdict readVerdict() const;
  /// Any thread: how often the override fell below 1 (slow-downs) and how often a pair blocked
  /// (stops), counted on the cycle thread at each transition.
  std::uint64_t slowdowns() const { return m_slowdowns.load(std::memory_order_relaxed); }
  std::uint64_t stops() const { return m_stops.load(std::memory_order_relaxed); }
  /// Any thread: the verdict at the last transition into a stop (what blocked).
  ClearanceVerdict lastStop() const;

  /// Any thread but the cycle thread: the check the cycle runs at its own setpoint (null:
  /// none). Returns once the cycle thread no longer uses the check it replaces (one measure()).
  void installCycleCheck(std::shared_ptr<CycleClearanceCheck> check);
  /// Cycle thread: the installed check's clearances at `q` into `out`; false (and no pair) when
  /// none is installed. Never locks, waits or allocates.
  bool measureCycle(const JointVector& q, CycleClearance& out);

 private:
  static constexpr int kPairWords = 6 + kMaxJoints;
  static constexpr int kSnapshotWords = 4 + kMaxJoints + ClearanceSnapshot::kMaxPairs * kPairWords;

  std::atomic<std::uint64_t> m_position_seq{0};
  std::array<std::atomic<double>, kMaxJoints + 1> m_position{};  ///< size, then values

  std::atomic<std::uint64_t> m_snapshot_seq{0};
  std::array<std::atomic<double>, kSnapshotWords> m_snapshot{};

  std::atomic<std::uint64_t> m_verdict_seq{0};
  std::array<std::atomic<double>, 5> m_verdict{};
  std::atomic<std::uint64_t> m_stop_seq{0};
  std::array<std::atomic<double>, 5> m_stop{};
  std::atomic<std::uint64_t> m_slowdowns{0}, m_stops{0};
  bool m_was_slow = false, m_was_blocked = false;  ///< verdict writer only

  std::mutex m_check_mutex;                            ///< installers only
  std::shared_ptr<CycleClearanceCheck> m_check_owner;  ///< guarded by m_check_mutex
  std::atomic<CycleClearanceCheck*> m_check{nullptr};
  std::atomic<CycleClearanceCheck*> m_check_in_use{nullptr};  ///< the cycle thread's hazard
};

}  // namespace hg
