#include "core/registration/drift_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hg {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

/// "31 mm / 0.4°": millimetres whole, degrees to a tenth.
std::string figure(double translation_m, double rotation_deg) {
  char text[64];
  std::snprintf(text, sizeof text, "%.0f mm / %.1f°", 1000.0 * translation_m, rotation_deg);
  return text;
}

std::string bound(const DriftSettings& s) {
  char text[64];
  std::snprintf(text, sizeof text, "%g mm / %g°", 1000.0 * s.max_translation_m, s.max_rotation_deg);
  return text;
}

}  // namespace

Result<void> validateDriftSettings(const DriftSettings& s) {
  if (!(s.max_translation_m > 0.0) || !std::isfinite(s.max_translation_m))
    return invalid("the drift bound's translation must be a positive number of metres");
  if (!(s.max_rotation_deg > 0.0) || !std::isfinite(s.max_rotation_deg))
    return invalid("the drift bound's rotation must be a positive number of degrees");
  if (s.icp_iterations < 1) return invalid("the drift check needs at least 1 ICP iteration");
  return ok();
}

DriftCheck checkDrift(const Scan& scene, const RobotModel& model, const KinematicModel& kinematics,
                      const Eigen::VectorXd& q, const Eigen::Isometry3d& T_accepted,
                      const RegistrationSettings& registration, const DriftSettings& settings,
                      ProgressSink* progress) {
  DriftCheck check;
  check.T_world_base = T_accepted;
  auto failed = [&](RegistrationStatus status, const std::string& message) {
    check.status = status;
    check.message = message;
    check.drifted = status != RegistrationStatus::Cancelled;
    check.summary =
        "the drift check could not judge the new spatial map (" + message + "): register again";
    return check;
  };
  if (const Result<void> valid = validateDriftSettings(settings); !valid)
    return failed(RegistrationStatus::InvalidInput, valid.error().text());
  const RegistrationResult at = evaluatePose(scene, model, kinematics, q, T_accepted, registration);
  if (at.status != RegistrationStatus::Ok) return failed(at.status, at.message);
  check.explained = at.explained;
  const RegistrationResult refined = refinePose(scene, model, kinematics, q, T_accepted,
                                                registration, settings.icp_iterations, progress);
  if (refined.status != RegistrationStatus::Ok) return failed(refined.status, refined.message);
  check.T_world_base = refined.T_world_base;
  check.translation_m = (refined.T_world_base.translation() - T_accepted.translation()).norm();
  const Eigen::AngleAxisd turn(T_accepted.linear().transpose() * refined.T_world_base.linear());
  check.rotation_rad = std::abs(turn.angle());
  const double rotation_deg = kRadToDeg * check.rotation_rad;
  const bool beyond =
      check.translation_m > settings.max_translation_m || rotation_deg > settings.max_rotation_deg;
  const bool unexplained = !(at.explained >= registration.min_explained);
  check.drifted = beyond || unexplained;
  const std::string moved =
      "the spatial map moved " + figure(check.translation_m, rotation_deg) + " under the robot";
  if (beyond) {
    check.summary = moved + ": register again";
  } else if (unexplained) {
    char text[160];
    std::snprintf(text, sizeof text,
                  " and only %.0f%% of the scan near the robot lies on it (need %.0f%%): "
                  "register again",
                  100.0 * at.explained, 100.0 * registration.min_explained);
    check.summary = moved + text;
  } else {
    check.summary = moved + " (within " + bound(settings) + ")";
  }
  return check;
}

}  // namespace hg
