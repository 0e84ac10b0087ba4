#include "core/link/cyclic_link.hpp"

#include <pthread.h>

#include "core/motion/online_trajectory_generator.hpp"

namespace hg {

CyclicLink::CyclicLink(const KinematicModel& model, const MotionSettings& motion,
                       const char* thread_name)
    : m_motion(model, motion), m_cycle_s(motion.cycle_s), m_thread_name(thread_name) {}

CyclicLink::~CyclicLink() { disconnect(); }

Result<void> CyclicLink::connect() {
  if (m_open) return ok();
  m_motion.mailbox().discardPending();
  // Rejected targets count over the link's life (a refusal before connect() stays counted).
  for (auto* counter : {&m_cycles, &m_late, &m_bad_packets, &m_link_losses, &m_controller_delay})
    counter->store(0);
  m_motion.resetPeaks();
  m_motion.setMoving(false);
  m_latency.reset();
  m_probe.reset();
  {
    const std::lock_guard lock(m_state_mutex);
    m_published = RobotState{};
  }
  if (Result<void> opened = open(); !opened) {
    m_open_error = opened.error().text();
    publishState(LinkState::Fault, m_open_error.c_str());
    return opened;
  }
  m_open = true;
  m_realtime = RealtimeOutcome{};
  if (m_thread_name != nullptr) {
    m_running.store(true, std::memory_order_release);
    std::promise<RealtimeOutcome> started;
    std::future<RealtimeOutcome> outcome = started.get_future();
    // The thread owns the promise: it outlives set_value() there.
    m_thread = std::thread(
        [this, started = std::move(started)]() mutable { run(m_thread_name, started); });
    m_realtime = outcome.get();
  }
  return ok();
}

void CyclicLink::disconnect() {
  m_motion.source().detach();
  m_running.store(false, std::memory_order_release);
  if (m_thread.joinable()) m_thread.join();
  if (m_open) close();
  m_open = false;
  m_motion.setMoving(false);
  if (linkState() != LinkState::Fault) publishState(LinkState::Disconnected, "");
}

void CyclicLink::run(const char* thread_name, std::promise<RealtimeOutcome>& started) {
  pthread_setname_np(pthread_self(), thread_name);
  started.set_value(requestRealtimeThread(kCycleThreadPriority));
  while (m_running.load(std::memory_order_acquire)) cycleOnce();
}

CycleOutcome CyclicLink::cycleOnce() {
  const CycleOutcome outcome = exchange();
  constexpr auto relaxed = std::memory_order_relaxed;
  if (outcome.missed > 0) m_late.fetch_add(outcome.missed, relaxed);
  if (outcome.counted) {
    m_cycles.fetch_add(1, relaxed);
    if (const std::optional<double> arrival_s = m_motion.takeDeliveredArrival())
      m_probe.delivered(*arrival_s);
    m_probe.sent(m_motion.controller().position());
  }
  if (outcome.timed) {
    const auto took = CycleOutcome::Clock::now() - outcome.began;
    const double took_us = std::chrono::duration<double, std::micro>(took).count();
    m_latency.record(took_us);
    if (took_us > m_cycle_s * 1e6) m_late.fetch_add(1, relaxed);
  }
  return outcome;
}

bool CyclicLink::setTarget(const JointVector& target) {
  const double arrival_s = m_probe.take();  // a refused target uses up its stamp too
  if (!isValidTarget(m_motion.limits(), target)) {
    m_rejected.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  m_motion.mailbox().postTarget(target, arrival_s);
  return true;
}

void CyclicLink::requestStop() { m_motion.mailbox().postStop(); }

void CyclicLink::setVelocityScale(double scale) { m_motion.mailbox().postVelocityScale(scale); }

void CyclicLink::setTcpSpeedCap(double cap_mps) { m_motion.mailbox().postTcpSpeedCap(cap_mps); }

bool CyclicLink::attachSource(SetpointSource& source) {
  if (linkState() != LinkState::Connected) return false;
  m_motion.source().attach(source);
  return true;
}

void CyclicLink::detachSource() { m_motion.source().detach(); }

void CyclicLink::publishState(LinkState state, const char* message) {
  m_message.store(message, std::memory_order_relaxed);
  m_state.store(state, std::memory_order_release);
}

void CyclicLink::publish(const RobotState& state, bool may_wait) {
  std::unique_lock lock(m_state_mutex, std::defer_lock);
  if (may_wait)
    lock.lock();
  else if (!lock.try_lock())
    return;
  m_published = state;
}

bool CyclicLink::latestState(RobotState& out) const {
  const std::lock_guard lock(m_state_mutex);
  if (!m_published.valid) return false;
  out = m_published;
  return true;
}

LinkStatus CyclicLink::status() const {
  LinkStatus status;
  status.state = m_state.load(std::memory_order_acquire);
  status.moving = m_motion.moving();
  status.message = m_message.load(std::memory_order_relaxed);
  return status;
}

LinkStatistics CyclicLink::statistics() const {
  constexpr auto relaxed = std::memory_order_relaxed;
  LinkStatistics stats;
  stats.cycles = m_cycles.load(relaxed);
  stats.late_answers = m_late.load(relaxed);
  stats.bad_packets = m_bad_packets.load(relaxed);
  stats.rejected_targets = m_rejected.load(relaxed);
  stats.link_losses = m_link_losses.load(relaxed);
  stats.controller_delay = m_controller_delay.load(relaxed);
  m_motion.peaks().fill(stats);
  stats.latency_p50_us = m_latency.percentile(0.5);
  stats.latency_p99_us = m_latency.percentile(0.99);
  stats.latency_p999_us = m_latency.percentile(0.999);
  stats.latency_max_us = m_latency.max();
  return stats;
}

}  // namespace hg
