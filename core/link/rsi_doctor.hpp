#pragma once
/// The RSI doctor: waits for a KUKA controller on the RSI port and says what is wrong with the
/// connection, in one plain sentence (the verdict) and the facts behind it. It answers every
/// packet with a zero correction (AK = 0: in RSI_ON(#ABSOLUTE) the robot holds its start pose)
/// and the echoed IPOC, through rsi_protocol's writer, so a controller in RSI_MOVECORR() stays
/// put and its Delay counter shows whether the answers arrive in time. It never sends anything
/// else.
///
/// The verdict is the first problem found, in this order: nothing arrives (with this PC's
/// addresses against the configuration's IP_NUMBER), packets that are not valid RSI XML (the
/// element and byte), more than one sender, no <AIPos>, elements other than the ETHERNET
/// configuration lists, answers the controller rejects (its Delay counter rises with every
/// packet: the Type), late answers (Delay rises now and then), axes outside the model's limits;
/// otherwise "all good" with the cycle time, jitter, axes and the pose against the limits.
///
/// Threading: runRsiDoctor() blocks the calling thread for duration_s (`stop` may end it early
/// from any thread). diagnoseRsi() is pure.

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/common/result.hpp"
#include "core/kinematics/kinematic_model.hpp"
#include "core/link/rsi_ethernet_config.hpp"
#include "core/link/rsi_link.hpp"

namespace hg {

/// An IPv4 address of one of this machine's network interfaces.
struct LocalAddress {
  std::string interface_name;  ///< e.g. "eth0"
  std::string address;         ///< e.g. "192.168.1.10"
};

/// This machine's IPv4 addresses (getifaddrs), loopback included.
std::vector<LocalAddress> localIpv4Addresses();

struct RsiDoctorSettings {
  std::string bind_address = "0.0.0.0";     ///< the local address to listen on
  int port = 49152;                         ///< the UDP port to listen on
  double duration_s = 5.0;                  ///< how long to listen, s
  std::optional<RsiEthernetConfig> config;  ///< the controller's ETHERNET file, when known
  std::string sen_type = "ImFree";          ///< the answers' Type when there is no config
  RsiAxisMapping mapping;        ///< controller axes ↔ URDF joints (the KR 5: identity)
  double late_tolerance = 0.02;  ///< Delay rising on at most this share of packets is tolerated
};

/// Empty when usable; otherwise the problem, naming the field.
Result<void> validateRsiDoctorSettings(const RsiDoctorSettings& settings);

/// What arrived, as measured.
struct RsiDoctorObservation {
  std::uint64_t packets = 0, answers = 0;
  std::vector<std::pair<std::string, std::uint64_t>> senders;  ///< "addr:port", packets
  std::uint64_t malformed = 0;
  std::uint64_t first_malformed = 0;  ///< its packet number, from 1
  std::string malformed_status;       ///< e.g. "malformed" (rsi::toString)
  std::size_t malformed_byte = 0;     ///< where parsing stopped
  std::string malformed_element;      ///< the element there, "" when none
  std::uint64_t without_aipos = 0;
  std::vector<std::string> elements;  ///< the first valid packet's elements (IPOC included)
  bool has_delay = false;
  std::uint64_t first_delay = 0, last_delay = 0, delay_rises = 0;  ///< rises: packets it went up
  std::vector<double> intervals_s;                                 ///< between consecutive packets
  std::vector<double> answer_s;                                    ///< receive → answer sent
  bool has_axes = false;
  rsi::Axes axes_deg{};        ///< the last AIPos
  double last_packet_s = 0.0;  ///< since the start
  double duration_s = 0.0;     ///< listened
};

struct RsiDoctorReport {
  bool ok = false;  ///< no problem found
  std::string verdict;
  std::vector<std::string> problems;  ///< every problem found, the verdict's first
  std::vector<std::string> details;   ///< the measurements, one line each
  std::string listen;                 ///< "addr:port"
  RsiDoctorObservation observed;
  std::vector<LocalAddress> local_addresses;
  std::optional<bool> config_address_is_local;                   ///< with a config
  std::vector<std::string> unlisted_elements, missing_elements;  ///< against the config
  double cycle_mean_ms = 0, cycle_min_ms = 0, cycle_max_ms = 0, cycle_jitter_ms = 0;
  double answer_max_us = 0;
  std::optional<bool> within_limits;  ///< with axes
  rsi::Axes limit_margin_deg{};       ///< per axis, the distance to the nearer limit
};

/// Listens and answers for settings.duration_s, then diagnoses. Throws LoadError when the
/// settings are invalid; the socket's error (kind Io, nothing ran) when the port cannot be opened.
Result<RsiDoctorReport> runRsiDoctor(const RsiDoctorSettings& settings, const KinematicModel& model,
                                     const std::atomic<bool>* stop = nullptr);

/// The verdict from what was observed.
RsiDoctorReport diagnoseRsi(const RsiDoctorObservation& observed, const RsiDoctorSettings& settings,
                            const KinematicModel& model,
                            const std::vector<LocalAddress>& local_addresses);

}  // namespace hg
