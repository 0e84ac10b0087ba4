#include <cmath>
#include <sstream>

#include "core/common/error.hpp"
#include "core/common/numeric.hpp"
#include "core/kinematics/kinematic_model.hpp"
#include "core/motion/motion_types.hpp"

namespace hg {
namespace {

/// "joint 2: max_velocity = -1 must be positive and finite".
std::string jointProblem(int joint, const char* field, double value, const char* rule) {
  std::ostringstream text;
  text << "joint " << joint << ": " << field << " = " << value << ' ' << rule;
  return text.str();
}

}  // namespace

MotionLimits MotionLimits::fromModel(const KinematicModel& model, const MotionSettings& settings) {
  if (const std::string problem = validateMotionSettings(settings); !problem.empty())
    throw LoadError("", 0, "motion settings", problem);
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

std::string MotionLimits::validate() const {
  const int n = dof();
  if (n < 1 || n > kMaxJoints)
    return "has " + std::to_string(n) + " joints; the motion layer handles 1 to " +
           std::to_string(kMaxJoints);
  if (upper.size() != n || max_velocity.size() != n || max_acceleration.size() != n ||
      max_jerk.size() != n)
    return "lower, upper, max_velocity, max_acceleration and max_jerk differ in size";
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
  return {};
}

std::string validateMotionSettings(const MotionSettings& settings) {
  std::ostringstream text;
  if (!positiveFinite(settings.cycle_s))
    text << "cycle_s = " << settings.cycle_s << " must be positive";
  else if (!(settings.velocity_fraction > 0.0 && settings.velocity_fraction <= 1.0))
    text << "velocity_fraction = " << settings.velocity_fraction << " must be in (0, 1]";
  else if (!positiveFinite(settings.acceleration_per_velocity))
    text << "acceleration_per_velocity = " << settings.acceleration_per_velocity
         << " must be positive";
  else if (!positiveFinite(settings.jerk_per_acceleration))
    text << "jerk_per_acceleration = " << settings.jerk_per_acceleration << " must be positive";
  else if (!(settings.position_tolerance_rad > 0.0))
    text << "position_tolerance_rad = " << settings.position_tolerance_rad << " must be positive";
  else if (std::isnan(settings.tcp_speed_cap_mps))
    text << "tcp_speed_cap_mps is NaN (use 0 to switch the cap off)";
  return text.str();
}

}  // namespace hg
