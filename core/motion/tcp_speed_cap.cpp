#include "core/motion/tcp_speed_cap.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/kinematics/kinematic_model.hpp"

namespace hg {

JointVector tcpReachBounds(const KinematicModel& model) {
  const int dof = model.dof();
  JointVector reach = JointVector::Zero(dof);
  for (int i = 0; i < dof; ++i) {
    if (!model.jointMovesFrame(i, model.tip_frame)) continue;
    if (model.joint_types[i] == JointType::Prismatic) {
      reach[i] = 1.0;
      continue;
    }
    // Axis i passes through its child frame's origin; the TCP is at most the chain of offsets
    // (and prismatic travels) away from it.
    double bound = 0.0;
    for (int f = model.tip_frame; f >= 0 && f != model.joint_frames[i];
         f = model.frames[f].parent) {
      const KinematicModel::Frame& frame = model.frames[f];
      bound += frame.p_parent_joint.norm();
      if (frame.type == JointType::Prismatic && frame.q_index >= 0)
        bound +=
            std::max(std::abs(model.lower[frame.q_index]), std::abs(model.upper[frame.q_index]));
    }
    reach[i] = bound;
  }
  return reach;
}

double tcpCertificateHorizon(const MotionLimits& limits, double cycle_s) {
  double longest = 0.0;
  for (int i = 0; i < limits.dof(); ++i) {
    const double a = limits.max_acceleration[i];
    longest = std::max(longest, 3.0 * a / limits.max_jerk[i] + limits.max_velocity[i] / a);
  }
  return longest + 2.0 * cycle_s;
}

JointVector tcpSpeedWeights(const KinematicModel& model,
                            const Eigen::Matrix<double, 6, Eigen::Dynamic>& jacobian,
                            const JointVector& reach, double cap_mps, double horizon_s) {
  const int dof = static_cast<int>(reach.size());
  JointVector weight(dof);
  const double growth = std::max(cap_mps, 0.0) * horizon_s;
  for (int i = 0; i < dof; ++i) {
    if (reach[i] <= 0.0 || model.joint_types[i] == JointType::Prismatic)
      weight[i] = reach[i];
    else
      weight[i] = std::min(reach[i], jacobian.col(i).head<3>().norm() + growth);
  }
  return weight;
}

TcpAllocation allocateTcpSpeed(const JointVector& weight, const JointVector& envelope,
                               const JointVector& direction, const JointVector& max_velocity,
                               double budget_mps) {
  const int dof = static_cast<int>(weight.size());
  TcpAllocation result;
  result.velocity_limit = max_velocity;
  auto limitAt = [&](int i, double lambda) {
    if (weight[i] <= 0.0) return max_velocity[i];
    if (direction[i] <= 0.0) return 0.0;
    return std::min(max_velocity[i], lambda * direction[i]);
  };
  // used(λ) = Σ ρ_i·max(envelope_i, u_i(λ)) is continuous and nondecreasing in λ.
  auto used = [&](double lambda) {
    double sum = 0.0;
    for (int i = 0; i < dof; ++i)
      if (weight[i] > 0.0) sum += weight[i] * std::max(envelope[i], limitAt(i, lambda));
    return sum;
  };
  double top = 0.0;  // from this λ on no limit changes
  for (int i = 0; i < dof; ++i)
    if (weight[i] > 0.0 && direction[i] > 0.0) top = std::max(top, max_velocity[i] / direction[i]);
  double lambda = std::numeric_limits<double>::infinity();  // u_i = max_velocity_i
  if (used(lambda) > budget_mps) {
    if (used(0.0) > budget_mps) {
      result.feasible = false;
      result.velocity_limit.setZero(dof);
      return result;
    }
    double lo = 0.0, hi = top;
    for (int iteration = 0; iteration < 60; ++iteration) {
      const double mid = 0.5 * (lo + hi);
      if (used(mid) <= budget_mps)
        lo = mid;
      else
        hi = mid;
    }
    lambda = lo;
    result.limited = true;
  }
  for (int i = 0; i < dof; ++i) result.velocity_limit[i] = limitAt(i, lambda);
  return result;
}

}  // namespace hg
