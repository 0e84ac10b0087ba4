#include "core/link/rsi_link.hpp"

#include "core/link/motion_peaks.hpp"

#include <pthread.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <mutex>
#include <sstream>
#include <thread>

#include "core/common/error.hpp"
#include "core/link/command_mailbox.hpp"
#include "core/link/latency_histogram.hpp"
#include "core/link/rsi_session.hpp"
#include "core/link/setpoint_source.hpp"
#include "core/link/udp_socket.hpp"
#include "core/motion/online_trajectory_generator.hpp"

namespace hg {
namespace {

using Clock = std::chrono::steady_clock;

std::int64_t realtimeNs() {
  timespec now{};
  clock_gettime(CLOCK_REALTIME, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
}

constexpr const char* kLostMessage = "no packet from the controller within the loss timeout";
constexpr const char* kRejectedStartMessage =
    "the controller's start pose lies outside the model's joint limits (check the axis mapping)";

}  // namespace

std::string validateRsiLinkSettings(const RsiLinkSettings& settings, const KinematicModel& model) {
  std::ostringstream text;
  if (model.dof() != rsi::kAxisCount) {
    text << "robot '" << model.robot_name << "' has " << model.dof()
         << " joints; RSI drives exactly A1..A6";
  } else if (!rsi::isValidSenType(settings.sen_type)) {
    text << "sen_type = '" << settings.sen_type << "' must be 1-32 letters, digits or '_'";
  } else if (settings.port < 0 || settings.port > 65535) {
    text << "port = " << settings.port << " must be in 0..65535";
  } else if (!(settings.loss_timeout_s > 0.0 && std::isfinite(settings.loss_timeout_s))) {
    text << "loss_timeout_s = " << settings.loss_timeout_s << " must be positive";
  } else if (const std::string motion = validateMotionSettings(settings.motion); !motion.empty()) {
    text << "motion: " << motion;
  } else {
    for (int i = 0; i < rsi::kAxisCount && text.tellp() == 0; ++i) {
      const double sign = settings.mapping.sign[i], offset = settings.mapping.offset_deg[i],
                   bound = settings.max_correction_deg[i];
      if (sign != 1.0 && sign != -1.0)
        text << "mapping.sign[A" << i + 1 << "] = " << sign << " must be +1 or -1";
      else if (!std::isfinite(offset) || std::abs(offset) > 360.0)
        text << "mapping.offset_deg[A" << i + 1 << "] = " << offset << " must be within ±360";
      else if (!(bound > 0.0 && bound <= 360.0))
        text << "max_correction_deg[A" << i + 1 << "] = " << bound << " must be in (0, 360]";
    }
  }
  return text.str();
}

struct RsiLink::Impl {
  Impl(const KinematicModel& model, const RsiLinkSettings& link_settings)
      : settings(link_settings),
        mailbox(link_settings.motion.tcp_speed_cap_mps),
        session(model, link_settings, &mailbox, &source) {}

  void publishState(LinkState state, const char* text) {
    message.store(text, std::memory_order_relaxed);
    link_state.store(state, std::memory_order_release);
  }

  void run() {
    pthread_setname_np(pthread_self(), "hg-rsi");
    std::array<char, rsi::kMaxDatagramBytes + 1> received{};
    std::array<char, rsi::kMaxAnswerBytes> answer{};
    const double poll_s = std::min(0.01, settings.loss_timeout_s / 4.0);
    const double cycle_us = settings.motion.cycle_s * 1e6;
    const Clock::time_point connected_at = Clock::now();
    Clock::time_point last_packet = connected_at;
    bool receiving = false;  // packets have arrived since connect() or the last loss
    while (running.load(std::memory_order_acquire)) {
      const UdpReceive in = socket.receive(received, poll_s);
      const Clock::time_point now = Clock::now();
      if (in.status != UdpStatus::Ok) {
        const double silent_s = std::chrono::duration<double>(now - last_packet).count();
        if (receiving && silent_s > settings.loss_timeout_s) {
          receiving = false;
          session.rearm();
          moving.store(false, std::memory_order_relaxed);
          link_losses.fetch_add(1, std::memory_order_relaxed);
          publishState(LinkState::Lost, kLostMessage);
        }
        continue;
      }
      last_packet = now;
      receiving = true;
      const double stamp_s = std::chrono::duration<double>(now - connected_at).count();
      const std::string_view datagram(received.data(), in.size);
      const RsiCycle cycle = session.handle(datagram, stamp_s, answer);
      if (cycle.answer_size > 0)
        socket.sendTo(std::span<const char>(answer.data(), cycle.answer_size), in.from);

      // Latency from the kernel's arrival stamp when there is one (it includes our wake-up).
      double latency_us = std::chrono::duration<double, std::micro>(Clock::now() - now).count();
      if (in.kernel_stamp_ns > 0) {
        const double kernel_us = static_cast<double>(realtimeNs() - in.kernel_stamp_ns) * 1e-3;
        if (kernel_us >= latency_us && kernel_us < 1e7) latency_us = kernel_us;  // clock steps
      }
      latency.record(latency_us);
      if (latency_us > cycle_us) late.fetch_add(1, std::memory_order_relaxed);

      cycles.fetch_add(1, std::memory_order_relaxed);
      if (cycle.state) peaks.record(session.controller());
      if (cycle.status != rsi::ParseStatus::Ok) bad_packets.fetch_add(1, std::memory_order_relaxed);
      if (cycle.has_delay) controller_delay.store(cycle.delay, std::memory_order_relaxed);
      if (cycle.duplicate) duplicates.fetch_add(1, std::memory_order_relaxed);
      if (cycle.clamped_correction) clamped_corrections.fetch_add(1, std::memory_order_relaxed);
      if (cycle.clamped_target) clamped_targets.fetch_add(1, std::memory_order_relaxed);
      if (cycle.start_rejected) {
        rejected_starts.fetch_add(1, std::memory_order_relaxed);
        if (link_state.load(std::memory_order_relaxed) != LinkState::Waiting ||
            message.load(std::memory_order_relaxed) != kRejectedStartMessage)
          publishState(LinkState::Waiting, kRejectedStartMessage);
      }
      if (cycle.started) {
        sessions.fetch_add(1, std::memory_order_relaxed);
        const std::unique_lock lock(state_mutex);  // waits, but only once per session
        start_pose = session.startPose();
        has_start_pose = true;
      }
      if (cycle.state) {
        moving.store(cycle.motion == MotionStatus::Moving || cycle.motion == MotionStatus::Stopping,
                     std::memory_order_relaxed);
        const std::unique_lock lock(state_mutex, std::try_to_lock);
        if (lock.owns_lock()) state = session.state();  // else: next cycle
      }
      if (cycle.started) {
        publishState(LinkState::Connected, "");
      } else if (link_state.load(std::memory_order_relaxed) == LinkState::Lost) {
        publishState(LinkState::Waiting, waiting_message.c_str());  // packets again, no axes yet
      }
    }
  }

  const RsiLinkSettings settings;
  CommandMailbox mailbox;
  SourceSlot source;   // before the session, which points at it
  RsiSession session;  // answer thread only (while running)
  UdpSocket socket;
  std::string waiting_message, fault_message;  // written by connect() before the thread runs

  std::atomic<LinkState> link_state{LinkState::Disconnected};
  std::atomic<const char*> message{""};
  std::atomic<bool> moving{false};
  MotionPeaks peaks;
  std::atomic<std::uint64_t> cycles{0}, late{0}, bad_packets{0}, rejected{0}, link_losses{0},
      controller_delay{0}, clamped_corrections{0}, clamped_targets{0}, duplicates{0}, sessions{0},
      rejected_starts{0};
  LatencyHistogram latency;

  mutable std::mutex state_mutex;
  RobotState state;             // guarded by state_mutex
  rsi::Axes start_pose{};       // guarded by state_mutex
  bool has_start_pose = false;  // guarded by state_mutex

  std::atomic<bool> running{false};
  std::thread thread;
  std::atomic<int> port{0};
};

RsiLink::RsiLink(const KinematicModel& model, const RsiLinkSettings& settings)
    : m_impl(std::make_unique<Impl>(model, settings)) {}

RsiLink::~RsiLink() { disconnect(); }

bool RsiLink::connect(std::string& error) {
  Impl& impl = *m_impl;
  if (impl.running.load()) return true;
  if (std::string problem = impl.socket.bind(impl.settings.bind_address, impl.settings.port,
                                             /*kernel_timestamps=*/true);
      !problem.empty()) {
    impl.fault_message = problem;
    impl.publishState(LinkState::Fault, impl.fault_message.c_str());
    error = problem;
    return false;
  }
  impl.port = impl.socket.localPort();
  impl.waiting_message = "waiting for the controller on UDP " + impl.settings.bind_address + ":" +
                         std::to_string(impl.port.load());
  impl.session.rearm();
  impl.mailbox.discardPending();
  for (auto* counter : {&impl.cycles, &impl.late, &impl.bad_packets, &impl.link_losses,
                        &impl.controller_delay, &impl.clamped_corrections, &impl.clamped_targets,
                        &impl.duplicates, &impl.sessions, &impl.rejected_starts})
    counter->store(0);
  impl.peaks.reset();
  impl.latency.reset();
  {
    const std::lock_guard lock(impl.state_mutex);
    impl.has_start_pose = false;
  }
  impl.moving = false;
  impl.publishState(LinkState::Waiting, impl.waiting_message.c_str());
  impl.running.store(true, std::memory_order_release);
  impl.thread = std::thread([&impl] { impl.run(); });
  return true;
}

void RsiLink::disconnect() {
  Impl& impl = *m_impl;
  impl.source.detach();
  impl.running.store(false, std::memory_order_release);
  if (impl.thread.joinable()) impl.thread.join();
  impl.socket.close();
  impl.port = 0;
  impl.moving = false;
  if (impl.link_state.load() != LinkState::Fault) impl.publishState(LinkState::Disconnected, "");
}

bool RsiLink::setTarget(const JointVector& target) {
  if (!isValidTarget(m_impl->session.limits(), target)) {
    m_impl->rejected.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  m_impl->mailbox.postTarget(target);
  return true;
}

bool RsiLink::attachSource(SetpointSource& source) {
  if (m_impl->link_state.load() != LinkState::Connected) return false;
  m_impl->source.attach(source);
  return true;
}

void RsiLink::detachSource() { m_impl->source.detach(); }

void RsiLink::requestStop() { m_impl->mailbox.postStop(); }

void RsiLink::setVelocityScale(double scale) { m_impl->mailbox.postVelocityScale(scale); }

void RsiLink::setTcpSpeedCap(double cap_mps) { m_impl->mailbox.postTcpSpeedCap(cap_mps); }

bool RsiLink::latestState(RobotState& out) const {
  const std::lock_guard lock(m_impl->state_mutex);
  if (!m_impl->state.valid) return false;
  out = m_impl->state;
  return true;
}

LinkStatus RsiLink::status() const {
  LinkStatus status;
  status.state = m_impl->link_state.load(std::memory_order_acquire);
  status.moving = m_impl->moving.load(std::memory_order_relaxed);
  status.message = m_impl->message.load(std::memory_order_relaxed);
  return status;
}

LinkStatistics RsiLink::statistics() const { return rsiStatistics().link; }

RsiStatistics RsiLink::rsiStatistics() const {
  const Impl& impl = *m_impl;
  constexpr auto relaxed = std::memory_order_relaxed;
  RsiStatistics stats;
  stats.link.cycles = impl.cycles.load(relaxed);
  stats.link.late_answers = impl.late.load(relaxed);
  stats.link.bad_packets = impl.bad_packets.load(relaxed);
  stats.link.rejected_targets = impl.rejected.load(relaxed);
  impl.peaks.fill(stats.link);
  stats.link.link_losses = impl.link_losses.load(relaxed);
  stats.link.controller_delay = impl.controller_delay.load(relaxed);
  stats.link.latency_p50_us = impl.latency.percentile(0.5);
  stats.link.latency_p99_us = impl.latency.percentile(0.99);
  stats.link.latency_p999_us = impl.latency.percentile(0.999);
  stats.link.latency_max_us = impl.latency.max();
  stats.clamped_corrections = impl.clamped_corrections.load(relaxed);
  stats.clamped_targets = impl.clamped_targets.load(relaxed);
  stats.duplicate_packets = impl.duplicates.load(relaxed);
  stats.sessions = impl.sessions.load(relaxed);
  stats.rejected_start_poses = impl.rejected_starts.load(relaxed);
  return stats;
}

int RsiLink::port() const { return m_impl->port.load(); }

bool RsiLink::startPose(rsi::Axes& out_deg) const {
  const std::lock_guard lock(m_impl->state_mutex);
  if (!m_impl->has_start_pose) return false;
  out_deg = m_impl->start_pose;
  return true;
}

}  // namespace hg
