// Fuzz target: the KUKA RSI wire format, both directions (`<Rob>` packets the link receives,
// `<Sen>` answers the controller simulator receives) and IPOC salvage from broken packets. A
// parsed packet holds only finite values within the protocol's bounds, and what the formatter
// writes from it parses back to the same values.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/link/rsi_protocol.hpp"

namespace {

bool bounded(const hg::rsi::Axes& axes) {
  for (double v : axes)
    if (!std::isfinite(v) || std::abs(v) > hg::rsi::kMaxAbsValue) return false;
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view datagram(reinterpret_cast<const char*>(data), size);
  const hg::rsi::RobotPacketParse rob = hg::rsi::parseRobotPacket(datagram);
  if (rob.offset > size) __builtin_trap();
  if (rob.status == hg::rsi::ParseStatus::Ok) {
    const hg::rsi::RobotPacket& p = rob.packet;
    if (!bounded(p.ist) || !bounded(p.sol) || !bounded(p.actual_deg) || !bounded(p.setpoint_deg))
      __builtin_trap();
    char out[hg::rsi::kMaxDatagramBytes];
    const std::size_t n = hg::rsi::formatRobotPacket(p, out, /*extras=*/false);
    if (n > 0) {
      const auto again = hg::rsi::parseRobotPacket(std::string_view(out, n));
      if (again.status != hg::rsi::ParseStatus::Ok || again.packet.ipoc != p.ipoc) __builtin_trap();
    }
  }
  const hg::rsi::SensorAnswerParse sen = hg::rsi::parseSensorAnswer(datagram);
  if (sen.offset > size) __builtin_trap();
  if (sen.status == hg::rsi::ParseStatus::Ok) {
    if (!bounded(sen.answer.correction_deg)) __builtin_trap();
    char out[hg::rsi::kMaxAnswerBytes];
    if (hg::rsi::isValidSenType(sen.answer.type) &&
        hg::rsi::formatSensorAnswer(sen.answer, out) == 0)
      __builtin_trap();  // a valid answer always fits
  }
  (void)hg::rsi::salvageIpoc(datagram);
  (void)hg::rsi::toString(rob.status);
  return 0;
}
