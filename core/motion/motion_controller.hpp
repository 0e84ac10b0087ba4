#pragma once
/// The motion layer between guidance targets and a robot link: an online trajectory generator
/// (jerk-limited, time-synchronised, always valid) plus the TCP speed cap. One instance per link,
/// stepped once per control cycle by the link's cycle thread.
///
/// Threading: not thread-safe. The owning link calls every method from its cycle thread, and
/// hands targets over from other threads through its own lock-free or short-locked mailbox.
/// No method allocates after construction.

#include <cstdint>
#include <memory>

#include "core/kinematics/kinematic_model.hpp"
#include "core/motion/joint_vector.hpp"

namespace hg {

struct MotionSettings {
  double cycle_s = 0.004;               ///< control cycle (RSI: 0.004 or 0.012)
  double velocity_fraction = 0.5;       ///< share of the URDF velocity limits used by default
  double acceleration_per_velocity = 4.0;  ///< a_max = this × v_max (1/s), per joint
  double jerk_per_acceleration = 20.0;     ///< j_max = this × a_max (1/s), per joint
  double tcp_speed_cap_mps = 0.25;      ///< ISO 10218 reduced speed while hand-guiding; ≤0: off
  double position_tolerance_rad = 1e-6; ///< "reached" when within this of the target and at rest
};

/// Per-joint limits the generator enforces (explicit values override the derived defaults).
struct MotionLimits {
  JointVector lower, upper;        ///< rad
  JointVector max_velocity;        ///< rad/s
  JointVector max_acceleration;    ///< rad/s²
  JointVector max_jerk;            ///< rad/s³

  /// Limits derived from the model and the settings' fractions.
  static MotionLimits fromModel(const KinematicModel& model, const MotionSettings& settings);
};

enum class MotionStatus {
  Moving,    ///< tracking the target
  Reached,   ///< at rest on the target
  Stopping,  ///< executing a requested stop
  Stopped    ///< at rest after a requested stop; holds until the next target
};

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
  /// Enables or changes the TCP speed cap (m/s; ≤0 switches it off).
  void setTcpSpeedCap(double cap_mps);

  /// Advances one cycle. Afterwards position()/velocity()/acceleration() hold the new setpoint.
  MotionStatus step();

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
