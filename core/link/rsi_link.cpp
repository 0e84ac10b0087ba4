#include "core/link/rsi_link.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <mutex>
#include <sstream>

#include "core/common/error.hpp"
#include "core/link/rsi_session.hpp"
#include "core/link/udp_socket.hpp"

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

const RsiLinkSettings& checkedRsiLinkSettings(const RsiLinkSettings& settings,
                                              const KinematicModel& model) {
  if (const Result<void> problem = validateRsiLinkSettings(settings, model); !problem)
    throw LoadError("", 0, "RSI link settings", problem.error().text());
  return settings;
}

Result<void> validateRsiLinkSettings(const RsiLinkSettings& settings, const KinematicModel& model) {
  if (model.dof() != rsi::kAxisCount)
    return invalid("robot", "robot '", model.robot_name, "' has ", model.dof(),
                   " joints; RSI drives exactly A1..A6");
  if (!rsi::isValidSenType(settings.sen_type))
    return invalid("sen_type", "sen_type = '", settings.sen_type,
                   "' must be 1-32 letters, digits or '_'");
  if (settings.port < 0 || settings.port > 65535)
    return invalidField("port", settings.port, " must be in 0..65535");
  if (!(settings.loss_timeout_s > 0.0 && std::isfinite(settings.loss_timeout_s)))
    return invalidField("loss_timeout_s", settings.loss_timeout_s, " must be positive");
  if (const Result<void> motion = validateMotionSettings(settings.motion); !motion)
    return invalid("motion", motion.error().text());
  for (int i = 0; i < rsi::kAxisCount; ++i) {
    const std::string axis = "[A" + std::to_string(i + 1) + "]";
    const double sign = settings.mapping.sign[i], offset = settings.mapping.offset_deg[i],
                 bound = settings.max_correction_deg[i];
    if (sign != 1.0 && sign != -1.0)
      return invalidField("mapping.sign" + axis, sign, " must be +1 or -1");
    if (!std::isfinite(offset) || std::abs(offset) > 360.0)
      return invalidField("mapping.offset_deg" + axis, offset, " must be within ±360");
    if (!(bound > 0.0 && bound <= 360.0))
      return invalidField("max_correction_deg" + axis, bound, " must be in (0, 360]");
  }
  return ok();
}

/// The socket, the answer path and the RSI-specific counters.
struct RsiLink::Transport {
  Transport(const KinematicModel& model, const RsiLinkSettings& link_settings, MotionCycle& motion)
      : settings(link_settings), session(model, link_settings, motion) {}

  const RsiLinkSettings settings;
  RsiSession session;  // cycle thread only (while running)
  UdpSocket socket;
  std::string waiting_message;  // written by open() before the thread runs
  std::array<char, rsi::kMaxDatagramBytes + 1> received{};  // cycle thread only
  std::array<char, rsi::kMaxAnswerBytes> answer{};          // cycle thread only
  Clock::time_point connected_at, last_packet;              // cycle thread after open()
  bool receiving = false;  // packets have arrived since connect() or the last loss

  std::atomic<std::uint64_t> clamped_corrections{0}, clamped_targets{0}, duplicates{0}, sessions{0},
      rejected_starts{0};
  mutable std::mutex start_mutex;
  rsi::Axes start_pose{};       // guarded by start_mutex
  bool has_start_pose = false;  // guarded by start_mutex
  std::atomic<int> port{0};
};

RsiLink::RsiLink(const KinematicModel& model, const RsiLinkSettings& settings)
    : CyclicLink(model, checkedRsiLinkSettings(settings, model).motion, "hg-rsi"),
      m_transport(std::make_unique<Transport>(model, settings, motion())) {}

RsiLink::~RsiLink() { disconnect(); }

Result<void> RsiLink::open() {
  Transport& t = *m_transport;
  if (Result<void> bound = t.socket.bind(t.settings.bind_address, t.settings.port,
                                         /*kernel_timestamps=*/true);
      !bound)
    return bound;
  t.port = t.socket.localPort();
  t.waiting_message = "waiting for the controller on UDP " + t.settings.bind_address + ":" +
                      std::to_string(t.port.load());
  t.session.rearm();
  for (auto* counter :
       {&t.clamped_corrections, &t.clamped_targets, &t.duplicates, &t.sessions, &t.rejected_starts})
    counter->store(0);
  {
    const std::lock_guard lock(t.start_mutex);
    t.has_start_pose = false;
  }
  t.connected_at = t.last_packet = Clock::now();
  t.receiving = false;
  publishState(LinkState::Waiting, t.waiting_message.c_str());
  return ok();
}

void RsiLink::close() {
  m_transport->socket.close();
  m_transport->port = 0;
}

CycleOutcome RsiLink::exchange() {
  Transport& t = *m_transport;
  constexpr auto relaxed = std::memory_order_relaxed;
  CycleOutcome outcome;
  const double poll_s = std::min(0.01, t.settings.loss_timeout_s / 4.0);
  const UdpReceive in = t.socket.receive(t.received, poll_s);
  const Clock::time_point now = Clock::now();
  if (in.status != UdpStatus::Ok) {
    const double silent_s = std::chrono::duration<double>(now - t.last_packet).count();
    if (t.receiving && silent_s > t.settings.loss_timeout_s) {
      t.receiving = false;
      t.session.rearm();
      motion().setMoving(false);
      countLinkLoss();
      publishState(LinkState::Lost, kLostMessage);
    }
    return outcome;
  }
  t.last_packet = now;
  t.receiving = true;
  // The controller's cycle is the clock: this packet's arrival starts the cycle; the latency
  // runs from the kernel's arrival stamp when there is one (it includes our wake-up).
  outcome.counted = outcome.timed = true;
  outcome.began = now;
  if (in.kernel_stamp_ns > 0) {
    const double waited_ns = static_cast<double>(realtimeNs() - in.kernel_stamp_ns);
    if (waited_ns >= 0 && waited_ns < 1e10)  // else the realtime clock stepped
      outcome.began -= std::chrono::duration_cast<Clock::duration>(
          std::chrono::duration<double, std::nano>(waited_ns));
  }
  const double stamp_s = std::chrono::duration<double>(now - t.connected_at).count();
  const std::string_view datagram(t.received.data(), in.size);
  const RsiCycle cycle = t.session.handle(datagram, stamp_s, t.answer);
  if (cycle.answer_size > 0)
    t.socket.sendTo(std::span<const char>(t.answer.data(), cycle.answer_size), in.from);

  if (cycle.status != rsi::ParseStatus::Ok) countBadPacket();
  if (cycle.has_delay) reportControllerDelay(cycle.delay);
  if (cycle.duplicate) t.duplicates.fetch_add(1, relaxed);
  if (cycle.clamped_correction) t.clamped_corrections.fetch_add(1, relaxed);
  if (cycle.clamped_target) t.clamped_targets.fetch_add(1, relaxed);
  if (cycle.start_rejected) {
    t.rejected_starts.fetch_add(1, relaxed);
    if (linkState() != LinkState::Waiting || stateMessage() != kRejectedStartMessage)
      publishState(LinkState::Waiting, kRejectedStartMessage);
  }
  if (cycle.started) {
    t.sessions.fetch_add(1, relaxed);
    const std::unique_lock lock(t.start_mutex);  // waits, but only once per session
    t.start_pose = t.session.startPose();
    t.has_start_pose = true;
  }
  if (cycle.state) publish(t.session.state());
  if (cycle.started)
    publishState(LinkState::Connected, "");
  else if (linkState() == LinkState::Lost)
    publishState(LinkState::Waiting, t.waiting_message.c_str());  // packets again, no axes yet
  return outcome;
}

RsiStatistics RsiLink::rsiStatistics() const {
  const Transport& t = *m_transport;
  constexpr auto relaxed = std::memory_order_relaxed;
  RsiStatistics stats;
  stats.link = statistics();
  stats.clamped_corrections = t.clamped_corrections.load(relaxed);
  stats.clamped_targets = t.clamped_targets.load(relaxed);
  stats.duplicate_packets = t.duplicates.load(relaxed);
  stats.sessions = t.sessions.load(relaxed);
  stats.rejected_start_poses = t.rejected_starts.load(relaxed);
  return stats;
}

int RsiLink::port() const { return m_transport->port.load(); }

bool RsiLink::startPose(rsi::Axes& out_deg) const {
  const std::lock_guard lock(m_transport->start_mutex);
  if (!m_transport->has_start_pose) return false;
  out_deg = m_transport->start_pose;
  return true;
}

}  // namespace hg
