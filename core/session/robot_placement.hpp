#pragma once
/// Where the robot stands in the headset's world frame and how that came about: one value for
/// every holder of T_world_base (the session's PlacementKeeper, and what drivers read of it).

#include <Eigen/Geometry>
#include <optional>
#include <string>

#include "core/session/session_types.hpp"

namespace hg {

struct RobotPlacement {
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();  ///< base → world
  Placement kind = Placement::None;
  std::string quality;       ///< the registration's figures as said (empty: none)
  PlacementBound bound;      ///< the registration's 95 % bound (zero for any other placement)
  std::string stale_reason;  ///< why a Stale placement went stale
  StopReason stale_cause = StopReason::WorldReset;  ///< WorldReset or Drift
  std::optional<DriftFigure> last_drift;            ///< since the placement was made
};

}  // namespace hg
