#pragma once
/// Settings, limits and status of the motion layer (shared by the trajectory generator and the
/// MotionController wrapper).

#include <memory>
#include <string>

#include "core/common/result.hpp"
#include "core/motion/joint_vector.hpp"

namespace hg {

class KinematicModel;
class ClearanceFeed;

/// ISO 10218 reduced speed for hand-guided motion, m/s: the TCP cap unless the operator raises
/// it (a raised cap lasts for the running session only: restoredTcpSpeedCap()).
inline constexpr double kReducedSpeedMps = 0.25;

/// The TCP cap a program may start with from its saved settings: `saved` when it is a cap of at
/// most kReducedSpeedMps, else kReducedSpeedMps (a raised cap, or "off", is never restored).
inline double restoredTcpSpeedCap(double saved) {
  return saved > 0.0 && saved <= kReducedSpeedMps ? saved : kReducedSpeedMps;
}

struct MotionSettings {
  double cycle_s = 0.004;                  ///< control cycle (RSI: 0.004 or 0.012)
  double velocity_fraction = 0.5;          ///< share of the URDF velocity limits used by default
  double acceleration_per_velocity = 4.0;  ///< a_max = this × v_max (1/s), per joint
  double jerk_per_acceleration = 20.0;     ///< j_max = this × a_max (1/s), per joint
  double tcp_speed_cap_mps = kReducedSpeedMps;  ///< while hand-guiding; ≤0: off
  double position_tolerance_rad = 1e-6;  ///< "reached" when within this of the target and at rest
  /// Collision speed scaling (clearance_feed.hpp): the generator publishes its setpoints here and
  /// slows or stops on the worker's clearances. Null: no collision scaling.
  std::shared_ptr<ClearanceFeed> clearance;
};

/// Per-joint limits the generator enforces (explicit values override the derived defaults).
struct MotionLimits {
  JointVector lower, upper;      ///< rad (±infinity for continuous joints)
  JointVector max_velocity;      ///< rad/s
  JointVector max_acceleration;  ///< rad/s²
  JointVector max_jerk;          ///< rad/s³

  /// Velocity used when the URDF gives none (0 or not finite), before velocity_fraction, rad/s.
  static constexpr double kDefaultVelocityLimit = 1.0;

  /// Limits derived from the model and the settings' fractions.
  static MotionLimits fromModel(const KinematicModel& model, const MotionSettings& settings);
  /// Success when usable; otherwise what is wrong, naming the joint and the value.
  Result<void> validate() const;
  int dof() const { return static_cast<int>(lower.size()); }
};

/// Success when usable; otherwise what is wrong with the settings, naming the field and the value.
Result<void> validateMotionSettings(const MotionSettings& settings);

enum class MotionStatus {
  Moving,    ///< tracking the target
  Reached,   ///< at rest on the target
  Stopping,  ///< executing a requested stop
  Stopped    ///< at rest after a requested stop; holds until the next target
};

}  // namespace hg
