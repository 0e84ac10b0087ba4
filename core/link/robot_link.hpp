#pragma once
/// The robot-link extension point: how HandGuide talks to a robot. The simulated KR 5
/// (simulated_link.hpp) is the reference implementation; KUKA RSI (rsi_link.hpp) is its sibling.
///
/// A link owns the online trajectory generator: callers hand it joint *targets* whenever they
/// like, and the link's own cycle (the controller's 4 ms or 12 ms clock for RSI, a timer or
/// explicit step() calls for the simulator) advances the generator and sends setpoints, so
/// every commanded motion respects the joint, velocity, acceleration and jerk limits.
///
/// Threading contract:
/// - connect()/disconnect() are called from one control thread (GUI or CLI main thread).
/// - setTarget(), requestStop(), latestState(), status() and statistics() may be called from any
///   thread at any time; they never block for longer than a short critical section and never
///   allocate.
/// - The cycle runs on the link's own thread (RSI, real-time simulator) or on the caller's
///   thread (stepped simulator). Nothing calls back into user code from the cycle thread.

#include <cstdint>
#include <string>

#include "core/common/result.hpp"
#include "core/motion/joint_vector.hpp"

namespace hg {

class SetpointSource;

enum class LinkState {
  Disconnected,  ///< not started
  Waiting,       ///< started, no state from the robot yet
  Connected,     ///< exchanging state and setpoints every cycle
  Lost,          ///< no packet for longer than the loss timeout; commands hold
  Fault          ///< unrecoverable (e.g. the port could not be opened); see status().message
};

struct RobotState {
  double stamp_s = 0.0;   ///< link clock, seconds since connect()
  JointVector position;   ///< measured joints, rad
  JointVector velocity;   ///< measured joint speeds, rad/s
  JointVector commanded;  ///< the setpoint last sent, rad
  bool valid = false;     ///< false until the first state arrives
};

struct LinkStatus {
  LinkState state = LinkState::Disconnected;
  bool moving = false;  ///< the generator has not settled on its target
  std::string message;  ///< human-readable detail for Fault and Lost (set at transitions)
};

struct LinkStatistics {
  std::uint64_t cycles = 0;            ///< state packets handled / simulator steps
  std::uint64_t late_answers = 0;      ///< our answers that missed the cycle
  std::uint64_t bad_packets = 0;       ///< malformed input, answered safely
  std::uint64_t rejected_targets = 0;  ///< NaN or out-of-limit targets refused
  std::uint64_t link_losses = 0;       ///< transitions into LinkState::Lost
  std::uint64_t controller_delay = 0;  ///< the controller's own late-packet counter (RSI Delay)
  double latency_p50_us = 0, latency_p99_us = 0, latency_p999_us = 0, latency_max_us = 0;
  double peak_velocity_rad_s = 0;       ///< largest |q̇| of any joint's setpoint since connect()
  double peak_acceleration_rad_s2 = 0;  ///< largest |q̈| of any joint's setpoint since connect()
  double peak_tcp_speed_mps = 0;        ///< largest TCP speed of the setpoint motion
  /// Per joint, in chain order: the largest |q̇| (rad/s) and |q̈| (rad/s²) of its setpoint
  /// since connect(); empty before the first cycle. Compare each with that joint's own limit.
  JointVector peak_joint_velocity_rad_s, peak_joint_acceleration_rad_s2;
};

class RobotLink {
 public:
  virtual ~RobotLink() = default;

  /// Starts the link, or says why it cannot (e.g. the port is taken).
  virtual Result<void> connect() = 0;
  /// Stops the link; the robot is left holding its last setpoint.
  virtual void disconnect() = 0;

  /// Sets the joint target the generator tracks from the next cycle on. Returns false (and
  /// counts it) when the target is rejected: wrong size, NaN, or outside the joint limits.
  virtual bool setTarget(const JointVector& target) = 0;
  /// Brings the robot to the shortest jerk-limited stop and holds there until the next target.
  virtual void requestStop() = 0;
  /// Operator speed override: scales the generator's velocity limits, (0, 1].
  virtual void setVelocityScale(double scale) = 0;
  /// TCP speed cap in m/s (≤ 0: off); 0.25 m/s (ISO 10218 reduced speed) by default.
  virtual void setTcpSpeedCap(double cap_mps) = 0;

  /// Setpoint-stream mode (setpoint_source.hpp): from the next cycle on, the link commands the
  /// setpoints `source` supplies, exactly, with the generator as the safety filter only; targets
  /// posted meanwhile are overridden, a requestStop() ends the stream. Returns false when the
  /// link does not stream. The source must stay alive until detachSource() has returned.
  virtual bool attachSource(SetpointSource& source) {
    (void)source;
    return false;
  }
  /// Back to targets; returns once the cycle no longer uses the source (the robot holds the
  /// last setpoint; call requestStop() as well to brake a moving robot).
  virtual void detachSource() {}

  /// The latest measured state; returns false before the first state.
  virtual bool latestState(RobotState& out) const = 0;
  virtual LinkStatus status() const = 0;
  virtual LinkStatistics statistics() const = 0;
  /// True for a simulated robot: no real arm moves, so headset input needs no registration.
  virtual bool simulated() const { return false; }
};

}  // namespace hg
