#pragma once
/// The motion layer between guidance targets and a robot link: an online trajectory generator
/// (jerk-limited, time-synchronised, always valid) plus the TCP speed cap. One instance per link,
/// stepped once per control cycle by the link's cycle thread.
///
/// Guarantees (exact arithmetic; rounding adds ~1e-12):
/// - Every setpoint keeps the position limits, |v| ≤ max_velocity, |a| ≤ max_acceleration and
///   |Δa| ≤ max_jerk·cycle_s, whatever the targets do (online_trajectory_generator.hpp).
/// - TCP speed cap: the speed of the tip frame's origin along the setpoint trajectory, between
///   setpoints too, stays ≤ (1 − 1e-4)·cap, so both |J_v·q̇| at a setpoint and
///   |FK(q_k+1) − FK(q_k)| / cycle_s do. This holds whenever the cap was in force when the motion
///   started from rest; after the cap is switched on or lowered during a motion, the setpoints
///   brake under it within max_i(3·a_i/j_i + v_i/a_i) + 2 cycles. The certificate bounds the speed
///   by Σ_i ρ_i·|q̇_i| ≥ |J_v·q̇| (tcp_speed_cap.hpp), so peaks are typically ~80 % of the cap.
///
/// Threading: not thread-safe. The owning link calls every method from its cycle thread, and
/// hands targets over from other threads through its own lock-free or short-locked mailbox.
/// No method allocates after construction.

#include <cstdint>
#include <memory>

#include "core/kinematics/kinematic_model.hpp"
#include "core/motion/joint_vector.hpp"
#include "core/motion/motion_types.hpp"
#include "core/motion/setpoint.hpp"

namespace hg {

class MotionController {
 public:
  /// `model` supplies the TCP Jacobian for the speed cap (its tip frame is the TCP). The model
  /// must outlive the controller.
  MotionController(const KinematicModel& model, const MotionLimits& limits,
                   const MotionSettings& settings);
  ~MotionController();
  MotionController(const MotionController&) = delete;
  MotionController& operator=(const MotionController&) = delete;

  /// Sets the state (e.g. the robot's measured joints at connect) with zero velocity.
  void reset(const JointVector& position);
  /// Validates and accepts a target; rejects (returns false, counts) NaN, wrong size or
  /// out-of-limit targets, keeping the previous target.
  bool setTarget(const JointVector& target);
  /// Shortest jerk-limited stop; the next accepted setTarget() resumes motion.
  void requestStop();
  /// Operator speed override in (0, 1]; applied with jerk-limited braking when lowered.
  void setVelocityScale(double scale);
  /// Enables or changes the TCP speed cap (m/s; ≤0 switches it off, NaN is ignored).
  void setTcpSpeedCap(double cap_mps);

  /// Advances one cycle. Afterwards position()/velocity()/acceleration() hold the new setpoint.
  MotionStatus step();
  /// Advances one cycle in setpoint-stream mode: the generator is only the safety filter.
  /// `setpoint` becomes the new setpoint exactly when it keeps every limit the generator
  /// enforces (OnlineTrajectoryGenerator::checkFollow()) and the TCP cap (|J_v·q̇| ≤ cap);
  /// otherwise it is refused, and this cycle starts the shortest jerk-limited stop instead.
  FollowVerdict follow(const Setpoint& setpoint);
  /// The status after the last step() or follow().
  MotionStatus status() const;

  const JointVector& position() const;
  const JointVector& velocity() const;
  const JointVector& acceleration() const;
  const JointVector& target() const;
  /// TCP speed of the last step's setpoint motion, m/s.
  double tcpSpeed() const;
  std::uint64_t rejectedTargets() const;
  const MotionLimits& limits() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace hg
