#pragma once
/// The collision check of a taught trajectory (`trajectory info --scan`): the waypoints and
/// segments that come within a stop distance of the scene or between two links. Segments are
/// sampled on the straight joint-space line between their waypoints (≤ max_step_rad apart).

#include <limits>
#include <string>
#include <vector>

#include "core/collision/collision_world.hpp"
#include "core/trajectory/trajectory.hpp"

namespace hg {

struct TrajectoryClearanceSettings {
  double max_step_rad = 0.01;  ///< largest joint step between segment samples
};

/// A waypoint, or the segment starting at it, within a stop distance.
struct ClearanceHit {
  int waypoint = 0;                  ///< the waypoint (segments: their first waypoint)
  double distance_m = 0.0;           ///< the closest pair's distance (segments: along them)
  int object_a = -1, object_b = -1;  ///< the pair (CollisionWorld::objectName())
  std::string message;               ///< "waypoint 3: link_4 ↔ scan, 0.0 cm (stop 2.0 cm)"
};

struct TrajectoryClearance {
  std::vector<ClearanceHit> waypoints, segments;
  double min_scene_m = std::numeric_limits<double>::infinity();
  double min_self_m = std::numeric_limits<double>::infinity();
};

/// Checks every waypoint and every segment of `trajectory` (joints in the world's model order).
TrajectoryClearance checkTrajectoryClearance(CollisionWorld& world, const Trajectory& trajectory,
                                             const TrajectoryClearanceSettings& settings = {});

}  // namespace hg
