#include "core/link/simulated_link.hpp"

#include "core/link/motion_peaks.hpp"

#include <pthread.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>

#include "core/common/error.hpp"
#include "core/link/command_mailbox.hpp"
#include "core/link/latency_histogram.hpp"
#include "core/link/second_order_response.hpp"
#include "core/link/setpoint_source.hpp"
#include "core/motion/online_trajectory_generator.hpp"

namespace hg {
namespace {

using Clock = std::chrono::steady_clock;

/// Cycles a real-time simulator may fall behind before it gives up catching up and resyncs.
constexpr int kMaxCatchUpCycles = 25;

JointVector initialJoints(const KinematicModel& model, const JointVector& requested) {
  if (requested.size() == 0) return model.clampToLimits(Eigen::VectorXd::Zero(model.dof()));
  if (requested.size() != model.dof())
    throw LoadError("", 0, "simulated link",
                    "initial_joints has " + std::to_string(requested.size()) +
                        " values, the robot has " + std::to_string(model.dof()) + " joints");
  if (!model.withinLimits(Eigen::VectorXd(requested)))
    throw LoadError("", 0, "simulated link", "initial_joints lie outside the joint limits");
  return requested;
}

}  // namespace

struct SimulatedLink::Impl {
  Impl(const KinematicModel& kinematic_model, const SimulatedLinkSettings& link_settings)
      : model(kinematic_model),
        settings(link_settings),
        limits(MotionLimits::fromModel(kinematic_model, link_settings.motion)),
        controller(kinematic_model, limits, link_settings.motion),
        response(link_settings.natural_frequency_hz, link_settings.damping_ratio,
                 link_settings.motion.cycle_s),
        mailbox(link_settings.motion.tcp_speed_cap_mps),
        position(initialJoints(kinematic_model, link_settings.initial_joints)),
        period(std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(link_settings.motion.cycle_s))) {
    controller.reset(position);
    response.reset(position);
  }

  /// One cycle: commands in, one generator step, the joints' response, the state out.
  MotionStatus cycle(bool may_wait) {
    mailbox.deliver(controller, limits.lower, limits.upper);
    if (source.cycle(controller, settings.motion.cycle_s, mailbox.deliveredStop(), {}, {}))
      last_status = controller.status();
    else
      last_status = controller.step();
    peaks.record(controller);
    response.step(controller.position());
    response.clamp(limits.lower, limits.upper);
    ++steps;
    position = response.position();
    moving.store(last_status == MotionStatus::Moving || last_status == MotionStatus::Stopping,
                 std::memory_order_relaxed);
    cycles.fetch_add(1, std::memory_order_relaxed);
    std::unique_lock lock(state_mutex, std::defer_lock);
    if (may_wait)
      lock.lock();
    else if (!lock.try_lock())
      return last_status;  // a reader holds the state: publish next cycle
    state.stamp_s = static_cast<double>(steps) * settings.motion.cycle_s;
    state.position = response.position();
    state.velocity = response.velocity();
    state.commanded = controller.position();
    state.valid = true;
    return last_status;
  }

  void run() {
    pthread_setname_np(pthread_self(), "hg-sim");
    const Clock::time_point start = Clock::now();
    std::uint64_t deadline_index = 0;
    while (running.load(std::memory_order_acquire)) {
      ++deadline_index;
      Clock::time_point deadline = start + period * static_cast<Clock::rep>(deadline_index);
      std::this_thread::sleep_until(deadline);
      const Clock::time_point woke = Clock::now();
      if (woke - deadline > period * kMaxCatchUpCycles) {
        // Suspended (debugger, overload): count the missed cycles, restart the schedule.
        const auto missed = static_cast<std::uint64_t>((woke - deadline) / period);
        late.fetch_add(missed, std::memory_order_relaxed);
        deadline_index += missed;
        deadline = start + period * static_cast<Clock::rep>(deadline_index);
      }
      cycle(/*may_wait=*/false);
      const auto done = Clock::now() - deadline;
      latency.record(std::chrono::duration<double, std::micro>(done).count());
      if (done > period) late.fetch_add(1, std::memory_order_relaxed);
    }
  }

  const KinematicModel& model;
  const SimulatedLinkSettings settings;
  const MotionLimits limits;
  MotionController controller;   // cycle thread (or the stepping thread) only
  SecondOrderResponse response;  // cycle thread only
  CommandMailbox mailbox;
  SourceSlot source;
  JointVector position;  // cycle thread; control thread while no cycle runs
  const Clock::duration period;
  std::uint64_t steps = 0;
  MotionStatus last_status = MotionStatus::Reached;

  mutable std::mutex state_mutex;
  RobotState state;  // guarded by state_mutex

  std::atomic<LinkState> link_state{LinkState::Disconnected};
  std::atomic<bool> moving{false};
  std::atomic<std::uint64_t> cycles{0}, late{0}, rejected{0};
  MotionPeaks peaks;
  LatencyHistogram latency;

  std::atomic<bool> running{false};
  std::thread thread;
};

SimulatedLink::SimulatedLink(const KinematicModel& model, const SimulatedLinkSettings& settings)
    : m_impl(std::make_unique<Impl>(model, settings)) {}

SimulatedLink::~SimulatedLink() { disconnect(); }

bool SimulatedLink::connect(std::string& /*error*/) {
  Impl& impl = *m_impl;
  if (impl.link_state.load() == LinkState::Connected) return true;
  // The arm is at rest where the last session left it; pending commands are forgotten.
  impl.controller.reset(impl.position);
  impl.response.reset(impl.position);
  impl.mailbox.discardPending();
  impl.steps = 0;
  impl.last_status = MotionStatus::Reached;
  impl.cycles = 0;
  impl.peaks.reset();
  impl.late = 0;
  impl.latency.reset();
  {
    const std::lock_guard lock(impl.state_mutex);
    impl.state.stamp_s = 0.0;
    impl.state.position = impl.position;
    impl.state.velocity.setZero(impl.position.size());
    impl.state.commanded = impl.position;
    impl.state.valid = true;
  }
  impl.moving = false;
  impl.link_state = LinkState::Connected;
  if (impl.settings.real_time) {
    impl.running.store(true, std::memory_order_release);
    impl.thread = std::thread([&impl] { impl.run(); });
  }
  return true;
}

void SimulatedLink::disconnect() {
  Impl& impl = *m_impl;
  impl.source.detach();
  impl.running.store(false, std::memory_order_release);
  if (impl.thread.joinable()) impl.thread.join();
  impl.link_state = LinkState::Disconnected;
  impl.moving = false;
}

bool SimulatedLink::setTarget(const JointVector& target) {
  if (!isValidTarget(m_impl->limits, target)) {
    m_impl->rejected.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  m_impl->mailbox.postTarget(target);
  return true;
}

bool SimulatedLink::attachSource(SetpointSource& source) {
  if (m_impl->link_state.load() != LinkState::Connected) return false;
  m_impl->source.attach(source);
  return true;
}

void SimulatedLink::detachSource() { m_impl->source.detach(); }

void SimulatedLink::requestStop() { m_impl->mailbox.postStop(); }

void SimulatedLink::setVelocityScale(double scale) { m_impl->mailbox.postVelocityScale(scale); }

void SimulatedLink::setTcpSpeedCap(double cap_mps) { m_impl->mailbox.postTcpSpeedCap(cap_mps); }

bool SimulatedLink::latestState(RobotState& out) const {
  const std::lock_guard lock(m_impl->state_mutex);
  if (!m_impl->state.valid) return false;
  out = m_impl->state;
  return true;
}

LinkStatus SimulatedLink::status() const {
  LinkStatus status;
  status.state = m_impl->link_state.load();
  status.moving = m_impl->moving.load(std::memory_order_relaxed);
  return status;
}

LinkStatistics SimulatedLink::statistics() const {
  const Impl& impl = *m_impl;
  LinkStatistics stats;
  stats.cycles = impl.cycles.load(std::memory_order_relaxed);
  stats.late_answers = impl.late.load(std::memory_order_relaxed);
  stats.rejected_targets = impl.rejected.load(std::memory_order_relaxed);
  impl.peaks.fill(stats);
  stats.latency_p50_us = impl.latency.percentile(0.5);
  stats.latency_p99_us = impl.latency.percentile(0.99);
  stats.latency_p999_us = impl.latency.percentile(0.999);
  stats.latency_max_us = impl.latency.max();
  return stats;
}

MotionStatus SimulatedLink::step() {
  Impl& impl = *m_impl;
  if (impl.settings.real_time || impl.link_state.load() != LinkState::Connected)
    return impl.last_status;
  return impl.cycle(/*may_wait=*/true);
}

}  // namespace hg
