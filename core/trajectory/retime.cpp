#include "core/trajectory/retime.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/common/error.hpp"
#include "core/trajectory/interpolation.hpp"

namespace hg {
namespace {

/// Relative margin added to every computed duration so that rounding never crosses a limit.
constexpr double kMargin = 1e-9;
/// Fixed-point exponent: < 1 damps the coupling through the shared knot velocities.
constexpr double kStepExponent = 0.7;
/// The fixed point stops once every moving segment's ratio lies in [kTightRatio, 1].
constexpr double kTightRatio = 0.99;

Eigen::MatrixXd positionsOf(const Trajectory& trajectory) {
  Eigen::MatrixXd q(trajectory.dof(), static_cast<Eigen::Index>(trajectory.size()));
  for (std::size_t k = 0; k < trajectory.size(); ++k)
    q.col(static_cast<Eigen::Index>(k)) = trajectory.waypoints[k].q;
  return q;
}

/// The binding limit of segment k with duration h (velocities D: knot velocities for Pchip).
SegmentLimit limitOf(const Eigen::MatrixXd& q, const Eigen::MatrixXd& velocities, Eigen::Index k,
                     double h, Interpolation law, const MotionLimits& limits) {
  SegmentLimit best;
  const auto consider = [&best](int joint, LimitKind kind, double ratio) {
    if (ratio > best.ratio) best = {joint, kind, ratio};
  };
  for (Eigen::Index j = 0; j < q.rows(); ++j) {
    const SegmentPeaks peaks =
        law == Interpolation::Pchip
            ? hermitePeaks(q(j, k), q(j, k + 1), velocities(j, k), velocities(j, k + 1), h)
            : quinticPeaks(q(j, k + 1) - q(j, k), h);
    const int joint = static_cast<int>(j);
    consider(joint, LimitKind::Velocity, peaks.velocity / limits.max_velocity[j]);
    consider(joint, LimitKind::Acceleration,
             std::sqrt(peaks.acceleration / limits.max_acceleration[j]));
    if (law == Interpolation::StopAtWaypoints)
      consider(joint, LimitKind::Jerk, std::cbrt(peaks.jerk / limits.max_jerk[j]));
  }
  return best;
}

std::vector<SegmentLimit> limitsOf(const Eigen::MatrixXd& q, const std::vector<double>& durations,
                                   Interpolation law, const MotionLimits& limits) {
  const Eigen::MatrixXd velocities = law == Interpolation::Pchip
                                         ? pchipVelocities(q, durations)
                                         : Eigen::MatrixXd::Zero(q.rows(), q.cols());
  std::vector<SegmentLimit> result;
  result.reserve(durations.size());
  for (std::size_t k = 0; k < durations.size(); ++k)
    result.push_back(
        limitOf(q, velocities, static_cast<Eigen::Index>(k), durations[k], law, limits));
  return result;
}

/// The closed-form shortest quintic rest-to-rest duration of segment k.
double quinticDuration(const Eigen::MatrixXd& q, Eigen::Index k, const MotionLimits& limits) {
  double h = 0.0;
  for (Eigen::Index j = 0; j < q.rows(); ++j) {
    const double d = std::abs(q(j, k + 1) - q(j, k));
    h = std::max({h, kQuinticPeakVelocity * d / limits.max_velocity[j],
                  std::sqrt(kQuinticPeakAcceleration * d / limits.max_acceleration[j]),
                  std::cbrt(kQuinticPeakJerk * d / limits.max_jerk[j])});
  }
  return h;
}

bool positiveFinite(double value) { return value > 0.0 && std::isfinite(value); }

}  // namespace

std::string validateRetime(const Trajectory& trajectory, const MotionLimits& limits,
                           const RetimeSettings& settings) {
  if (trajectory.waypoints.empty()) return "the trajectory has no waypoints";
  if (const auto problems = validateTrajectory(trajectory); !problems.empty())
    return describe(problems.front());
  const int dof = trajectory.dof();
  if (limits.max_velocity.size() != dof || limits.max_acceleration.size() != dof ||
      limits.max_jerk.size() != dof)
    return "the limits have " + std::to_string(limits.max_velocity.size()) +
           " joints, the trajectory has " + std::to_string(dof);
  for (int j = 0; j < dof; ++j) {
    std::ostringstream text;
    if (!positiveFinite(limits.max_velocity[j]))
      text << "max_velocity of " << trajectory.metadata.joint_names[j] << " = "
           << limits.max_velocity[j] << " must be positive";
    else if (!positiveFinite(limits.max_acceleration[j]))
      text << "max_acceleration of " << trajectory.metadata.joint_names[j] << " = "
           << limits.max_acceleration[j] << " must be positive";
    else if (!positiveFinite(limits.max_jerk[j]))
      text << "max_jerk of " << trajectory.metadata.joint_names[j] << " = " << limits.max_jerk[j]
           << " must be positive";
    if (!text.str().empty()) return text.str();
  }
  if (!(settings.speed_percent > 0.0 && settings.speed_percent <= 100.0))
    return "speed " + std::to_string(settings.speed_percent) + " % must be in (0, 100]";
  if (!positiveFinite(settings.min_segment_s))
    return "min_segment_s = " + std::to_string(settings.min_segment_s) + " must be positive";
  if (settings.max_iterations < 1) return "max_iterations must be at least 1";
  return {};
}

RetimeResult retimeTrajectory(const Trajectory& trajectory, const MotionLimits& limits,
                              const RetimeSettings& settings, ProgressSink* progress) {
  RetimeResult result;
  result.message = validateRetime(trajectory, limits, settings);
  if (!result.message.empty()) return result;
  const Eigen::MatrixXd q = positionsOf(trajectory);
  const std::size_t segments = trajectory.size() - 1;
  const Interpolation law = settings.interpolation;

  std::vector<double> h(segments);
  std::vector<bool> moving(segments);
  for (std::size_t k = 0; k < segments; ++k) {
    const auto index = static_cast<Eigen::Index>(k);
    moving[k] = (q.col(index + 1) - q.col(index)).cwiseAbs().maxCoeff() > 0.0;
    h[k] = moving[k] ? quinticDuration(q, index, limits) * (1.0 + kMargin) : settings.min_segment_s;
  }

  if (law == Interpolation::Pchip && segments > 0) {
    for (result.iterations = 1; result.iterations <= settings.max_iterations;
         ++result.iterations) {
      const std::vector<SegmentLimit> ratios = limitsOf(q, h, law, limits);
      double highest = 0.0, lowest = INFINITY;
      for (std::size_t k = 0; k < segments; ++k)
        if (moving[k]) {
          highest = std::max(highest, ratios[k].ratio);
          lowest = std::min(lowest, ratios[k].ratio);
        }
      if (highest <= 1.0 && lowest >= kTightRatio) break;
      for (std::size_t k = 0; k < segments; ++k)
        if (moving[k] && ratios[k].ratio > 0.0) h[k] *= std::pow(ratios[k].ratio, kStepExponent);
      if (progress && !progress->update("retime", static_cast<std::size_t>(result.iterations),
                                        static_cast<std::size_t>(settings.max_iterations))) {
        result.status = RetimeStatus::Cancelled;
        result.message = "cancelled";
        return result;
      }
    }
    result.iterations = std::min(result.iterations, settings.max_iterations);
    // The ratios scale as 1/k under a uniform scale k of the moving segments (the others carry
    // zero knot velocities and influence no neighbour), so one scale makes the largest exactly 1.
    const std::vector<SegmentLimit> ratios = limitsOf(q, h, law, limits);
    double highest = 0.0;
    for (std::size_t k = 0; k < segments; ++k)
      if (moving[k]) highest = std::max(highest, ratios[k].ratio);
    if (highest > 0.0)
      for (std::size_t k = 0; k < segments; ++k)
        if (moving[k]) h[k] *= highest * (1.0 + kMargin);
  }

  const double stretch = 100.0 / settings.speed_percent;
  result.times.resize(trajectory.size());
  result.times[0] = trajectory.waypoints.front().t_s;
  for (std::size_t k = 0; k < segments; ++k) {
    h[k] *= stretch;
    result.times[k + 1] = result.times[k] + h[k];
  }
  // Report the ratios of the durations as the times will round them.
  for (std::size_t k = 0; k < segments; ++k) h[k] = result.times[k + 1] - result.times[k];
  result.limits = limitsOf(q, h, law, limits);
  for (std::size_t k = 0; k < segments; ++k)
    if (!moving[k]) result.limits[k] = {-1, LimitKind::MinDuration, 0.0};
  result.duration_s = result.times.back() - result.times.front();
  result.status = RetimeStatus::Ok;
  if (progress)
    progress->update("retime", static_cast<std::size_t>(settings.max_iterations),
                     static_cast<std::size_t>(settings.max_iterations));
  return result;
}

Trajectory applyTimes(const Trajectory& trajectory, const std::vector<double>& times,
                      Interpolation interpolation) {
  if (times.size() != trajectory.size())
    throw LoadError("", 0, "retime",
                    std::to_string(times.size()) + " times for " +
                        std::to_string(trajectory.size()) + " waypoints");
  Trajectory result = trajectory;
  result.interpolation = interpolation;
  for (std::size_t k = 0; k < times.size(); ++k) result.waypoints[k].t_s = times[k];
  return result;
}

std::vector<SegmentLimit> segmentLimits(const Trajectory& trajectory, const MotionLimits& limits) {
  if (trajectory.size() < 2) return {};
  std::vector<double> h;
  for (std::size_t k = 1; k < trajectory.size(); ++k)
    h.push_back(trajectory.waypoints[k].t_s - trajectory.waypoints[k - 1].t_s);
  return limitsOf(positionsOf(trajectory), h, trajectory.interpolation, limits);
}

const char* limitKindName(LimitKind kind) {
  switch (kind) {
    case LimitKind::Velocity:
      return "velocity";
    case LimitKind::Acceleration:
      return "acceleration";
    case LimitKind::Jerk:
      return "jerk";
    case LimitKind::MinDuration:
      return "min_duration";
  }
  return "min_duration";
}

}  // namespace hg
