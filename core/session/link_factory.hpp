#pragma once
/// The one place that turns a robot-link spec into a RobotLink, for every driver (`serve`,
/// `trajectory replay`, the desktop app):
/// - `sim`: the simulated KR 5 (real time, or stepped for tests);
/// - `rsi:HOST:PORT`: our KUKA RSI server bound to HOST:PORT (an empty HOST means 0.0.0.0).

#include <memory>
#include <stdexcept>
#include <string>

#include "core/kinematics/kinematic_model.hpp"
#include "core/link/robot_link.hpp"
#include "core/motion/motion_types.hpp"

namespace hg {

/// A spec that cannot be parsed; the message names the spec and what is wrong.
class LinkSpecError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct LinkSpec {
  enum class Kind { Simulated, Rsi };
  Kind kind = Kind::Simulated;
  std::string host;  ///< RSI: the address our server binds
  int port = 0;      ///< RSI: the UDP port

  /// "simulated robot" or "KUKA RSI HOST:PORT".
  std::string describe() const;
};

/// Parses "sim" or "rsi:HOST:PORT". Throws LinkSpecError.
LinkSpec parseLinkSpec(const std::string& text);

/// Splits "HOST:PORT" (an empty HOST gives `default_host`); the port must be 0..65535. Throws
/// LinkSpecError naming `what`.
void splitHostPort(const std::string& text, const std::string& what, std::string& host, int& port,
                   const std::string& default_host = "0.0.0.0");

struct LinkFactoryOptions {
  JointVector sim_start;      ///< the simulated robot's start; empty: zeros clamped into the limits
  bool sim_real_time = true;  ///< false: the simulated robot moves only on step() (tests)
};

/// Builds the link (not yet connected). The model must outlive it.
std::unique_ptr<RobotLink> makeRobotLink(const LinkSpec& spec, const KinematicModel& model,
                                         const MotionSettings& motion,
                                         const LinkFactoryOptions& options = {});

/// The state's name in JSON output and the headset protocol ("connected", "lost", ...).
const char* linkStateName(LinkState state);

}  // namespace hg
