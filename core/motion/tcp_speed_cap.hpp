#pragma once
/// The TCP speed cap's certificate (used by MotionController).
///
/// The speed of the TCP (the tip frame's origin) is |J_v·q̇| ≤ S = Σ_i ρ_i·|q̇_i| whenever
/// ρ_i ≥ ‖J_v,i‖, the distance of the TCP from axis i (1 for a prismatic joint). Only the joints
/// after axis i move the TCP relative to that axis, so while S ≤ cap no such distance changes
/// faster than the cap: ρ_i = min(reach_i, ‖J_v,i(q_k)‖ + cap·horizon) bounds ‖J_v,i‖ for
/// `horizon` seconds after cycle k. Each joint's speed is bounded by the peak speed of its plan,
/// so a plan whose Σ ρ_i·peak_i is within the cap keeps the TCP under the cap, continuously
/// between setpoints too; braking never raises a peak, and the horizon outlasts the longest
/// stop, so a certificate that cannot be renewed is never needed beyond its horizon.

#include <Eigen/Core>

#include "core/motion/joint_vector.hpp"
#include "core/motion/motion_types.hpp"

namespace hg {

class KinematicModel;

/// Per joint, an upper bound of the TCP's distance from its axis over all configurations (the
/// sum of the link offsets in between), m; 0 for joints that do not move the TCP, 1 (the
/// Jacobian column norm) for prismatic joints.
JointVector tcpReachBounds(const KinematicModel& model);

/// How long a certificate must hold: the longest shortest stop within the limits
/// (3·a/j + v/a per joint) plus two cycles, s.
double tcpCertificateHorizon(const MotionLimits& limits, double cycle_s);

/// Weights ρ_i (m/rad) from the tip Jacobian at the current configuration (rows [v; ω]).
JointVector tcpSpeedWeights(const KinematicModel& model,
                            const Eigen::Matrix<double, 6, Eigen::Dynamic>& jacobian,
                            const JointVector& reach, double cap_mps, double horizon_s);

/// Velocity limits that keep the certified TCP speed within a budget.
struct TcpAllocation {
  JointVector velocity_limit;  ///< rad/s per joint
  bool feasible = true;        ///< false: the speeds already committed exceed the budget
  bool limited = false;        ///< the budget lowered at least one joint's limit
};

/// Largest limits u_i = min(max_velocity_i, λ·direction_i) (the synchronised motion direction)
/// with Σ ρ_i·max(envelope_i, u_i) ≤ budget; joints with ρ_i = 0 keep max_velocity_i. When even
/// Σ ρ_i·envelope_i exceeds the budget, returns feasible = false and zero limits (brake).
TcpAllocation allocateTcpSpeed(const JointVector& weight, const JointVector& envelope,
                               const JointVector& direction, const JointVector& max_velocity,
                               double budget_mps);

}  // namespace hg
