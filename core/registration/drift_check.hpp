#pragma once
/// The drift watch: does an accepted registration still explain the spatial map as the headset
/// refines it? The gate's metrics at the accepted pose on the new scan (evaluatePose), and a
/// short fine alignment from it (refinePose) give the pose that explains the new scan; a pose
/// beyond the bound from the accepted one, or a scan the accepted pose no longer explains, has
/// drifted (core/headset/PROTOCOL.md, "Drift checks").
///
/// Threading: checkDrift() runs on the calling thread (BackgroundDriftCheck runs it on a worker).

#include <Eigen/Geometry>
#include <string>

#include "core/common/progress.hpp"
#include "core/common/result.hpp"
#include "core/kinematics/kinematic_model.hpp"
#include "core/model/robot_model.hpp"
#include "core/registration/robot_registration.hpp"
#include "core/registration/scan_io.hpp"

namespace hg {

/// The bound of a drift check. A placement that carries an uncertainty bound would use it; an
/// accepted registration carries none today, so these are the rule.
struct DriftSettings {
  double max_translation_m = 0.01;  ///< the base origin moved further: drifted
  double max_rotation_deg = 1.0;    ///< the base turned further: drifted
  int icp_iterations = 15;          ///< of the fine stage, from the accepted pose
};

/// One check's verdict.
struct DriftCheck {
  RegistrationStatus status = RegistrationStatus::Ok;
  std::string message;                                             ///< why, when status is not Ok
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();  ///< explains the new scan
  double translation_m = 0.0;  ///< of the base origin, accepted → T_world_base
  double rotation_rad = 0.0;   ///< the angle of the relative rotation
  double explained = 0.0;      ///< at the accepted pose (RegistrationResult::explained)
  bool drifted = false;        ///< beyond the bound, unexplained, or the check could not run
  /// One line for the user: "the spatial map moved 31 mm / 0.4° under the robot: register
  /// again", or within the bound "… (within 10 mm / 1°)".
  std::string summary;
};

/// Succeeds when the settings are usable, else one line naming the field.
Result<void> validateDriftSettings(const DriftSettings& settings);

/// Checks `T_accepted` against `scene` (the new spatial map) with the robot at joints `q`.
DriftCheck checkDrift(const Scan& scene, const RobotModel& model, const KinematicModel& kinematics,
                      const Eigen::VectorXd& q, const Eigen::Isometry3d& T_accepted,
                      const RegistrationSettings& registration, const DriftSettings& settings,
                      ProgressSink* progress = nullptr);

}  // namespace hg
