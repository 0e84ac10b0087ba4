#pragma once
/// The cyclic core every robot link is built on. It implements the whole RobotLink interface:
/// the command mailbox, the setpoint-stream slot and the generator (MotionCycle), the published
/// state, status and statistics, and the cycle thread. A concrete link supplies only what is its
/// own, as a ros2_control hardware interface does (on_activate/read/write):
/// - open(): start the transport (bind a port, join a ROS graph, put a simulated arm at rest)
///   and publish the first LinkState;
/// - close(): stop it, after the cycle thread has ended;
/// - exchange(): one cycle: wait for it (the link's clock: a timer, the controller's packet),
///   read the measured joints, advance motion() one step (or hold), write the command, publish
///   the measured state.
/// docs/add-a-robot-link.md walks through a whole link.
///
/// Threading (on top of robot_link.hpp): open() and close() run on the control thread;
/// exchange() on the link's own thread, named by the constructor, or, for a link constructed
/// without a thread name, on the thread that calls cycleOnce(). exchange() must not block for
/// long (the thread checks for disconnect() between exchanges), must not allocate on a hard
/// real-time link, and reaches the shared state only through the protected helpers below, which
/// take nothing but try-locks and atomics (publish() with may_wait: a short lock).
/// A derived link's destructor calls disconnect() (the cycle calls its exchange()).
/// The cycle thread asks for SCHED_FIFO at kCycleThreadPriority (realtime.hpp) before its first
/// exchange; connect() returns once it has, and realtime() says what it got.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <future>
#include <mutex>
#include <string>
#include <thread>

#include "core/kinematics/kinematic_model.hpp"
#include "core/link/latency_histogram.hpp"
#include "core/link/motion_cycle.hpp"
#include "core/link/realtime.hpp"
#include "core/link/robot_link.hpp"
#include "core/link/target_latency_probe.hpp"

namespace hg {

/// What one exchange() did, for the statistics.
struct CycleOutcome {
  using Clock = std::chrono::steady_clock;
  bool counted = false;      ///< a cycle happened (a packet handled, a command written)
  bool timed = false;        ///< record the latency from `began` to the end of the exchange
  Clock::time_point began;   ///< the cycle's deadline, or when its packet arrived
  std::uint64_t missed = 0;  ///< cycles given up before this one (counted late)
};

class CyclicLink : public RobotLink {
 public:
  ~CyclicLink() override;

  Result<void> connect() final;
  void disconnect() final;
  bool setTarget(const JointVector& target) final;
  void requestStop() final;
  void setVelocityScale(double scale) final;
  void setTcpSpeedCap(double cap_mps) final;
  bool attachSource(SetpointSource& source) final;
  void detachSource() final;
  bool latestState(RobotState& out) const final;
  LinkStatus status() const final;
  LinkStatistics statistics() const final;

  /// The end-to-end latency probe (target_latency_probe.hpp): an instrument, not link state, so
  /// a driver that holds the link read-only can stamp and read it.
  TargetLatencyProbe& latencyProbe() const { return m_probe; }
  /// The generator's cycle, s.
  double cycleSeconds() const { return m_cycle_s; }
  /// Control thread: the cycle thread's real-time request at the last connect() (NotAsked for a
  /// link without a thread).
  RealtimeOutcome realtime() const { return m_realtime; }
  /// The cycle thread's name (e.g. "hg-rsi"); nullptr for a link without a thread.
  const char* threadName() const { return m_thread_name; }

 protected:
  /// `thread_name` (≤ 15 characters, e.g. "hg-sim"): the cycle's own thread; nullptr: no thread,
  /// the owner calls cycleOnce(). The model must outlive the link; `motion` must be valid.
  CyclicLink(const KinematicModel& model, const MotionSettings& motion, const char* thread_name);

  /// Control thread: starts the transport and publishes the first state (publishState());
  /// the Error when it cannot (the core then publishes Fault with its text).
  virtual Result<void> open() = 0;
  /// Control thread, after the last exchange(): stops the transport.
  virtual void close() = 0;
  /// Cycle thread: one cycle (see the top of this file).
  virtual CycleOutcome exchange() = 0;

  /// One exchange() and its statistics, on the caller's thread (a link without a thread).
  CycleOutcome cycleOnce();

  MotionCycle& motion() { return m_motion; }
  const MotionCycle& motion() const { return m_motion; }
  /// The link's state and its message (a string that outlives the state, e.g. a literal).
  void publishState(LinkState state, const char* message);
  LinkState linkState() const { return m_state.load(std::memory_order_relaxed); }
  const char* stateMessage() const { return m_message.load(std::memory_order_relaxed); }
  /// The measured state for latestState(): try-locked (a reader holding it: next cycle), or
  /// locked when `may_wait`.
  void publish(const RobotState& state, bool may_wait = false);
  void countBadPacket() { m_bad_packets.fetch_add(1, std::memory_order_relaxed); }
  void countLinkLoss() { m_link_losses.fetch_add(1, std::memory_order_relaxed); }
  /// The controller's own late-packet counter (RSI's Delay).
  void reportControllerDelay(std::uint64_t delay) {
    m_controller_delay.store(delay, std::memory_order_relaxed);
  }

 private:
  void run(const char* thread_name, std::promise<RealtimeOutcome>& started);

  MotionCycle m_motion;
  const double m_cycle_s;
  const char* const m_thread_name;
  bool m_open = false;         ///< control thread: open() succeeded, close() not yet run
  std::string m_open_error;    ///< control thread: the message behind a Fault
  RealtimeOutcome m_realtime;  ///< control thread: the cycle thread's scheduling

  mutable std::mutex m_state_mutex;
  RobotState m_published;  ///< guarded by m_state_mutex

  std::atomic<LinkState> m_state{LinkState::Disconnected};
  std::atomic<const char*> m_message{""};
  std::atomic<std::uint64_t> m_cycles{0}, m_late{0}, m_bad_packets{0}, m_rejected{0},
      m_link_losses{0}, m_controller_delay{0};
  LatencyHistogram m_latency;
  mutable TargetLatencyProbe m_probe;

  std::atomic<bool> m_running{false};
  std::thread m_thread;
};

}  // namespace hg
