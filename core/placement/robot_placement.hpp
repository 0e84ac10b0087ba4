#pragma once
/// Where the robot stands in the headset's world frame and how that came about: one value for
/// every holder of T_world_base, so the session (PlacementKeeper), cell files, the headset hub
/// and the app keep and pass the same thing. The session decides what each kind unlocks
/// (core/session/session.hpp, "registration first").

#include <Eigen/Geometry>
#include <optional>
#include <string>

namespace hg {

struct RegistrationResult;

/// How T_world_base came about. Only Registered and Manual unlock headset input for a real
/// robot: an Unverified placement (a registration restored from a cell file, made in another
/// headset session's world frame) places the hologram but waits for a new accept.
/// A Stale placement was right in a headset world frame that has since been reset (the headset
/// relocalised): the hologram stays where it was, headset input waits for a new accept.
enum class Placement { None, Registered, Manual, Unverified, Stale };
/// "none", "accepted", "manual", "unverified", "stale" (the protocol's `placement` names).
const char* placementName(Placement placement);

/// A registration's 95 % bound on its error in SI units, as the collision stop against the scan
/// adds it while the placement is Registered (core/session/collision_scene.hpp). Zero: none (a
/// manual placement, a registration without one).
struct PlacementBound {
  double translation_m = 0.0;  ///< of the base origin
  double rotation_rad = 0.0;
  bool operator==(const PlacementBound&) const = default;
};

/// The figures of the registration a placement came from, in the units RegistrationResult, the
/// cell file and the headset protocol give them (unknown or zero for any other placement).
struct RegistrationFigures {
  double rms_mm = -1;    ///< closest-point RMS over the inliers, mm; < 0: unknown
  double fitness = -1;   ///< inlier share of the model points, 0..1; < 0: unknown
  double bound_mm = 0;   ///< 95 % bound on the base origin's error, mm; 0: none
  double bound_deg = 0;  ///< 95 % bound on the rotation error, degrees; 0: none
  bool operator==(const RegistrationFigures&) const = default;
};

/// Why a Stale placement went stale.
enum class StaleCause {
  WorldReset,  ///< the headset's world frame was reset (`world_reset`, or a head jump)
  Drift        ///< the spatial map moved under the accepted registration (drift check)
};

/// The last drift check of the accepted registration (core/registration/drift_check.hpp): how
/// far the pose that explains the headset's refined spatial map lies from the accepted one.
struct DriftFigure {
  double translation_m = 0.0;
  double rotation_rad = 0.0;
  bool drifted = false;  ///< beyond the bound: the robot was stopped, the placement is stale
};

/// The robot's place in the headset's world, as the session keeps it and a cell file saves it.
struct RobotPlacement {
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();  ///< base → world
  Placement kind = Placement::None;
  RegistrationFigures figures;  ///< the registration's (unknown for any other placement)
  std::string date_utc;         ///< ISO 8601 UTC, when the registration was accepted; empty: none
  std::string quality;          ///< the registration's figures as said to the user (empty: none)
  std::string stale_reason;     ///< why a Stale placement went stale
  StaleCause stale_cause = StaleCause::WorldReset;
  std::optional<DriftFigure> last_drift;  ///< since the placement was made

  /// The figures' 95 % bound in metres and radians (zero: none).
  PlacementBound bound() const;
};

/// The placement an accepted registration `result` makes: kind Registered, its T_world_base, its
/// figures and 95 % bound, the quality line "rms 1.84 mm, fitness 0.93, explained 0.88,
/// ambiguity 0.12" and no date (PlacementKeeper::acceptRegistration dates it). The headset hub
/// and the app build an accepted placement this way (the app says the quality in the user's
/// language instead).
RobotPlacement registeredPlacement(const RegistrationResult& result);

}  // namespace hg
