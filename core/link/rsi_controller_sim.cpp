#include "core/link/rsi_controller_sim.hpp"
#include "core/link/rsi_protocol.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <sstream>
#include <thread>

#include "core/common/error.hpp"
#include "core/link/latency_histogram.hpp"
#include "core/link/udp_socket.hpp"
#include "core/motion/joint_vector.hpp"

namespace hg {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::uint64_t kFirstIpoc = 1'000'000;  // KUKA's IPOC counts milliseconds

bool probability(double p) { return p >= 0.0 && p <= 1.0; }

/// RIst/RSol: the tip pose (mm; KUKA A, B, C = rotations about Z, Y', X'' in deg).
rsi::Axes cartesian(const KinematicModel& model, KinematicData& data, const rsi::Axes& axes_deg) {
  JointVector q(rsi::kAxisCount);
  for (int i = 0; i < rsi::kAxisCount; ++i) q[i] = axes_deg[i] / rsi::kDegPerRad;
  forwardKinematics(model, data, q);
  const Eigen::Isometry3d& T = data.T_base_link[model.tip_frame];
  const Eigen::Matrix3d& R = T.linear();
  return {1000.0 * T.translation().x(),
          1000.0 * T.translation().y(),
          1000.0 * T.translation().z(),
          std::atan2(R(1, 0), R(0, 0)) * rsi::kDegPerRad,
          std::atan2(-R(2, 0), std::hypot(R(2, 1), R(2, 2))) * rsi::kDegPerRad,
          std::atan2(R(2, 1), R(2, 2)) * rsi::kDegPerRad};
}

/// The controller's state between cycles.
class Controller {
 public:
  Controller(const RsiControllerSimSettings& settings, const KinematicModel* model,
             UdpSocket& socket, RsiControllerSimResult& result)
      : m_settings(settings),
        m_model(model != nullptr && model->dof() == rsi::kAxisCount ? model : nullptr),
        m_socket(&socket),
        m_result(result),
        m_rng(settings.seed),
        m_round_trip(std::make_unique<LatencyHistogram>()) {
    if (m_model != nullptr) m_data = std::make_unique<KinematicData>(*m_model);
    // The start pose as the packets report it (1e-6 deg), so that start + AK is exact.
    for (int i = 0; i < rsi::kAxisCount; ++i)
      m_start[i] = m_setpoint[i] = m_actual[i] =
          std::round(settings.start_axes_rad[i] * rsi::kDegPerRad * 1e6) * 1e-6;
    m_result.start_axes_deg = m_start;
    m_result.trace_deg.reserve(settings.trace_capacity);
    for (const RsiPacketElement& e : settings.send_layout)
      if (settings.send_actual || e.name != "AIPos") m_layout.push_back(e);
  }

  void run(const std::atomic<bool>* stop) {
    const auto period = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(m_settings.cycle_s));
    const std::uint64_t cycle_ms = std::max<std::uint64_t>(
        1, static_cast<std::uint64_t>(std::lround(m_settings.cycle_s * 1e3)));
    const std::uint64_t total =
        m_settings.duration_s > 0.0
            ? static_cast<std::uint64_t>(std::llround(m_settings.duration_s / m_settings.cycle_s))
            : UINT64_MAX;
    const Clock::time_point t0 = Clock::now() + std::chrono::milliseconds(2);
    pump(t0, false);
    for (std::uint64_t k = 0; k < total; ++k) {
      if (stop != nullptr && stop->load(std::memory_order_relaxed)) break;
      // Short stalls of this thread are caught up (a real controller is never late). Longer
      // ones look like a silent network to the PC, which may declare the link lost: the cycles
      // slept through count as unanswered, the axes hold, as a real controller's would.
      const auto behind = Clock::now() - (t0 + period * static_cast<Clock::rep>(k));
      if (behind > std::chrono::duration<double>(kMaxCatchUpS)) {
        for (auto missed = behind / period; missed > 0 && k + 1 < total; --missed, ++k) {
          ++m_result.cycles;
          ++m_result.stalled_cycles;
          m_answered = false;
          finishCycle();
        }
        if (m_result.late_answers > m_settings.timeout) {
          m_result.stopped_on_timeout = true;
          break;
        }
      }
      m_ipoc = kFirstIpoc + k * cycle_ms;
      m_answered = false;
      const Clock::time_point left = sendCycle(k);
      const bool late_send = left - (t0 + period * static_cast<Clock::rep>(k)) > period / 4;
      if (late_send) ++m_result.late_sends;  // this thread woke up late: an overloaded machine
      pump(t0 + period * static_cast<Clock::rep>(k + 1), false);
      // A packet this thread sent late still gets a full cycle (a real controller is never
      // late; the simulator catches up on its schedule once answers are in). Injected delays
      // do not extend it.
      if (!m_answered && late_send) pump(left + period, true);
      drain();  // what arrived before the next packet leaves is in time
      finishCycle();
      if (m_settings.stall_every > 0 && (k + 1) % m_settings.stall_every == 0)
        std::this_thread::sleep_for(std::chrono::duration<double>(m_settings.stall_s));
      if (m_result.late_answers > m_settings.timeout) {
        m_result.stopped_on_timeout = true;
        break;
      }
    }
    m_result.elapsed_s = std::chrono::duration<double>(Clock::now() - t0).count();
    m_result.final_axes_deg = m_setpoint;
    m_result.final_correction_deg = m_correction;
    m_result.round_trip_p50_us = m_round_trip->percentile(0.5);
    m_result.round_trip_p99_us = m_round_trip->percentile(0.99);
    m_result.round_trip_p999_us = m_round_trip->percentile(0.999);
    m_result.round_trip_max_us = m_round_trip->max();
  }

 private:
  /// Sends (or drops, or delays) cycle k's packet; returns when it left this thread.
  Clock::time_point sendCycle(std::uint64_t k) {
    ++m_result.cycles;
    m_cycle = k;
    m_deemed_late = false;
    if (m_settings.switch_port_after > 0 && k == m_settings.switch_port_after &&
        m_other.connect(m_settings.host, m_settings.port)) {
      m_socket = &m_other;  // a new source port from now on (once, so the Result is no cost)
      m_result.switched_port = true;
    }
    rsi::RobotPacket packet;
    packet.actual_deg = m_actual;
    packet.setpoint_deg = m_setpoint;
    packet.has_actual = m_settings.send_actual;
    packet.has_setpoint = true;
    if (m_model != nullptr) {
      packet.ist = cartesian(*m_model, *m_data, m_actual);
      packet.sol = cartesian(*m_model, *m_data, m_setpoint);
      packet.has_ist = packet.has_sol = true;
    }
    packet.delay = m_result.late_answers;
    packet.has_delay = true;
    packet.ipoc = m_ipoc;
    std::size_t size = m_layout.empty() && m_settings.send_layout.empty()
                           ? rsi::formatRobotPacket(packet, m_packet)
                           : formatConfiguredRobotPacket(packet, m_layout, m_packet);
    if (m_settings.malformed_every > 0 && (k + 1) % m_settings.malformed_every == 0 && size > 0)
      size = malform(size);

    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    m_sent_at = Clock::now();
    if (m_settings.drop_probability > 0.0 && uniform(m_rng) < m_settings.drop_probability) {
      ++m_result.dropped;
      return m_sent_at;
    }
    if (m_settings.garbage_probability > 0.0 && uniform(m_rng) < m_settings.garbage_probability) {
      size = garble(size);
      ++m_result.garbage;
    }
    const bool twice =
        m_settings.duplicate_probability > 0.0 && uniform(m_rng) < m_settings.duplicate_probability;
    const std::span<const char> bytes(m_packet.data(), size);
    if (m_settings.delay_every > 0 && (k + 1) % m_settings.delay_every == 0) {
      if (m_pending_size > 0) flushPending();  // one packet in flight at a time
      std::copy(bytes.begin(), bytes.end(), m_pending.begin());
      m_pending_size = size;
      m_pending_ipoc = m_ipoc;
      m_pending_at = m_sent_at + std::chrono::duration_cast<Clock::duration>(
                                     std::chrono::duration<double>(m_settings.delay_s));
      ++m_result.delayed;
      return m_sent_at;
    }
    m_socket->send(bytes);
    m_sent_at = Clock::now();
    if (twice) {
      m_socket->send(bytes);
      ++m_result.duplicated;
    }
    return m_sent_at;
  }

  /// Drops the opening quote of AIPos's first value (of the first attribute when there is no
  /// AIPos): malformed XML at a place that does not depend on the random seed.
  std::size_t malform(std::size_t size) {
    const std::string_view text(m_packet.data(), size);
    std::size_t at = text.find("<AIPos A1=\"");
    at = at == std::string_view::npos ? text.find("=\"") : at + 10;
    if (at == std::string_view::npos) return size;
    std::copy(m_packet.begin() + static_cast<long>(at) + 1,
              m_packet.begin() + static_cast<long>(size), m_packet.begin() + static_cast<long>(at));
    ++m_result.malformed;
    return size - 1;
  }

  /// Replaces the packet by garbage: random bytes, or the packet with bytes flipped or cut.
  std::size_t garble(std::size_t size) {
    std::uniform_int_distribution<int> byte(0, 255);
    switch (std::uniform_int_distribution<int>(0, 2)(m_rng)) {
      case 0: {
        const std::size_t length = std::uniform_int_distribution<std::size_t>(1, 300)(m_rng);
        for (std::size_t i = 0; i < length; ++i) m_packet[i] = static_cast<char>(byte(m_rng));
        return length;
      }
      case 1: {
        for (int flips = 0; flips < 4; ++flips)
          m_packet[std::uniform_int_distribution<std::size_t>(0, size - 1)(m_rng)] =
              static_cast<char>(byte(m_rng));
        return size;
      }
      default:
        return std::uniform_int_distribution<std::size_t>(1, size - 1)(m_rng);
    }
  }

  void flushPending() {
    m_socket->send(std::span<const char>(m_pending.data(), m_pending_size));
    if (m_pending_ipoc == m_ipoc) m_sent_at = Clock::now();
    m_pending_size = 0;
  }

  /// Until `until` (or the cycle's answer when `until_answered`): sends a delayed packet when it
  /// is due and takes in answers.
  void pump(Clock::time_point until, bool until_answered) {
    while (true) {
      Clock::time_point now = Clock::now();
      if (m_pending_size > 0 && m_pending_at <= now) flushPending();
      if (now >= until || (until_answered && m_answered)) return;
      const Clock::time_point wake = m_pending_size > 0 ? std::min(until, m_pending_at) : until;
      const UdpReceive in =
          m_socket->receive(m_received, std::chrono::duration<double>(wake - now).count());
      if (in.status == UdpStatus::Error) {
        // Nobody listens (ICMP port unreachable): nothing will come this cycle.
        std::this_thread::sleep_until(wake);
        continue;
      }
      if (in.status == UdpStatus::Ok) take(std::string_view(m_received.data(), in.size));
    }
  }

  /// Takes in every answer already queued: it arrived before the next packet is sent, which is
  /// all the controller asks for (even when this thread itself woke up late).
  void drain() {
    while (true) {
      const UdpReceive in = m_socket->receive(m_received, 0.0);
      if (in.status != UdpStatus::Ok) return;
      take(std::string_view(m_received.data(), in.size));
    }
  }

  void take(std::string_view datagram) {
    const rsi::SensorAnswerParse parsed = rsi::parseSensorAnswer(datagram);
    if (parsed.status != rsi::ParseStatus::Ok || parsed.answer.type != m_settings.sen_type ||
        (!m_settings.receive_layout.empty() &&
         !answerCarries(datagram, m_settings.receive_layout))) {
      ++m_result.bad_answers;
      return;
    }
    if (parsed.answer.ipoc != m_ipoc || m_answered) {
      ++m_result.stale_answers;
      return;
    }
    if (m_settings.late_answer_every > 0 && (m_cycle + 1) % m_settings.late_answer_every == 0) {
      ++m_result.deemed_late;  // as if it had been delayed past the cycle on its way
      m_answered = true;       // not applied: finishCycle() counts it late
      m_deemed_late = true;
      return;
    }
    m_answered = true;
    ++m_result.answers;
    m_round_trip->record(
        std::chrono::duration<double, std::micro>(Clock::now() - m_sent_at).count());
    for (int i = 0; i < rsi::kAxisCount; ++i) {
      const double bound = m_settings.max_correction_deg[i];
      const double ak = parsed.answer.correction_deg[i];
      if (std::abs(ak) > bound) ++m_result.clamped_corrections;
      m_next_correction[i] = std::clamp(ak, -bound, bound);
    }
  }

  /// End of a cycle: the actual axes reach last cycle's setpoints; a timely answer moves the
  /// setpoints (HOLDON keeps them otherwise).
  void finishCycle() {
    m_actual = m_setpoint;
    if (!m_answered || m_deemed_late) {
      m_deemed_late = false;
      ++m_result.late_answers;
      record();
      return;
    }
    for (int i = 0; i < rsi::kAxisCount; ++i) {
      const double next = m_start[i] + m_next_correction[i];
      m_result.max_axis_speed_deg_s[i] = std::max(
          m_result.max_axis_speed_deg_s[i], std::abs(next - m_setpoint[i]) / m_settings.cycle_s);
      m_setpoint[i] = next;
    }
    m_correction = m_next_correction;
    record();
  }

  void record() {
    if (m_result.trace_deg.size() < m_settings.trace_capacity)
      m_result.trace_deg.push_back(m_setpoint);
  }

  const RsiControllerSimSettings& m_settings;
  const KinematicModel* m_model;
  std::unique_ptr<KinematicData> m_data;
  UdpSocket* m_socket;
  UdpSocket m_other;                       ///< the second source port (switch_port_after)
  std::vector<RsiPacketElement> m_layout;  ///< send_layout, without AIPos when !send_actual
  std::uint64_t m_cycle = 0;               ///< the cycle being sent and answered
  bool m_deemed_late = false;              ///< this cycle's answer counts late (fault)
  RsiControllerSimResult& m_result;
  std::mt19937 m_rng;
  std::unique_ptr<LatencyHistogram> m_round_trip;

  rsi::Axes m_start{}, m_setpoint{}, m_actual{}, m_correction{}, m_next_correction{};
  std::uint64_t m_ipoc = 0;
  bool m_answered = false;
  Clock::time_point m_sent_at;
  std::array<char, rsi::kMaxDatagramBytes> m_packet{};
  std::array<char, rsi::kMaxDatagramBytes + 1> m_received{};
  std::array<char, rsi::kMaxDatagramBytes> m_pending{};
  std::size_t m_pending_size = 0;
  std::uint64_t m_pending_ipoc = 0;
  Clock::time_point m_pending_at;
};

}  // namespace

Result<void> validateRsiControllerSimSettings(const RsiControllerSimSettings& s) {
  if (s.port < 1 || s.port > 65535) return invalidField("port", s.port, " must be in 1..65535");
  if (!(s.cycle_s >= 0.001 && s.cycle_s <= 1.0))
    return invalidField("cycle_s", s.cycle_s, " must be in [0.001, 1]");
  if (!std::isfinite(s.duration_s))
    return invalidField("duration_s", s.duration_s, " must be finite");
  if (!probability(s.drop_probability))
    return invalidField("drop_probability", s.drop_probability, " must be in [0, 1]");
  if (!probability(s.duplicate_probability))
    return invalidField("duplicate_probability", s.duplicate_probability, " must be in [0, 1]");
  if (!probability(s.garbage_probability))
    return invalidField("garbage_probability", s.garbage_probability, " must be in [0, 1]");
  if (!(s.delay_s >= 0.0 && s.delay_s <= 10.0))
    return invalidField("delay_s", s.delay_s, " must be in [0, 10]");
  if (!(s.stall_s >= 0.0 && s.stall_s <= 10.0))
    return invalidField("stall_s", s.stall_s, " must be in [0, 10]");
  if (!rsi::isValidSenType(s.sen_type))
    return invalid("sen_type", "sen_type = '", s.sen_type, "' must be 1-32 letters, digits or '_'");
  if (!s.receive_layout.empty() &&
      std::none_of(s.receive_layout.begin(), s.receive_layout.end(),
                   [](const RsiPacketElement& e) { return e.name == "AK"; }))
    return invalid("receive_layout",
                   "receive_layout has no AK: the simulator applies axis corrections <AK> only");
  for (int i = 0; i < rsi::kAxisCount; ++i) {
    if (!std::isfinite(s.start_axes_rad[i]) || std::abs(s.start_axes_rad[i]) > 2 * std::numbers::pi)
      return invalid("start_axes_rad[A" + std::to_string(i + 1) + "]", "start_axes_rad[A", i + 1,
                     "] = ", s.start_axes_rad[i], " must be finite, within ±2π");
    if (!(s.max_correction_deg[i] > 0.0 && s.max_correction_deg[i] <= 360.0))
      return invalid("max_correction_deg[A" + std::to_string(i + 1) + "]", "max_correction_deg[A",
                     i + 1, "] = ", s.max_correction_deg[i], " must be in (0, 360]");
  }
  return ok();
}

Result<RsiControllerSimResult> runRsiControllerSim(const RsiControllerSimSettings& settings,
                                                   const KinematicModel* model,
                                                   const std::atomic<bool>* stop) {
  if (const Result<void> problem = validateRsiControllerSimSettings(settings); !problem)
    throw LoadError("", 0, "RSI controller simulator", problem.error().text());
  UdpSocket socket;
  if (Result<void> connected = socket.connect(settings.host, settings.port); !connected)
    return connected.error();
  RsiControllerSimResult result;
  Controller controller(settings, model, socket, result);
  controller.run(stop);
  return result;
}

}  // namespace hg
