#include "core/trajectory/retime.hpp"
#include "core/trajectory/retime_tuning.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/common/error.hpp"
#include "core/common/numeric.hpp"
#include "core/trajectory/interpolation.hpp"
#include "core/trajectory/retime_quintic.hpp"

namespace hg {
namespace {

using namespace retime_tuning;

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
        : law == Interpolation::Quintic
            ? quinticHermitePeaks(q(j, k), q(j, k + 1), velocities(j, k), velocities(j, k + 1), h)
            : quinticPeaks(q(j, k + 1) - q(j, k), h);
    const int joint = static_cast<int>(j);
    consider(joint, LimitKind::Velocity, peaks.velocity / limits.max_velocity[j]);
    consider(joint, LimitKind::Acceleration,
             std::sqrt(peaks.acceleration / limits.max_acceleration[j]));
    if (law != Interpolation::Pchip)
      consider(joint, LimitKind::Jerk, std::cbrt(peaks.jerk / limits.max_jerk[j]));
  }
  return best;
}

std::vector<SegmentLimit> limitsOf(const Eigen::MatrixXd& q, const std::vector<double>& durations,
                                   Interpolation law, const MotionLimits& limits) {
  const Eigen::MatrixXd velocities = law == Interpolation::Pchip ? pchipVelocities(q, durations)
                                     : law == Interpolation::Quintic
                                         ? quinticVelocities(q, durations)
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

/// Limit ratios of Pchip segments computed locally (the same formulas and operation order as
/// pchipVelocities() and hermitePeaks(), so the results agree bitwise).
struct LocalPchip {
  const Eigen::MatrixXd& q;
  const MotionLimits& limits;
  std::vector<double>& h;

  double knotVelocity(Eigen::Index j, std::size_t i) const {
    if (i == 0 || i + 1 >= static_cast<std::size_t>(q.cols())) return 0.0;
    const double h0 = h[i - 1], h1 = h[i];
    const auto c = static_cast<Eigen::Index>(i);
    const double w0 = 2.0 * h1 + h0, w1 = h1 + 2.0 * h0;
    const double delta0 = (q(j, c) - q(j, c - 1)) / h0;
    const double delta1 = (q(j, c + 1) - q(j, c)) / h1;
    return delta0 * delta1 > 0.0 ? (w0 + w1) / (w0 / delta0 + w1 / delta1) : 0.0;
  }
  double ratio(std::size_t m) const {
    double worst = 0.0;
    const auto c = static_cast<Eigen::Index>(m);
    for (Eigen::Index j = 0; j < q.rows(); ++j) {
      const SegmentPeaks peaks =
          hermitePeaks(q(j, c), q(j, c + 1), knotVelocity(j, m), knotVelocity(j, m + 1), h[m]);
      worst = std::max({worst, peaks.velocity / limits.max_velocity[j],
                        std::sqrt(peaks.acceleration / limits.max_acceleration[j])});
    }
    return worst;
  }
  /// True when the segments h[k] influences (k − 1, k, k + 1) are within the limits.
  bool within(std::size_t k) const {
    constexpr double bound = 1.0 / (1.0 + kMargin);
    if (k > 0 && ratio(k - 1) > bound) return false;
    if (ratio(k) > bound) return false;
    return k + 1 >= h.size() || ratio(k + 1) <= bound;
  }
  /// Shortens h[k] by bisection on the factor, keeping within(k); h[k] itself is feasible.
  void shorten(std::size_t k) {
    const double original = h[k];
    double feasible = 1.0, infeasible = kSmallestFactor;
    h[k] = original * infeasible;
    if (within(k)) return;
    for (int i = 0; i < 24; ++i) {
      const double middle = 0.5 * (feasible + infeasible);
      h[k] = original * middle;
      (within(k) ? feasible : infeasible) = middle;
    }
    h[k] = original * feasible;
  }
};

/// Scales the moving segments uniformly so that the largest limit ratio is exactly 1 (plus the
/// margin): the ratios scale as 1/k under a uniform scale k of the moving segments (the others
/// carry zero knot velocities and influence no neighbour). Returns the total duration.
double normalise(const Eigen::MatrixXd& q, const std::vector<bool>& moving,
                 const MotionLimits& limits, std::vector<double>& h) {
  const std::vector<SegmentLimit> ratios = limitsOf(q, h, Interpolation::Pchip, limits);
  double highest = 0.0;
  for (std::size_t k = 0; k < h.size(); ++k)
    if (moving[k]) highest = std::max(highest, ratios[k].ratio);
  double total = 0.0;
  for (std::size_t k = 0; k < h.size(); ++k) {
    if (moving[k] && highest > 0.0) h[k] *= highest * (1.0 + kMargin);
    total += h[k];
  }
  return total;
}

/// TOPP-RA (Pham & Pham 2018) on the waypoint grid: the path parameter is the joint-space arc
/// length s, the constraints |q'_j|·ṡ ≤ v_j and |q'_j·s̈ + q''_j·ṡ²| ≤ a_j hold at every grid
/// point, s̈ is constant per segment. A backward pass computes the largest controllable ṡ² at
/// each point (at rest at both ends and next to segments that do not move, where PCHIP stops),
/// a forward pass accelerates greedily within them. Returns the segment durations; segments
/// that do not move keep `fallback`'s value, segments between two rests get the quintic one.
std::vector<double> toppDurations(const Eigen::MatrixXd& q, const std::vector<bool>& moving,
                                  const MotionLimits& limits, const std::vector<double>& fallback) {
  const Eigen::Index dof = q.rows();
  // Runs of moving segments between rests; each run is its own rest-to-rest problem.
  std::vector<double> h = fallback;
  std::size_t k = 0;
  while (k < moving.size()) {
    if (!moving[k]) {
      ++k;
      continue;
    }
    std::size_t end = k;
    while (end < moving.size() && moving[end]) ++end;  // segments k … end−1 move
    const std::size_t points = end - k + 1;
    std::vector<double> ds(points - 1);
    for (std::size_t g = 0; g + 1 < points; ++g)
      ds[g] =
          (q.col(static_cast<Eigen::Index>(k + g + 1)) - q.col(static_cast<Eigen::Index>(k + g)))
              .norm();
    // Path derivatives by three-point differences on the non-uniform s grid.
    Eigen::MatrixXd d1(dof, static_cast<Eigen::Index>(points)),
        d2 = Eigen::MatrixXd::Zero(dof, static_cast<Eigen::Index>(points));
    for (std::size_t g = 0; g < points; ++g) {
      const auto col = static_cast<Eigen::Index>(g);
      const Eigen::VectorXd here = q.col(static_cast<Eigen::Index>(k + g));
      if (g == 0 || g + 1 == points) {
        const std::size_t a = g == 0 ? 0 : g - 1;
        d1.col(col) = (q.col(static_cast<Eigen::Index>(k + a + 1)) -
                       q.col(static_cast<Eigen::Index>(k + a))) /
                      ds[a];
        continue;
      }
      const double h0 = ds[g - 1], h1 = ds[g];
      const Eigen::VectorXd back = q.col(static_cast<Eigen::Index>(k + g - 1));
      const Eigen::VectorXd ahead = q.col(static_cast<Eigen::Index>(k + g + 1));
      d1.col(col) =
          (h0 * h0 * ahead - h1 * h1 * back - (h0 * h0 - h1 * h1) * here) / (h0 * h1 * (h0 + h1));
      d2.col(col) = 2.0 * (h0 * (ahead - here) - h1 * (here - back)) / (h0 * h1 * (h0 + h1));
    }
    // The interval of s̈ the constraints at grid point g allow for ṡ² = x (empty: lo > hi).
    const auto accelerations = [&](std::size_t g, double x, double& lo, double& hi) {
      lo = -INFINITY;
      hi = INFINITY;
      const auto col = static_cast<Eigen::Index>(g);
      for (Eigen::Index j = 0; j < dof; ++j) {
        const double a = limits.max_acceleration[j], dq = d1(j, col), ddq = d2(j, col) * x;
        if (std::abs(dq) < 1e-12) {
          if (std::abs(ddq) > a) lo = INFINITY;
          continue;
        }
        const double u0 = (-a - ddq) / dq, u1 = (a - ddq) / dq;
        lo = std::max(lo, std::min(u0, u1));
        hi = std::min(hi, std::max(u0, u1));
      }
    };
    std::vector<double> controllable(points, 0.0);  // largest ṡ² from which the end is reachable
    for (std::size_t g = points - 1; g-- > 0;) {
      if (g == 0) break;  // the start is at rest
      double velocity_cap = INFINITY;
      for (Eigen::Index j = 0; j < dof; ++j) {
        const double dq = std::abs(d1(j, static_cast<Eigen::Index>(g)));
        if (dq > 1e-12)
          velocity_cap = std::min(velocity_cap, std::pow(limits.max_velocity[j] / dq, 2));
      }
      const auto feasible = [&](double x) {
        double lo, hi;
        accelerations(g, x, lo, hi);
        lo = std::max(lo, -x / (2.0 * ds[g]));
        hi = std::min(hi, (controllable[g + 1] - x) / (2.0 * ds[g]));
        return lo <= hi;
      };
      double top = std::isfinite(velocity_cap) ? velocity_cap : 1e12;
      if (feasible(top)) {
        controllable[g] = top;
        continue;
      }
      double bottom = 0.0;
      for (int i = 0; i < 60; ++i) {
        const double middle = 0.5 * (bottom + top);
        (feasible(middle) ? bottom : top) = middle;
      }
      controllable[g] = bottom;
    }
    std::vector<double> x(points, 0.0);
    for (std::size_t g = 0; g + 1 < points; ++g) {
      double lo, hi;
      accelerations(g, x[g], lo, hi);
      const double u = std::min(hi, (controllable[g + 1] - x[g]) / (2.0 * ds[g]));
      x[g + 1] = std::clamp(x[g] + 2.0 * ds[g] * u, 0.0, controllable[g + 1]);
    }
    for (std::size_t g = 0; g + 1 < points; ++g) {
      const double speed = std::sqrt(x[g]) + std::sqrt(x[g + 1]);
      h[k + g] = speed > 1e-9 ? 2.0 * ds[g] / speed
                              : quinticDuration(q, static_cast<Eigen::Index>(k + g), limits);
    }
    k = end;
  }
  return h;
}

}  // namespace

Result<void> validateRetime(const Trajectory& trajectory, const MotionLimits& limits,
                            const RetimeSettings& settings) {
  if (trajectory.waypoints.empty()) return invalid("the trajectory has no waypoints");
  if (const auto problems = validateTrajectory(trajectory); !problems.empty())
    return invalid(describe(problems.front()));
  const int dof = trajectory.dof();
  if (limits.max_velocity.size() != dof || limits.max_acceleration.size() != dof ||
      limits.max_jerk.size() != dof)
    return invalid("the limits have " + std::to_string(limits.max_velocity.size()) +
                   " joints, the trajectory has " + std::to_string(dof));
  for (int j = 0; j < dof; ++j) {
    const std::string& joint = trajectory.metadata.joint_names[j];
    if (!positiveFinite(limits.max_velocity[j]))
      return invalid("max_velocity", "max_velocity of ", joint, " = ", limits.max_velocity[j],
                     " must be positive");
    if (!positiveFinite(limits.max_acceleration[j]))
      return invalid("max_acceleration", "max_acceleration of ", joint, " = ",
                     limits.max_acceleration[j], " must be positive");
    if (!positiveFinite(limits.max_jerk[j]))
      return invalid("max_jerk", "max_jerk of ", joint, " = ", limits.max_jerk[j],
                     " must be positive");
  }
  if (!(settings.speed_percent > 0.0 && settings.speed_percent <= 100.0))
    return invalid("speed",
                   "speed " + std::to_string(settings.speed_percent) + " % must be in (0, 100]");
  if (!positiveFinite(settings.min_segment_s))
    return invalid("min_segment_s", "min_segment_s = " + std::to_string(settings.min_segment_s) +
                                        " must be positive");
  if (settings.max_iterations < 1)
    return invalid("max_iterations", "max_iterations must be at least 1");
  if (!(settings.transition_margin >= 0.0 && settings.transition_margin < 1.0))
    return invalid(
        "transition_margin",
        "transition_margin = " + std::to_string(settings.transition_margin) + " must be in [0, 1)");
  if (!(settings.tcp_margin >= 0.0 && settings.tcp_margin < 1.0))
    return invalid("tcp_margin",
                   "tcp_margin = " + std::to_string(settings.tcp_margin) + " must be in [0, 1)");
  if (std::isnan(settings.tcp_speed_cap_mps))
    return invalid("tcp_speed_cap_mps", "tcp_speed_cap_mps must be a number");
  return ok();
}

RetimeResult retimeTrajectory(const Trajectory& trajectory, const MotionLimits& limits,
                              const RetimeSettings& settings, ProgressSink* progress) {
  RetimeResult result;
  if (const Result<void> valid = validateRetime(trajectory, limits, settings); !valid) {
    result.message = valid.error().text();
    return result;
  }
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

  if (law == Interpolation::Quintic && segments > 0) {
    // Starts from the rest-to-rest durations: TOPP-RA's grid profile knows no jerk, and a
    // segment it makes far too fast would stretch every other one in the first normalisation.
    if (!quinticDurations(q, moving, limits, settings, h, result.iterations, progress)) {
      result.status = RetimeStatus::Cancelled;
      result.message = "cancelled";
      return result;
    }
  }
  if (law == Interpolation::Pchip && segments > 0) {
    h = toppDurations(q, moving, limits, h);
    double total = normalise(q, moving, limits, h);
    // Refinement, alternating two moves that never lengthen the total and keep every limit:
    // a Gauss–Seidel sweep that shortens one segment at a time as far as the three segments its
    // duration influences stay within the limits, and a global step that rescales every segment
    // by its own ratio (damped by `exponent`), renormalises, and is kept only when shorter.
    LocalPchip local{q, limits, h};
    double exponent = kStepExponent;
    for (result.iterations = 0; result.iterations < settings.max_iterations; ++result.iterations) {
      const double before = total;
      for (std::size_t k = 0; k < segments; ++k)
        if (moving[k]) local.shorten(k);
      total = 0.0;
      for (double d : h) total += d;
      if (exponent > kMinStepExponent) {
        const std::vector<SegmentLimit> ratios = limitsOf(q, h, law, limits);
        std::vector<double> candidate = h;
        for (std::size_t k = 0; k < segments; ++k)
          if (moving[k] && ratios[k].ratio > 0.0)
            candidate[k] *= std::pow(ratios[k].ratio, exponent);
        const double candidate_total = normalise(q, moving, limits, candidate);
        if (candidate_total < total) {
          h = std::move(candidate);
          total = candidate_total;
        } else {
          exponent *= 0.5;
        }
      }
      if (progress && !progress->update("retime", static_cast<std::size_t>(result.iterations),
                                        static_cast<std::size_t>(settings.max_iterations))) {
        result.status = RetimeStatus::Cancelled;
        result.message = "cancelled";
        return result;
      }
      if (total > before * (1.0 - kSweepGain) && exponent <= kMinStepExponent) break;
    }
    normalise(q, moving, limits, h);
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
  result.limits = law == Interpolation::Quintic ? quinticLimits(q, h, limits, settings)
                                                : limitsOf(q, h, law, limits);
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
    case LimitKind::TcpSpeed:
      return "tcp_speed";
  }
  return "min_duration";
}

}  // namespace hg
