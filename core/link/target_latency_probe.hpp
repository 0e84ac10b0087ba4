#pragma once
/// The end-to-end latency of a target, from the arrival of what it answers (a hand message at
/// the headset hub) to the first command the link sent that it changed (for RSI: the first `<AK>`
/// answer whose correction moved because of it). serve --latency-probe reports it.
///
/// How: the poster stamps the arrival just before it posts the target (stampNext(), then
/// RobotLink::setTarget()); the stamp rides with the target through the command mailbox; the
/// cyclic core watches the generator's command once the target is delivered and, after the first
/// exchange whose command differs from the one before, records now − arrival. A newer target
/// replaces one still waiting (its command never went out on its own); a target that changes
/// nothing (the robot stands there) records nothing. While the robot is already moving, the
/// first command after the delivery counts: the generator replans from it at once.
///
/// Threading: stampNext() from the posting thread (a probe: another thread's target posted in
/// between would take the stamp); delivered() and sent() on the cycle thread; the histogram's
/// readers from any thread (latency_histogram.hpp).

#include <atomic>

#include "core/link/latency_histogram.hpp"
#include "core/motion/joint_vector.hpp"

namespace hg {

class TargetLatencyProbe {
 public:
  /// Steady clock, s (the clock of the stamps).
  static double nowSeconds();

  /// The next target posted answers something that arrived at `arrival_s` (steady clock, s).
  void stampNext(double arrival_s) { m_next_s.store(arrival_s, std::memory_order_relaxed); }
  /// The stamp for the target being posted now (0: none), taken once.
  double take() { return m_next_s.exchange(0.0, std::memory_order_relaxed); }

  /// Cycle thread: a target was delivered to the generator, stamped with `arrival_s` (0: none).
  /// It replaces a stamped target still waiting: that one's command never went out.
  void delivered(double arrival_s) { m_waiting_s = arrival_s; }
  /// Cycle thread, after the command went out: records the latency when it changed.
  void sent(const JointVector& command);

  /// Arrival → first changed command, µs.
  const LatencyHistogram& latency() const { return m_latency; }
  void reset();

 private:
  std::atomic<double> m_next_s{0.0};
  double m_waiting_s = 0.0;    ///< cycle thread: the delivered target's arrival, not yet sent
  JointVector m_last_command;  ///< cycle thread
  LatencyHistogram m_latency;
};

}  // namespace hg
