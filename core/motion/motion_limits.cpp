#include <cmath>
#include <sstream>

#include "core/common/error.hpp"
#include "core/common/numeric.hpp"
#include "core/kinematics/kinematic_model.hpp"
#include "core/motion/motion_types.hpp"

namespace hg {
namespace {

/// "joint 2: max_velocity = -1 must be positive and finite" (where "joint 2").
Error jointProblem(int joint, const char* field, double value, const char* rule) {
  return invalid("joint " + std::to_string(joint), field, " = ", value, ' ', rule);
}

}  // namespace

MotionLimits MotionLimits::fromModel(const KinematicModel& model, const MotionSettings& settings) {
  if (const Result<void> valid = validateMotionSettings(settings); !valid)
    throw LoadError("", 0, "motion settings", valid.error().text());
  const int dof = model.dof();
  if (dof < 1 || dof > kMaxJoints)
    throw LoadError("", 0, "motion limits",
                    "robot '" + model.robot_name + "' has " + std::to_string(dof) +
                        " joints; the motion layer handles 1 to " + std::to_string(kMaxJoints));
  MotionLimits limits;
  limits.lower = model.lower;
  limits.upper = model.upper;
  limits.max_velocity.resize(dof);
  for (int i = 0; i < dof; ++i) {
    const double urdf = model.velocity_limit[i];
    limits.max_velocity[i] =
        settings.velocity_fraction * (positiveFinite(urdf) ? urdf : kDefaultVelocityLimit);
  }
  limits.max_acceleration = settings.acceleration_per_velocity * limits.max_velocity;
  limits.max_jerk = settings.jerk_per_acceleration * limits.max_acceleration;
  return limits;
}

Result<void> MotionLimits::validate() const {
  const int n = dof();
  if (n < 1 || n > kMaxJoints)
    return invalid("has " + std::to_string(n) + " joints; the motion layer handles 1 to " +
                   std::to_string(kMaxJoints));
  if (upper.size() != n || max_velocity.size() != n || max_acceleration.size() != n ||
      max_jerk.size() != n)
    return invalid("lower, upper, max_velocity, max_acceleration and max_jerk differ in size");
  for (int i = 0; i < n; ++i) {
    if (std::isnan(lower[i]) || lower[i] == INFINITY)
      return jointProblem(i, "lower", lower[i], "must be a number below +inf");
    if (std::isnan(upper[i]) || upper[i] < lower[i])
      return jointProblem(i, "upper", upper[i], "must not be below lower");
    if (!positiveFinite(max_velocity[i]))
      return jointProblem(i, "max_velocity", max_velocity[i], "must be positive and finite");
    if (!positiveFinite(max_acceleration[i]))
      return jointProblem(i, "max_acceleration", max_acceleration[i],
                          "must be positive and finite");
    if (!positiveFinite(max_jerk[i]))
      return jointProblem(i, "max_jerk", max_jerk[i], "must be positive and finite");
  }
  return ok();
}

Result<void> validateMotionSettings(const MotionSettings& settings) {
  if (!positiveFinite(settings.cycle_s))
    return invalidField("cycle_s", settings.cycle_s, " must be positive");
  if (!(settings.velocity_fraction > 0.0 && settings.velocity_fraction <= 1.0))
    return invalidField("velocity_fraction", settings.velocity_fraction, " must be in (0, 1]");
  if (!positiveFinite(settings.acceleration_per_velocity))
    return invalidField("acceleration_per_velocity", settings.acceleration_per_velocity,
                        " must be positive");
  if (!positiveFinite(settings.jerk_per_acceleration))
    return invalidField("jerk_per_acceleration", settings.jerk_per_acceleration,
                        " must be positive");
  if (!(settings.position_tolerance_rad > 0.0))
    return invalidField("position_tolerance_rad", settings.position_tolerance_rad,
                        " must be positive");
  if (std::isnan(settings.tcp_speed_cap_mps))
    return invalid("tcp_speed_cap_mps", "tcp_speed_cap_mps is NaN (use 0 to switch the cap off)");
  return ok();
}

}  // namespace hg
