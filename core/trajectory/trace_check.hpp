#pragma once
/// Ground truth for a replay: how close a traced setpoint stream (e.g. what the RSI controller
/// received every cycle) came to each taught waypoint, where it ended, and the peaks of its
/// motion by finite differences, against the joint limits and the TCP cap.

#include <Eigen/Core>
#include <vector>

#include "core/kinematics/kinematic_model.hpp"
#include "core/motion/motion_types.hpp"
#include "core/trajectory/trajectory.hpp"

namespace hg {

struct TraceCheck {
  /// Per waypoint: the ∞-norm distance to the nearest point of the traced polyline (the
  /// setpoints joined by straight lines, as the controller interpolates between cycles), rad.
  std::vector<double> waypoint_distance_rad;
  double worst_waypoint_distance_rad = 0.0;
  int worst_waypoint = -1;
  double end_error_rad = 0.0;  ///< ∞-norm of the last setpoint − the last waypoint
  /// Largest finite-difference peak over the limit, any joint (≤ 1: within): |Δq|/T over v,
  /// |Δ²q|/T² over a, |Δ³q|/T³ over j. Differences bound the continuous peaks from below.
  double velocity_ratio = 0.0, acceleration_ratio = 0.0, jerk_ratio = 0.0;
  double peak_tcp_speed_mps = 0.0;  ///< |FK(q_k+1) − FK(q_k)| / T
  bool within_position_limits = true;
};

/// Checks `trace` (one joint vector per cycle of `cycle_s`) against the taught waypoints.
TraceCheck checkTrace(const Trajectory& taught, const std::vector<Eigen::VectorXd>& trace,
                      double cycle_s, const MotionLimits& limits, const KinematicModel& model);

}  // namespace hg
