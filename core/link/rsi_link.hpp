#pragma once
/// KUKA RSI: HandGuide as the RSI server of a KR C4 / KR C2 controller (references/kuka_rsi.md).
/// The controller sends a `<Rob>` state packet every 4 ms (or 12 ms) to our UDP port; the link
/// answers each packet at once with an absolute axis correction `<AK>` relative to the start
/// pose (RSI_ON(#ABSOLUTE)), one MotionController step per packet: the controller's clock is the
/// generator's clock.
///
/// States: connect() binds the port → Waiting; the first packet with axes sets the start pose
/// → Connected; no packet for loss_timeout_s → Lost (the controller halts on its own; the link
/// sends nothing and holds its setpoint); the next packet with axes starts a new session with a
/// fresh start pose → Connected again. At every (re)start the generator holds at the start pose
/// and targets posted before it are dropped: wait for Connected before sending targets.
///
/// Threading (on top of robot_link.hpp and cyclic_link.hpp): the answer path is the cyclic
/// core's exchange on the link's own thread ("hg-rsi"). It allocates nothing, takes the command
/// mailbox and the state only with try-locks, and publishes status and statistics through
/// atomics.

#include <array>
#include <memory>
#include <string>

#include "core/common/result.hpp"
#include "core/kinematics/kinematic_model.hpp"
#include "core/link/cyclic_link.hpp"
#include "core/link/rsi_protocol.hpp"
#include "core/motion/motion_types.hpp"

namespace hg {

/// Controller axis (deg) = sign · URDF joint (rad → deg) + offset (deg), per axis A1..A6.
struct RsiAxisMapping {
  std::array<double, rsi::kAxisCount> sign{1, 1, 1, 1, 1, 1};  ///< +1 or −1
  std::array<double, rsi::kAxisCount> offset_deg{};            ///< deg
};

struct RsiLinkSettings {
  std::string bind_address = "0.0.0.0";  ///< IPv4 address of the local interface
  int port = 49152;                      ///< UDP port (0: any free port, see RsiLink::port())
  std::string sen_type = "ImFree";       ///< the controller's SENTYPE
  MotionSettings motion;                 ///< cycle_s must be the controller's (0.004 or 0.012)
  RsiAxisMapping mapping;                ///< identity for the bundled KR 5
  /// AXISCORR-style bounds of the correction relative to the start pose, deg per axis: targets
  /// are clamped into this window, and every AK is clamped to it (±90°, as the ROS example).
  std::array<double, rsi::kAxisCount> max_correction_deg{90, 90, 90, 90, 90, 90};
  double loss_timeout_s = 0.1;  ///< no packet for this long → LinkState::Lost
};

/// Success when usable with `model`; otherwise what is wrong, naming the field and the value.
Result<void> validateRsiLinkSettings(const RsiLinkSettings& settings, const KinematicModel& model);
/// `settings` when valid; throws LoadError with validateRsiLinkSettings()'s text otherwise (the
/// constructors' edge: RsiLink, RsiSession).
const RsiLinkSettings& checkedRsiLinkSettings(const RsiLinkSettings& settings,
                                              const KinematicModel& model);

/// Counters beyond LinkStatistics (the RSI-specific ones).
struct RsiStatistics {
  LinkStatistics link;
  std::uint64_t clamped_corrections = 0;   ///< AKs a per-cycle step or window bound clamped
  std::uint64_t clamped_targets = 0;       ///< targets clamped into the correction window
  std::uint64_t duplicate_packets = 0;     ///< repeated IPOCs, answered again without a step
  std::uint64_t sessions = 0;              ///< start poses taken (first connection + re-arms)
  std::uint64_t rejected_start_poses = 0;  ///< start poses outside the model's joint limits
};

class RsiLink final : public CyclicLink {
 public:
  /// Throws LoadError when the settings do not fit the model (validateRsiLinkSettings()).
  /// The model must outlive the link.
  RsiLink(const KinematicModel& model, const RsiLinkSettings& settings = {});
  ~RsiLink() override;

  RsiStatistics rsiStatistics() const;
  /// The bound UDP port (after connect(); useful with port 0), else 0.
  int port() const;
  /// The current session's start pose (controller axes, deg); false before the first one.
  bool startPose(rsi::Axes& out_deg) const;

 private:
  struct Transport;
  /// Binds the UDP port (→ Waiting); an Error naming the address or port (→ Fault) when it
  /// cannot be used.
  Result<void> open() override;
  void close() override;
  /// One received packet answered, or a poll without one (the loss check).
  CycleOutcome exchange() override;

  std::unique_ptr<Transport> m_transport;
};

}  // namespace hg
