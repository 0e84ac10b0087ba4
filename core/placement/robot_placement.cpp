#include "core/placement/robot_placement.hpp"

#include <cmath>
#include <sstream>

#include "core/registration/robot_registration.hpp"

namespace hg {

const char* placementName(Placement placement) {
  switch (placement) {
    case Placement::None:
      return "none";
    case Placement::Registered:
      return "accepted";
    case Placement::Manual:
      return "manual";
    case Placement::Unverified:
      return "unverified";
    case Placement::Stale:
      return "stale";
  }
  return "none";
}

PlacementBound RobotPlacement::bound() const {
  return {figures.bound_mm / 1000.0, figures.bound_deg * M_PI / 180.0};
}

RobotPlacement registeredPlacement(const RegistrationResult& result) {
  std::ostringstream quality;
  quality.precision(3);
  quality << "rms " << result.rms_mm << " mm, fitness " << result.fitness << ", explained "
          << result.explained << ", ambiguity " << result.ambiguity;
  RobotPlacement placement;
  placement.T_world_base = result.T_world_base;
  placement.kind = Placement::Registered;
  placement.figures = {result.rms_mm, result.fitness, result.bound_mm, result.bound_deg};
  placement.quality = quality.str();
  return placement;
}

}  // namespace hg
