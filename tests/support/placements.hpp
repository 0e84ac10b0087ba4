#pragma once
/// Registrations as the tests hand them to PlacementKeeper::acceptRegistration() and
/// restoreRegistration(): a place, the quality line, the figures and the date.

#include <Eigen/Geometry>
#include <string>

#include "core/placement/robot_placement.hpp"

namespace hg::test {

/// A registration at `T_world_base` said as `quality`, with `figures` (default: unknown, no
/// bound) and `date_utc` (default: none, so an accept dates it).
inline RobotPlacement registrationAt(const Eigen::Isometry3d& T_world_base,
                                     const std::string& quality,
                                     const RegistrationFigures& figures = {},
                                     const std::string& date_utc = {}) {
  RobotPlacement placement;
  placement.T_world_base = T_world_base;
  placement.kind = Placement::Registered;
  placement.figures = figures;
  placement.date_utc = date_utc;
  placement.quality = quality;
  return placement;
}

}  // namespace hg::test
