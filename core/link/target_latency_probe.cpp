#include "core/link/target_latency_probe.hpp"

#include <chrono>

namespace hg {

double TargetLatencyProbe::nowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void TargetLatencyProbe::sent(const JointVector& command) {
  const bool changed = m_last_command.size() != command.size() || m_last_command != command;
  m_last_command = command;
  if (m_waiting_s <= 0.0 || !changed) return;
  m_latency.record(1e6 * (nowSeconds() - m_waiting_s));
  m_waiting_s = 0.0;
}

void TargetLatencyProbe::reset() {
  m_next_s.store(0.0, std::memory_order_relaxed);
  m_waiting_s = 0.0;
  m_last_command.resize(0);
  m_latency.reset();
}

}  // namespace hg
