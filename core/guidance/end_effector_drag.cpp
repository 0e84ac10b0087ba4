#include "core/guidance/end_effector_drag.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace hg {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxJoints>;

}  // namespace

EndEffectorDrag::EndEffectorDrag(const KinematicModel& model, std::optional<OpwSolver> opw,
                                 const EndEffectorDragSettings& settings)
    : m_model(model), m_opw(std::move(opw)), m_settings(settings) {}

EndEffectorDragResult EndEffectorDrag::step(KinematicData& data,
                                            const Eigen::Isometry3d& T_base_target,
                                            JointVector& q) const {
  EndEffectorDragResult result;
  const auto& s = m_settings;
  const int n = m_model.dof();

  // Closed form first: exact and least-change, taken only when it keeps the configuration and
  // stays within the per-frame step (which excludes flips and wild wrist swings).
  if (m_opw) {
    const Eigen::VectorXd current = q;
    const IkResult closed = m_opw->solve(T_base_target, current);
    if (closed.status == IkStatus::Success &&
        (closed.q - current).cwiseAbs().maxCoeff() <= s.max_joint_step_rad &&
        m_opw->configuration(closed.q) == m_opw->configuration(current)) {
      q = closed.q;
      result.reached = true;
      result.closed_form = true;
      result.position_error_m = closed.position_error_m;
      result.orientation_error_rad = closed.orientation_error_rad;
      forwardKinematics(m_model, data, q);
      return result;
    }
  }

  // Damped least squares from the current joints: continuous, so no configuration flips.
  Jacobian J(6, n);
  JointVector step(n);
  double remaining_step = s.max_joint_step_rad;
  Eigen::Isometry3d current = tipPose(m_model, data, q);
  Vector6d e = weightedPoseError(T_base_target, current, s.orientation_weight_m);
  double previous_cost = e.squaredNorm();
  bool stalled = false;
  for (int it = 0; it < s.iterations_per_frame && remaining_step > 1e-12; ++it) {
    std::tie(result.position_error_m, result.orientation_error_rad) =
        poseError(T_base_target, current);
    if (result.position_error_m < s.position_tolerance_m &&
        result.orientation_error_rad < s.orientation_tolerance_rad)
      break;
    computeJacobian(m_model, data);
    J = data.jacobian;
    J.bottomRows<3>() *= s.orientation_weight_m;
    Matrix6d JJt = J * J.transpose();
    // Damping by the smallest singular value (Chiaverini 1997): none away from singularities,
    // growing smoothly to max_damping as σ_min falls below the threshold.
    const Eigen::SelfAdjointEigenSolver<Matrix6d> eigen(JJt, Eigen::EigenvaluesOnly);
    const double sigma_min = std::sqrt(std::max(0.0, eigen.eigenvalues()[0]));
    double lambda2 = 1e-12;
    if (sigma_min < s.singular_value_threshold) {
      const double ratio = sigma_min / s.singular_value_threshold;
      lambda2 = s.max_damping * s.max_damping * (1.0 - ratio * ratio);
      result.near_singularity = true;
    }
    JJt.diagonal().array() += lambda2;
    step = J.transpose() * JJt.ldlt().solve(e);
    const double largest = step.cwiseAbs().maxCoeff();
    if (largest > remaining_step) step *= remaining_step / largest;
    JointVector candidate = q + step;
    for (int i = 0; i < n; ++i)
      candidate[i] = std::clamp(candidate[i], m_model.lower[i], m_model.upper[i]);
    const Eigen::Isometry3d trial = tipPose(m_model, data, candidate);
    const Vector6d trial_e = weightedPoseError(T_base_target, trial, s.orientation_weight_m);
    if (trial_e.squaredNorm() >= previous_cost) {  // no progress: a limit, or beyond reach
      stalled = true;
      break;
    }
    remaining_step -= (candidate - q).cwiseAbs().maxCoeff();
    q = candidate;
    current = trial;
    e = trial_e;
    previous_cost = trial_e.squaredNorm();
  }
  forwardKinematics(m_model, data, q);
  std::tie(result.position_error_m, result.orientation_error_rad) =
      poseError(T_base_target, current);
  result.reached = result.position_error_m < s.position_tolerance_m &&
                   result.orientation_error_rad < s.orientation_tolerance_rad;
  // Out of reach: the descent stalled short of the target (not merely rate-limited this frame).
  result.out_of_reach = !result.reached && stalled;
  return result;
}

}  // namespace hg
