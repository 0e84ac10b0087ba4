#pragma once
/// A clearance measured on the cycle thread itself, at the setpoint of that very cycle (the
/// scan's distance field, core/collision/scan_cycle_check.hpp), beside the worker's snapshot.
/// The motion layer defines the interface, the collision layer implements it; the feed hands
/// it over (ClearanceFeed::installCycleCheck()).
///
/// Threading: measure() runs on the link's cycle thread only, one call at a time; it must not
/// allocate, lock or block, and takes well under a millisecond.

#include <array>

#include "core/motion/clearance_feed.hpp"
#include "core/motion/joint_vector.hpp"

namespace hg {

/// The pairs one cycle measured at its own setpoint (each link against the scan).
struct CycleClearance {
  static constexpr int kMaxPairs = ClearanceSnapshot::kMaxPairs;
  double reach_m = 1.0;  ///< bound of any robot point's distance from any axis (curvature)
  int count = 0;         ///< pairs filled, in no particular order
  std::array<ClearancePair, kMaxPairs> pairs;
};

class CycleClearanceCheck {
 public:
  virtual ~CycleClearanceCheck() = default;
  /// The clearances at `q` (a lower bound of the true distance of every pair) into `out`.
  virtual void measure(const JointVector& q, CycleClearance& out) = 0;
};

}  // namespace hg
