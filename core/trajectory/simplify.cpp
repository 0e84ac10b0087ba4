#include "core/trajectory/simplify.hpp"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

#include "core/trajectory/trajectory_check.hpp"

namespace hg {
namespace {

/// Distance from p to the segment [a, b] (any dimension).
double segmentDistance(const Eigen::VectorXd& p, const Eigen::VectorXd& a,
                       const Eigen::VectorXd& b) {
  const Eigen::VectorXd ab = b - a;
  const double length2 = ab.squaredNorm();
  const double u = length2 > 0.0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (p - (a + u * ab)).norm();
}

/// Deviation of each interior waypoint of [first, last] from the path between the two.
class Deviation {
 public:
  Deviation(const Trajectory& trajectory, const SimplifySettings& settings,
            const KinematicModel* model)
      : m_trajectory(trajectory), m_settings(settings), m_model(model) {
    if (settings.space == SimplifySpace::Tcp) {
      m_data = std::make_unique<KinematicData>(*model);
      m_tips.reserve(trajectory.size());
      for (const Waypoint& w : trajectory.waypoints) m_tips.push_back(tip(w.q));
    }
  }

  /// Fills `out` with the deviation of waypoints first+1 … last−1.
  void compute(int first, int last, std::vector<double>& out) {
    out.clear();
    const Eigen::VectorXd& a = m_trajectory.waypoints[first].q;
    const Eigen::VectorXd& b = m_trajectory.waypoints[last].q;
    if (m_settings.space == SimplifySpace::Joint) {
      for (int i = first + 1; i < last; ++i)
        out.push_back(segmentDistance(m_trajectory.waypoints[i].q, a, b));
      return;
    }
    // The tip curve of the chord, sampled; distances to that polyline.
    const int samples = std::max(2, m_settings.tcp_curve_samples);
    m_curve.clear();
    m_curve.push_back(m_tips[first]);
    for (int s = 1; s < samples; ++s) {
      const double u = static_cast<double>(s) / samples;
      m_curve.push_back(tip(a + u * (b - a)));
    }
    m_curve.push_back(m_tips[last]);
    for (int i = first + 1; i < last; ++i) {
      double best = INFINITY;
      for (std::size_t s = 0; s + 1 < m_curve.size(); ++s)
        best = std::min(best, segmentDistance(m_tips[i], m_curve[s], m_curve[s + 1]));
      out.push_back(best);
    }
  }

 private:
  Eigen::VectorXd tip(const Eigen::VectorXd& q) {
    return tipPose(*m_model, *m_data, q).translation();
  }

  const Trajectory& m_trajectory;
  const SimplifySettings& m_settings;
  const KinematicModel* m_model;
  std::unique_ptr<KinematicData> m_data;
  std::vector<Eigen::VectorXd> m_tips;
  std::vector<Eigen::VectorXd> m_curve;
};

}  // namespace

Result<void> validateSimplify(const Trajectory& trajectory, const SimplifySettings& settings,
                              const KinematicModel* model) {
  if (const auto problems = validateTrajectory(trajectory); !problems.empty())
    return invalid(describe(problems.front()));
  if (!(settings.tolerance > 0.0) || !std::isfinite(settings.tolerance))
    return invalid("tolerance",
                   "tolerance " + std::to_string(settings.tolerance) + " must be positive");
  if (settings.space == SimplifySpace::Tcp) {
    if (!model) return invalid("simplifying in TCP space needs the robot model");
    if (Result<void> mismatch = compareJoints(trajectory, *model); !mismatch) return mismatch;
    if (settings.tcp_curve_samples < 2)
      return invalid("tcp_curve_samples", "tcp_curve_samples must be at least 2");
  }
  return ok();
}

SimplifyResult simplifyTrajectory(const Trajectory& trajectory, const SimplifySettings& settings,
                                  const KinematicModel* model) {
  SimplifyResult result;
  const int n = static_cast<int>(trajectory.size());
  if (n <= 2) {
    for (int i = 0; i < n; ++i) result.kept.push_back(i);
    return result;
  }
  Deviation deviation(trajectory, settings, model);
  std::vector<bool> keep(static_cast<std::size_t>(n), false);
  keep.front() = keep.back() = true;
  std::vector<std::pair<int, int>> stack{{0, n - 1}};  // explicit: no recursion depth limit
  std::vector<double> distances;
  while (!stack.empty()) {
    const auto [first, last] = stack.back();
    stack.pop_back();
    if (last - first < 2) continue;
    deviation.compute(first, last, distances);
    const auto worst = std::max_element(distances.begin(), distances.end());
    if (*worst > settings.tolerance) {
      const int split = first + 1 + static_cast<int>(worst - distances.begin());
      keep[static_cast<std::size_t>(split)] = true;
      stack.emplace_back(first, split);
      stack.emplace_back(split, last);
    }
  }
  for (int i = 0; i < n; ++i)
    if (keep[static_cast<std::size_t>(i)]) result.kept.push_back(i);
  for (std::size_t k = 0; k + 1 < result.kept.size(); ++k) {
    deviation.compute(result.kept[k], result.kept[k + 1], distances);
    for (double d : distances) result.max_deviation = std::max(result.max_deviation, d);
  }
  return result;
}

Trajectory keepWaypoints(const Trajectory& trajectory, const std::vector<int>& kept) {
  Trajectory result;
  result.metadata = trajectory.metadata;
  result.interpolation = trajectory.interpolation;
  result.waypoints.reserve(kept.size());
  for (int i : kept) result.waypoints.push_back(trajectory.waypoints[static_cast<std::size_t>(i)]);
  return result;
}

IdleTrim trimIdleEnds(Trajectory& trajectory, double tolerance_rad) {
  IdleTrim trim;
  std::vector<Waypoint>& w = trajectory.waypoints;
  const int n = static_cast<int>(w.size());
  if (n < 3) return trim;
  const auto moved = [&](int i, int from) {
    return (w[i].q - w[from].q).cwiseAbs().maxCoeff() > tolerance_rad;
  };
  int first_moving = 1;
  while (first_moving < n && !moved(first_moving, 0)) ++first_moving;
  if (first_moving == n) return trim;  // it never moved: nothing to tell the ends from
  int last_moving = n - 2;
  while (last_moving > 0 && !moved(last_moving, n - 1)) --last_moving;
  // Kept: [begin, end], at least the step that first moves.
  const int begin = first_moving - 1, end = std::max(last_moving + 1, first_moving);
  trim.front_waypoints = begin;
  trim.back_waypoints = n - 1 - end;
  trim.front_s = w[begin].t_s - w[0].t_s;
  trim.back_s = w[n - 1].t_s - w[end].t_s;
  const double t0 = w[0].t_s;
  w.erase(w.begin() + end + 1, w.end());
  w.erase(w.begin(), w.begin() + begin);
  for (Waypoint& waypoint : w) waypoint.t_s -= trim.front_s;
  w.front().t_s = t0;  // exact, not shifted by rounding
  return trim;
}

Result<void> validateSmooth(const Trajectory& trajectory, const SmoothSettings& settings) {
  if (const auto problems = validateTrajectory(trajectory); !problems.empty())
    return invalid(describe(problems.front()));
  if (!(settings.strength > 0.0) || !std::isfinite(settings.strength))
    return invalid("strength",
                   "strength " + std::to_string(settings.strength) + " must be positive");
  const int dof = trajectory.dof();
  if ((settings.lower.size() != 0 && settings.lower.size() != dof) ||
      settings.upper.size() != settings.lower.size())
    return invalid("the clamp limits must both be empty or have " + std::to_string(dof) +
                   " values");
  return ok();
}

Eigen::MatrixXd smoothJoints(const Trajectory& trajectory, const SmoothSettings& settings) {
  const int n = static_cast<int>(trajectory.size());
  const int dof = trajectory.dof();
  Eigen::MatrixXd q(dof, n);
  for (int k = 0; k < n; ++k) q.col(k) = trajectory.waypoints[static_cast<std::size_t>(k)].q;
  if (n < 4) return q;

  // Unknowns: waypoints 1 … n−2 (the ends are fixed). Normal equations of
  // min Σ|q − q₀|² + λ Σ_i (q_{i+3} − 3q_{i+2} + 3q_{i+1} − q_i)².
  const int m = n - 2;
  const double lambda = settings.strength;
  constexpr double kStencil[4] = {-1.0, 3.0, -3.0, 1.0};
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::MatrixXd rhs = q.middleCols(1, m).transpose();  // m × dof
  for (int i = 0; i < m; ++i) entries.emplace_back(i, i, 1.0);
  for (int row = 0; row + 3 < n; ++row) {
    for (int a = 0; a < 4; ++a) {
      const int ia = row + a;
      if (ia == 0 || ia == n - 1) continue;  // fixed: its terms go to the right-hand side
      for (int b = 0; b < 4; ++b) {
        const int ib = row + b;
        const double w = lambda * kStencil[a] * kStencil[b];
        if (ib == 0 || ib == n - 1)
          rhs.row(ia - 1) -= w * q.col(ib).transpose();
        else
          entries.emplace_back(ia - 1, ib - 1, w);
      }
    }
  }
  Eigen::SparseMatrix<double> system(m, m);
  system.setFromTriplets(entries.begin(), entries.end());
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(system);
  const Eigen::MatrixXd solution = solver.solve(rhs);  // m × dof
  q.middleCols(1, m) = solution.transpose();
  if (settings.lower.size() == dof)
    for (int k = 1; k + 1 < n; ++k)
      q.col(k) = q.col(k).cwiseMax(settings.lower).cwiseMin(settings.upper);
  return q;
}

}  // namespace hg
