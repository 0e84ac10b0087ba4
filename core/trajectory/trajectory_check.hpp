#pragma once
/// Checks of a trajectory against a robot: every waypoint against the joint limits and for
/// closeness to a singularity, and (optionally) every segment's timing against motion limits.
/// Problems are listed by waypoint so a panel can mark them; nothing is modified.

#include <limits>
#include <string>
#include <vector>

#include "core/common/result.hpp"
#include "core/kinematics/kinematic_model.hpp"
#include "core/motion/motion_types.hpp"
#include "core/trajectory/trajectory.hpp"

namespace hg {

enum class IssueKind {
  BelowLowerLimit,  ///< a joint lies below its lower limit (plus the margin)
  AboveUpperLimit,  ///< a joint lies above its upper limit (minus the margin)
  NearSingularity,  ///< the Jacobian's smallest singular value is below the threshold
  TooFast           ///< the segment starting here exceeds the timing limits (ratio > 1)
};

struct WaypointIssue {
  int waypoint = 0;
  IssueKind kind = IssueKind::BelowLowerLimit;
  int joint = -1;       ///< the joint concerned, -1 for NearSingularity
  double value = 0.0;   ///< joint value (rad), singular value, or the segment's limit ratio
  double limit = 0.0;   ///< the limit, the threshold, or 1
  std::string message;  ///< one line, e.g. "waypoint 4: joint_a5 = 2.4 rad above upper 2.27"
};

struct CheckSettings {
  double singular_value_threshold = 0.02;  ///< σ_min of the tip Jacobian [v; ω] below it: issue
  double limit_margin_rad = 0.0;           ///< a joint closer than this to a limit counts as out
};

struct CheckResult {
  std::vector<WaypointIssue> issues;  ///< in waypoint order
  double min_singular_value = std::numeric_limits<double>::infinity();
  int min_singular_waypoint = -1;
  /// How many issues of `kind`.
  int count(IssueKind kind) const;
};

/// Succeeds when the trajectory's joint names equal the model's (same order); otherwise what
/// differs.
Result<void> compareJoints(const Trajectory& trajectory, const KinematicModel& model);

/// Checks every waypoint (limits, singularity) and, when `timing` is given, every segment's
/// velocity/acceleration (and jerk for StopAtWaypoints) against it. Throws LoadError when the
/// joints do not match the model (compareJoints()) or the trajectory is structurally invalid.
CheckResult checkTrajectory(const Trajectory& trajectory, const KinematicModel& model,
                            const CheckSettings& settings = {},
                            const MotionLimits* timing = nullptr);

/// "below_lower_limit", "above_upper_limit", "near_singularity" or "too_fast".
const char* issueKindName(IssueKind kind);

}  // namespace hg
