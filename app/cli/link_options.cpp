#include "app/cli/link_options.hpp"

#include <cmath>

#include "core/link/rsi_link.hpp"
#include "core/link/simulated_link.hpp"

namespace hg::cli {

HostPort hostPort(const std::string& text, const std::string& option) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos)
    throw UsageError("--" + option + " '" + text + "' must read HOST:PORT");
  HostPort result{text.substr(0, colon), 0};
  const double port = parseNumber(text.substr(colon + 1), "--" + option + " port");
  if (port != std::floor(port) || port < 0 || port > 65535)
    throw UsageError("--" + option + " port '" + text.substr(colon + 1) + "' must be 0..65535");
  result.port = static_cast<int>(port);
  if (result.host.empty()) result.host = "0.0.0.0";
  return result;
}

const char* linkStateName(LinkState state) {
  switch (state) {
    case LinkState::Disconnected:
      return "disconnected";
    case LinkState::Waiting:
      return "waiting";
    case LinkState::Connected:
      return "connected";
    case LinkState::Lost:
      return "lost";
    case LinkState::Fault:
      return "fault";
  }
  return "fault";
}

std::unique_ptr<RobotLink> makeRobotLink(const std::string& spec, const KinematicModel& model,
                                         const MotionSettings& motion,
                                         const JointVector& sim_start) {
  if (spec == "sim") {
    SimulatedLinkSettings settings;
    settings.motion = motion;
    settings.initial_joints = sim_start;
    return std::make_unique<SimulatedLink>(model, settings);
  }
  if (spec.rfind("rsi:", 0) == 0) {
    const HostPort where = hostPort(spec.substr(4), "robot rsi:");
    RsiLinkSettings settings;
    settings.bind_address = where.host;
    settings.port = where.port;
    settings.motion = motion;
    return std::make_unique<RsiLink>(model, settings);
  }
  throw UsageError("--robot must be sim or rsi:HOST:PORT, got '" + spec + "'");
}

}  // namespace hg::cli
