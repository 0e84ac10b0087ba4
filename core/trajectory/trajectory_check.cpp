#include "core/trajectory/trajectory_check.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <sstream>

#include "core/common/error.hpp"
#include "core/trajectory/retime.hpp"

namespace hg {

int CheckResult::count(IssueKind kind) const {
  return static_cast<int>(std::count_if(issues.begin(), issues.end(),
                                        [kind](const WaypointIssue& i) { return i.kind == kind; }));
}

Result<void> compareJoints(const Trajectory& trajectory, const KinematicModel& model) {
  const auto& names = trajectory.metadata.joint_names;
  if (static_cast<int>(names.size()) != model.dof())
    return invalid("the trajectory has " + std::to_string(names.size()) + " joints, robot '" +
                   model.robot_name + "' has " + std::to_string(model.dof()));
  for (int j = 0; j < model.dof(); ++j)
    if (names[j] != model.joint_names[j])
      return invalid("joint " + std::to_string(j) + " is '" + names[j] +
                     "' in the trajectory but '" + model.joint_names[j] + "' in robot '" +
                     model.robot_name + "'");
  return ok();
}

CheckResult checkTrajectory(const Trajectory& trajectory, const KinematicModel& model,
                            const CheckSettings& settings, const MotionLimits* timing) {
  if (const Result<void> mismatch = compareJoints(trajectory, model); !mismatch)
    throw LoadError("", 0, "trajectory", mismatch.error().text());
  if (const auto problems = validateTrajectory(trajectory); !problems.empty())
    throw LoadError("", 0, "trajectory", describe(problems.front()));

  CheckResult result;
  KinematicData data(model);
  const std::vector<SegmentLimit> segments =
      timing ? segmentLimits(trajectory, *timing) : std::vector<SegmentLimit>{};
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const int index = static_cast<int>(i);
    const Eigen::VectorXd& q = trajectory.waypoints[i].q;
    for (int j = 0; j < model.dof(); ++j) {
      std::ostringstream text;
      text << "waypoint " << index << ": " << model.joint_names[j] << " = " << q[j];
      if (q[j] < model.lower[j] + settings.limit_margin_rad) {
        text << " rad is below the lower limit " << model.lower[j];
        result.issues.push_back(
            {index, IssueKind::BelowLowerLimit, j, q[j], model.lower[j], text.str()});
      } else if (q[j] > model.upper[j] - settings.limit_margin_rad) {
        text << " rad is above the upper limit " << model.upper[j];
        result.issues.push_back(
            {index, IssueKind::AboveUpperLimit, j, q[j], model.upper[j], text.str()});
      }
    }
    forwardKinematics(model, data, q);
    computeJacobian(model, data);
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(data.jacobian);
    const double sigma = svd.singularValues().minCoeff();
    if (sigma < result.min_singular_value) {
      result.min_singular_value = sigma;
      result.min_singular_waypoint = index;
    }
    if (sigma < settings.singular_value_threshold) {
      std::ostringstream text;
      text << "waypoint " << index << ": near a singularity (smallest singular value " << sigma
           << " < " << settings.singular_value_threshold << ")";
      result.issues.push_back({index, IssueKind::NearSingularity, -1, sigma,
                               settings.singular_value_threshold, text.str()});
    }
    if (i < segments.size() && segments[i].ratio > 1.0) {
      std::ostringstream text;
      text << "waypoint " << index << ": the segment to waypoint " << index + 1 << " needs "
           << segments[i].ratio << "× more time (" << model.joint_names[segments[i].joint] << ' '
           << limitKindName(segments[i].kind) << ")";
      result.issues.push_back(
          {index, IssueKind::TooFast, segments[i].joint, segments[i].ratio, 1.0, text.str()});
    }
  }
  return result;
}

const char* issueKindName(IssueKind kind) {
  switch (kind) {
    case IssueKind::BelowLowerLimit:
      return "below_lower_limit";
    case IssueKind::AboveUpperLimit:
      return "above_upper_limit";
    case IssueKind::NearSingularity:
      return "near_singularity";
    case IssueKind::TooFast:
      return "too_fast";
  }
  return "too_fast";
}

}  // namespace hg
