#pragma once
/// The RSI answer path without the socket: one received datagram in, one answer out, one
/// step of the cyclic core's generator (motion_cycle.hpp) in between. RsiLink runs it as its
/// exchange on its thread; tests and the benchmark feed it bytes directly.
///
/// Per packet: parse → (first packet with axes) take the start pose, reset the generator there
/// → measured state from AIPos (velocity by differencing) → hand over the mailbox's commands →
/// one generator step → AK = commanded − start pose (controller degrees), clamped to the
/// per-cycle step the limits allow and to the correction window → `<Sen>` answer.
/// Malformed packets, repeated or reordered IPOCs and packets without axes are answered holding
/// the last correction (zero before the first state), with the IPOC echoed (salvaged when
/// possible). When the controller's Delay counter shows that it dropped our last answer, the
/// next step is bounded from the correction it still holds.
/// After a loss (rearm()), the next packet with axes starts a new session at its pose, unless
/// the controller's Delay counter kept counting: then it is the same RSI context, which still
/// applies AK relative to its first start pose, and the session resumes there from the
/// correction the controller holds (a fresh start would send AK = 0: a jump back to the start).
///
/// Threading: none; one thread calls everything. handle() never allocates and never throws.

#include <cstdint>
#include <span>
#include <string_view>

#include <memory>
#include "core/kinematics/kinematic_model.hpp"
#include "core/link/robot_link.hpp"
#include "core/link/rsi_link.hpp"

#include "core/link/motion_cycle.hpp"
#include "core/link/rsi_protocol.hpp"

namespace hg {

/// What one handled packet did.
struct RsiCycle {
  rsi::ParseStatus status = rsi::ParseStatus::Ok;  ///< of the received packet
  std::size_t answer_size = 0;  ///< bytes written to the answer buffer (0: send nothing)
  std::uint64_t ipoc = 0;       ///< the IPOC answered
  bool state = false;           ///< the packet carried axes: measured state updated, one step
  bool started = false;         ///< this packet set a new start pose (or resumed, below)
  bool resumed = false;         ///< after a loss, the same RSI context: start pose kept
  bool start_rejected = false;  ///< its start pose lies outside the joint limits (held at 0)
  bool duplicate = false;       ///< same IPOC as the previous packet
  /// The controller dropped our answer to the packet just before (its Delay rose): this cycle
  /// sends that setpoint again instead of a new one (the controller's cycle is the clock).
  bool resent = false;
  bool has_delay = false;           ///< the packet carried the controller's Delay counter
  std::uint64_t delay = 0;          ///< that counter
  bool clamped_correction = false;  ///< a bound clamped the AK
  bool clamped_target = false;      ///< the delivered target was clamped into the window
  MotionStatus motion = MotionStatus::Reached;  ///< generator status after the step
};

class RsiSession {
 public:
  /// Throws LoadError when the settings do not fit the model. `motion` (the link's cyclic core,
  /// built with settings.motion) supplies the generator, and each cycle its mailbox's targets and
  /// stops, or, while a source is attached, the stream's setpoint (refused outside the correction
  /// window) instead of a step. Model and motion must outlive the session.
  RsiSession(const KinematicModel& model, const RsiLinkSettings& settings, MotionCycle& motion);
  /// The same with a MotionCycle of its own (tests, benchmarks): see motion().
  RsiSession(const KinematicModel& model, const RsiLinkSettings& settings);

  /// Handles one datagram received at `stamp_s` (any monotonic clock, s); writes the answer
  /// into `answer` (kMaxAnswerBytes suffice).
  RsiCycle handle(std::string_view datagram, double stamp_s, std::span<char> answer);
  /// After a loss: the next packet with axes starts a new session, or resumes this one when its
  /// Delay counter shows the same RSI context.
  void rearm();

  bool started() const { return m_started; }
  /// Start pose of the current session, controller degrees.
  const rsi::Axes& startPose() const { return m_start_deg; }
  /// The last AK sent, deg.
  const rsi::Axes& lastCorrection() const { return m_correction_deg; }
  /// Measured (AIPos) and commanded (sent) state of the last state packet, URDF radians.
  const RobotState& state() const { return m_state; }
  const MotionController& controller() const { return m_motion.controller(); }
  const MotionLimits& limits() const { return m_motion.limits(); }
  /// The generator, mailbox and stream slot it steps.
  MotionCycle& motion() { return m_motion; }

  /// Controller axes (deg) of URDF joints (rad), and back, through the settings' mapping.
  rsi::Axes toAxes(const JointVector& q) const;
  JointVector toJoints(const rsi::Axes& axes_deg) const;

 private:
  std::size_t answerHolding(std::uint64_t ipoc, std::span<char> answer) const;
  void start(const rsi::Axes& start_deg);
  void resume(const rsi::Axes& pose_deg);

  RsiSession(const KinematicModel& model, const RsiLinkSettings& settings, MotionCycle* motion);

  const KinematicModel& m_model;
  RsiLinkSettings m_settings;
  std::unique_ptr<MotionCycle> m_own_motion;  ///< without a link's cycle
  MotionCycle& m_motion;
  rsi::Axes m_step_deg{};  ///< largest AK change per cycle the velocity limits allow, deg

  bool m_started = false;
  rsi::Axes m_start_deg{};
  rsi::Axes m_correction_deg{};  ///< the last AK sent
  rsi::Axes m_applied_deg{};     ///< the AK the controller is believed to apply
  bool m_has_delay = false;
  std::uint64_t m_last_delay = 0;
  bool m_resumable = false;         ///< rearmed from a session whose packets carried Delay
  std::uint64_t m_rearm_delay = 0;  ///< the Delay counter when it was rearmed
  JointVector m_window_lower, m_window_upper;  ///< targets are clamped into these, rad
  bool m_have_ipoc = false;
  std::uint64_t m_last_ipoc = 0;
  bool m_last_answer_stepped = false;  ///< the last answer carried a new setpoint
  int m_stale_run = 0;                 ///< stale packets with advancing stamps in a row
  std::uint64_t m_stale_ipoc = 0;
  double m_last_stamp_s = 0.0;
  RobotState m_state;
};

}  // namespace hg
