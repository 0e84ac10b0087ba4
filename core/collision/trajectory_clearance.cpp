#include "core/collision/trajectory_clearance.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <optional>
#include <sstream>

namespace hg {
namespace {

/// The pair that comes closest to its stop distance in `report` (nullptr when none is within).
const PairClearance* violation(const ClearanceReport& report) {
  const PairClearance* worst = nullptr;
  for (const PairClearance& p : report.pairs)
    if (p.distance_m < p.stop_m &&
        (!worst || p.distance_m - p.stop_m < worst->distance_m - worst->stop_m))
      worst = &p;
  return worst;
}

ClearanceHit hit(const CollisionWorld& world, const char* what, int waypoint,
                 const PairClearance& pair) {
  std::ostringstream message;
  message << what << ' ' << waypoint << ": "
          << describePair(world, pair.object_a, pair.object_b, pair.distance_m) << " (stop "
          << std::fixed << std::setprecision(1) << 100.0 * pair.stop_m << " cm)";
  return {waypoint, pair.distance_m, pair.object_a, pair.object_b, message.str()};
}

}  // namespace

TrajectoryClearance checkTrajectoryClearance(CollisionWorld& world, const Trajectory& trajectory,
                                             const TrajectoryClearanceSettings& settings) {
  TrajectoryClearance out;
  auto measure = [&](const Eigen::VectorXd& q) {
    ClearanceReport report = world.query(q);
    out.min_scene_m = std::min(out.min_scene_m, report.scene_m);
    out.min_self_m = std::min(out.min_self_m, report.self_m);
    return report;
  };
  const auto& w = trajectory.waypoints;
  for (std::size_t i = 0; i < w.size(); ++i) {
    const ClearanceReport report = measure(w[i].q);
    if (const PairClearance* p = violation(report))
      out.waypoints.push_back(hit(world, "waypoint", static_cast<int>(i), *p));
    if (i + 1 == w.size()) break;
    const Eigen::VectorXd step = w[i + 1].q - w[i].q;
    const int samples = std::max(
        1, static_cast<int>(std::ceil(step.cwiseAbs().maxCoeff() / settings.max_step_rad)));
    std::optional<PairClearance> worst;
    for (int k = 1; k < samples; ++k) {
      const ClearanceReport inner =
          measure(w[i].q + step * (static_cast<double>(k) / static_cast<double>(samples)));
      if (const PairClearance* p = violation(inner);
          p && (!worst || p->distance_m - p->stop_m < worst->distance_m - worst->stop_m))
        worst = *p;
    }
    if (worst) out.segments.push_back(hit(world, "segment", static_cast<int>(i), *worst));
  }
  return out;
}

}  // namespace hg
