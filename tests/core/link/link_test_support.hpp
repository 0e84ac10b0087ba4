#pragma once
// Shared by the link tests: RSI packets in and answers out of an RsiSession, a controller
// stand-in that applies the answers like the real one (absolute mode), and polling helpers.

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <string>
#include <thread>

#include "core/link/rsi_protocol.hpp"
#include "core/link/rsi_session.hpp"
#include "tests/support/robots.hpp"

namespace hg::test {

inline constexpr double kDegPerRad = 180.0 / M_PI;

/// The KR 5's home pose from its SRDF (tests/support/robots.hpp), deg.
inline rsi::Axes homeDeg() {
  rsi::Axes axes{};
  for (std::size_t i = 0; i < axes.size(); ++i)
    axes[i] = kr5Home()[static_cast<int>(i)] * kDegPerRad;
  return axes;
}

/// A `<Rob>` packet with AIPos = `actual`, ASPos = `setpoint` (deg).
inline std::string robotPacket(const rsi::Axes& actual, const rsi::Axes& setpoint,
                               std::uint64_t ipoc, std::uint64_t delay = 0) {
  rsi::RobotPacket packet;
  packet.actual_deg = actual;
  packet.setpoint_deg = setpoint;
  packet.has_actual = packet.has_setpoint = packet.has_delay = true;
  packet.delay = delay;
  packet.ipoc = ipoc;
  std::array<char, rsi::kMaxDatagramBytes> buffer{};
  const std::size_t size = rsi::formatRobotPacket(packet, buffer);
  return std::string(buffer.data(), size);
}

/// Parses an answer the session wrote; fails the test when it is not a valid `<Sen>`.
inline rsi::SensorAnswer parseAnswer(const std::array<char, rsi::kMaxAnswerBytes>& buffer,
                                     const RsiCycle& cycle) {
  EXPECT_GT(cycle.answer_size, 0u);
  const rsi::SensorAnswerParse parsed =
      rsi::parseSensorAnswer(std::string_view(buffer.data(), cycle.answer_size));
  EXPECT_EQ(parsed.status, rsi::ParseStatus::Ok) << rsi::toString(parsed.status);
  return parsed.answer;
}

/// Plays the controller for an RsiSession without sockets: ASPos = start + the last answer's
/// AK, AIPos one cycle behind.
class ControllerStandIn {
 public:
  ControllerStandIn(RsiSession& session, const rsi::Axes& start_deg, double cycle_s = 0.004)
      : m_session(session),
        m_start(start_deg),
        m_setpoint(start_deg),
        m_actual(start_deg),
        m_cycle_s(cycle_s) {}

  /// One cycle; returns the session's verdict and leaves the parsed answer in answer().
  RsiCycle cycle() {
    const std::string packet = robotPacket(m_actual, m_setpoint, m_ipoc, 0);
    const RsiCycle result = m_session.handle(packet, m_stamp_s, m_buffer);
    m_answer = parseAnswer(m_buffer, result);
    m_actual = m_setpoint;
    for (int i = 0; i < rsi::kAxisCount; ++i)
      m_setpoint[i] = m_start[i] + m_answer.correction_deg[i];
    m_ipoc += 4;
    m_stamp_s += m_cycle_s;
    return result;
  }

  const rsi::Axes& setpoint() const { return m_setpoint; }
  const rsi::SensorAnswer& answer() const { return m_answer; }
  std::uint64_t ipoc() const { return m_ipoc; }

 private:
  RsiSession& m_session;
  rsi::Axes m_start, m_setpoint, m_actual;
  double m_cycle_s;
  double m_stamp_s = 0.0;
  std::uint64_t m_ipoc = 1000;
  std::array<char, rsi::kMaxAnswerBytes> m_buffer{};
  rsi::SensorAnswer m_answer;
};

/// Polls `done` every millisecond until it holds or `timeout_s` passes.
inline bool waitFor(const std::function<bool()>& done, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return done();
}

}  // namespace hg::test
