#include <Eigen/Cholesky>
#include <cmath>
#include <random>

#include "core/kinematics/ik.hpp"

namespace hg {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;

struct Attempt {
  Eigen::VectorXd q;
  double position_error = 0, orientation_error = 0;
  int iterations = 0;
  bool converged = false;
};

Attempt descend(const KinematicModel& model, KinematicData& data, const Eigen::Isometry3d& target,
                Eigen::VectorXd q, const NumericIkSettings& s) {
  Attempt out;
  const int n = model.dof();
  const double w = s.orientation_weight_m;
  double lambda = s.initial_damping;
  Eigen::Isometry3d current = tipPose(model, data, q);
  Vector6d e = weightedPoseError(target, current, w);
  double cost = e.squaredNorm();
  Eigen::MatrixXd J(6, n), A(n, n);
  Eigen::VectorXd g(n), candidate(n);
  int it = 0;
  for (; it < s.max_iterations; ++it) {
    auto [pos, ori] = poseError(target, current);
    if (pos < s.position_tolerance_m && ori < s.orientation_tolerance_rad) {
      out.converged = true;
      break;
    }
    computeJacobian(model, data);
    J = data.jacobian;
    J.bottomRows<3>() *= w;
    A.noalias() = J.transpose() * J;
    g.noalias() = J.transpose() * e;
    bool improved = false;
    while (lambda < 1e10) {
      Eigen::MatrixXd damped = A;
      damped.diagonal().array() += lambda * (1.0 + A.diagonal().array());
      candidate = model.clampToLimits(q + damped.ldlt().solve(g));
      const Eigen::Isometry3d trial = tipPose(model, data, candidate);
      const Vector6d trial_e = weightedPoseError(target, trial, w);
      if (trial_e.squaredNorm() < cost) {
        q = candidate;
        current = trial;
        e = trial_e;
        cost = trial_e.squaredNorm();
        lambda = std::max(lambda / 5.0, 1e-12);
        improved = true;
        break;
      }
      lambda *= 8.0;
    }
    if (!improved) break;  // stuck: at a limit, a singularity, or out of reach
  }
  forwardKinematics(model, data, q);  // leave data consistent with the returned q
  std::tie(out.position_error, out.orientation_error) = poseError(target, current);
  out.converged = out.position_error < s.position_tolerance_m &&
                  out.orientation_error < s.orientation_tolerance_rad;
  out.q = std::move(q);
  out.iterations = it;
  return out;
}

double totalChange(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).lpNorm<1>();
}

}  // namespace

Vector6d weightedPoseError(const Eigen::Isometry3d& target, const Eigen::Isometry3d& current,
                           double orientation_weight_m) {
  Vector6d e;
  e.head<3>() = target.translation() - current.translation();
  const Eigen::AngleAxisd rotation(target.linear() * current.linear().transpose());
  e.tail<3>() = orientation_weight_m * rotation.angle() * rotation.axis();
  return e;
}

std::pair<double, double> poseError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const double position = (a.translation() - b.translation()).norm();
  const double orientation = Eigen::AngleAxisd(a.linear() * b.linear().transpose()).angle();
  return {position, std::abs(orientation)};
}

IkResult solveIkNumeric(const KinematicModel& model, KinematicData& data,
                        const Eigen::Isometry3d& T_base_tip, const Eigen::VectorXd& seed,
                        const NumericIkSettings& settings) {
  IkResult result;
  if (seed.size() != model.dof() || !seed.allFinite() || !T_base_tip.matrix().allFinite())
    return result;

  Attempt best = descend(model, data, T_base_tip, model.clampToLimits(seed), settings);
  int iterations = best.iterations;
  if (!best.converged) {
    std::mt19937 rng(settings.random_seed);
    for (int r = 0; r < settings.random_restarts; ++r) {
      Eigen::VectorXd start(model.dof());
      for (int i = 0; i < model.dof(); ++i) {
        const double lo = std::isfinite(model.lower[i]) ? model.lower[i] : -M_PI;
        const double hi = std::isfinite(model.upper[i]) ? model.upper[i] : M_PI;
        start[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
      }
      Attempt attempt = descend(model, data, T_base_tip, start, settings);
      iterations += attempt.iterations;
      const bool better =
          attempt.converged
              ? (!best.converged || totalChange(attempt.q, seed) < totalChange(best.q, seed))
              : (!best.converged &&
                 attempt.position_error +
                         settings.orientation_weight_m * attempt.orientation_error <
                     best.position_error + settings.orientation_weight_m * best.orientation_error);
      if (better) best = std::move(attempt);
    }
  }
  forwardKinematics(model, data, best.q);
  result.status = best.converged ? IkStatus::Success : IkStatus::NotReached;
  result.q = best.q;
  result.position_error_m = best.position_error;
  result.orientation_error_rad = best.orientation_error;
  result.iterations = iterations;
  return result;
}

}  // namespace hg
