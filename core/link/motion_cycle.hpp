#pragma once
/// The motion half of every robot link's cycle: the online generator (MotionController), the
/// command mailbox that feeds it, the setpoint-stream slot and the peaks of what it commands.
/// A link's cycle asks it for one step per cycle (advance()), or for none when the robot did not
/// take the last one (hold()); it never waits and never allocates.
///
/// Threading: the post side (mailbox(), source().attach()/detach(), limits()) from any thread as
/// their headers say; everything else on the link's cycle thread only (or the thread that steps a
/// stepped link), or on the control thread while no cycle runs.

#include <atomic>
#include <optional>

#include "core/kinematics/kinematic_model.hpp"
#include "core/link/command_mailbox.hpp"
#include "core/link/motion_peaks.hpp"
#include "core/link/setpoint_source.hpp"
#include "core/motion/motion_controller.hpp"

namespace hg {

/// What one advance() did.
struct MotionStep {
  MotionStatus status = MotionStatus::Reached;  ///< the generator after the step
  bool clamped_target = false;                  ///< the delivered target was clamped in
};

class MotionCycle {
 public:
  /// The model must outlive the cycle; `motion` must be valid (validateMotionSettings()).
  MotionCycle(const KinematicModel& model, const MotionSettings& motion);

  /// A (re)start at rest at `position`: pending targets are dropped and a stream ends with
  /// FollowResult::LinkRestarted (it cannot go on from a new start pose).
  void restart(const JointVector& position);
  /// One cycle: the posted commands in (targets clamped into the joint limits), then the
  /// stream's next setpoint (unbounded but by follow()) or one generator step.
  MotionStep advance();
  /// The same with targets clamped into, and stream setpoints refused outside, [lower, upper]
  /// (e.g. an RSI correction window).
  MotionStep advance(const JointVector& lower, const JointVector& upper);
  /// A cycle without a step: the posted commands in (as advance(lower, upper)), but the robot
  /// did not take the last setpoint, which goes again.
  MotionStep resend(const JointVector& lower, const JointVector& upper);
  /// The link lost its robot: the shortest jerk-limited stop, a stream ends (StopRequested).
  void brake();
  /// One generator step without new commands (braking while the robot is lost).
  MotionStatus coast();

  const MotionController& controller() const { return m_controller; }
  const MotionLimits& limits() const { return m_limits; }
  CommandMailbox& mailbox() { return m_mailbox; }
  SourceSlot& source() { return m_source; }
  /// The generator has not settled on its target (any thread).
  bool moving() const { return m_moving.load(std::memory_order_relaxed); }
  void setMoving(bool moving) { m_moving.store(moving, std::memory_order_relaxed); }
  /// The arrival stamp (0: unstamped) of the newest target advance() or resend() delivered
  /// since the last call; empty when none was (target_latency_probe.hpp).
  std::optional<double> takeDeliveredArrival() {
    const std::optional<double> arrival_s = m_arrival_s;
    m_arrival_s.reset();
    return arrival_s;
  }
  const MotionPeaks& peaks() const { return m_peaks; }
  void resetPeaks() { m_peaks.reset(); }

 private:
  MotionStep advanceWithin(const JointVector& target_lower, const JointVector& target_upper,
                           const JointVector& stream_lower, const JointVector& stream_upper);
  MotionStatus settle(MotionStatus status);

  const MotionLimits m_limits;
  MotionController m_controller;
  CommandMailbox m_mailbox;
  SourceSlot m_source;
  MotionPeaks m_peaks;
  std::atomic<bool> m_moving{false};
  std::optional<double> m_arrival_s;  ///< cycle thread
  const double m_cycle_s;
};

}  // namespace hg
