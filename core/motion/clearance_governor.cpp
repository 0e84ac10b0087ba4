#include "core/motion/clearance_governor.hpp"

#include <algorithm>
#include <cmath>

namespace hg {
namespace {

/// d + g·Δ − reach·‖Δ‖₁² − margin: a lower estimate of the distance after a joint step Δ.
double predicted(const ClearancePair& pair, const JointVector& delta, double reach_m) {
  const double l1 = delta.cwiseAbs().sum();
  return pair.distance_m + pair.gradient.dot(delta) - reach_m * l1 * l1 -
         kClearancePredictionMargin;
}

}  // namespace

ClearanceVerdict governClearance(const ClearanceSnapshot& snapshot, const GovernorInput& in,
                                 const CycleClearance* cycle) {
  ClearanceVerdict verdict;
  const bool measured_here = cycle != nullptr && cycle->count > 0;
  if (!snapshot.valid && !measured_here) return verdict;
  const int dof = static_cast<int>(in.q.size());
  if (snapshot.valid && (snapshot.q.size() != dof ||
                         (in.q - snapshot.q).cwiseAbs().maxCoeff() > kClearanceStaleRad)) {
    verdict.scale = 0.0;
    verdict.blocked = true;  // not measured near here: hold until the worker catches up
    return verdict;
  }
  double closest = INFINITY;
  // One pair measured at `q_measured`, with `reach_m` bounding the curvature.
  const auto govern = [&](const ClearancePair& pair, const JointVector& q_measured, double reach_m,
                          double slow_down_default) {
    if (pair.gradient.size() != dof) return;
    if (in.pairs == GovernedPairs::Operator && !pair.for_operator) return;
    if (!in.second_order) reach_m = 0.0;
    const double stop_m = pair.stop_m + in.stop_margin_m;
    const double rate = pair.gradient.dot(in.velocity);
    const double towards = pair.gradient.dot(in.target - in.q);
    const double now = predicted(pair, in.q - q_measured, reach_m);
    closest = std::min(closest, now);
    const bool approaching = rate < 0.0 || towards < 0.0 || pair.distance_m <= 0.0;
    if (!approaching) return;  // backing out is always allowed
    const double slow_down = pair.slow_down_m > pair.stop_m ? pair.slow_down_m : slow_down_default;
    const double band = std::max(slow_down - stop_m, 1e-6);
    double scale = std::clamp((now - stop_m) / band, 0.0, 1.0);
    const double approach_per_cycle =
        pair.gradient.cwiseAbs().dot(in.velocity.cwiseAbs()) * in.cycle_s;
    const double at_stop =
        predicted(pair, in.stop_position - q_measured, reach_m) - 2.0 * approach_per_cycle;
    const bool blocks = at_stop < stop_m || pair.distance_m <= 0.0;
    if (blocks) scale = 0.0;
    if (scale < verdict.scale || (blocks && !verdict.blocked)) {
      verdict.scale = scale;
      verdict.blocked = verdict.blocked || blocks;
      verdict.object_a = pair.object_a;
      verdict.object_b = pair.object_b;
      verdict.distance_m = now;
    }
  };
  if (snapshot.valid)
    for (int k = 0; k < snapshot.count; ++k)
      govern(snapshot.pairs[k], snapshot.q, snapshot.reach_m, snapshot.slow_down_m);
  if (measured_here)
    for (int k = 0; k < cycle->count; ++k)
      govern(cycle->pairs[k], in.q, cycle->reach_m, snapshot.slow_down_m);
  if (verdict.object_a < 0 && std::isfinite(closest)) verdict.distance_m = closest;
  return verdict;
}

}  // namespace hg
