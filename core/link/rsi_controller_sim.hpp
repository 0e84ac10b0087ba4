#pragma once
/// The robot side of RSI, simulated: plays a KUKA controller with an ETHERNET object in
/// absolute mode (RSI_ON(#ABSOLUTE), HOLDON=1). Every cycle it sends a `<Rob>` packet (RIst,
/// RSol, AIPos, ASPos, Delay, IPOC and a few unknown elements), waits for the `<Sen>` answer
/// until the next cycle is due, and applies its AK (clamped to the AXISCORR bounds) to the
/// setpoints relative to the start pose; the actual axes follow one cycle later. An answer that
/// misses the cycle (not arrived when the next packet leaves, lost, wrong IPOC or type,
/// malformed) counts late and the last correction holds; once the late count passes `timeout`,
/// RSI stops, as on the real controller. Packets leave on an absolute schedule; one that this
/// thread sent late (an overloaded machine: `late_sends`) still gets a full cycle for its
/// answer, and the schedule catches up afterwards.
///
/// With an ETHERNET configuration (send_layout, receive_layout: `rsi-sim --config`) each packet
/// carries exactly the elements it lists and an answer counts only when it carries the elements
/// the configuration reads back.
///
/// Fault injection (seeded): drop the packet, send it late, send it twice, or send garbage; and,
/// deterministically, for `rsi-doctor`'s tests: packets without AIPos, malformed packets, a new
/// source port, answers deemed late.
/// Used by `handguide-cli rsi-sim` and in-process by the tests and the benchmark.
///
/// Threading: runRsiControllerSim() blocks the calling thread; `stop` may be set from any
/// thread. The cycle allocates nothing.

#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/result.hpp"
#include "core/kinematics/kinematic_model.hpp"
#include "core/link/rsi_ethernet_config.hpp"
#include "core/link/rsi_protocol.hpp"

namespace hg {

/// Stalls of the simulator's own thread up to this long are caught up on its schedule; longer
/// ones count the cycles slept through as unanswered (RsiControllerSimResult::stalled_cycles).
/// Below the RSI link's 100 ms loss timeout by more than a cycle: whenever the link sees a
/// silence long enough to declare a loss, the simulator has counted it as a real one would.
inline constexpr double kMaxCatchUpS = 0.08;

struct RsiControllerSimSettings {
  std::string host = "127.0.0.1";  ///< the RSI server (the PC)
  int port = 49152;
  double cycle_s = 0.004;       ///< 0.004 (#IPO_FAST) or 0.012 (#IPO)
  std::uint64_t timeout = 100;  ///< late answers tolerated before RSI stops
  double duration_s = 10.0;     ///< ≤ 0: until `stop`
  /// Start axes A1..A6, rad. The robot's zero; `handguide-cli rsi-sim` starts at the robot's
  /// home from its SRDF (resources/robots/kr5_arc/urdf/kr5_arc.srdf for the bundled KR 5).
  rsi::Axes start_axes_rad{};
  rsi::Axes max_correction_deg{90, 90, 90, 90, 90, 90};  ///< AXISCORR, relative to the start
  std::string sen_type = "ImFree";                       ///< SENTYPE the answers must carry
  double drop_probability = 0.0;                         ///< a packet is not sent
  double duplicate_probability = 0.0;                    ///< a packet is sent twice
  double garbage_probability = 0.0;  ///< garbage (random or mangled bytes) is sent instead
  double delay_s = 0.0;              ///< every delay_every-th packet leaves this late
  std::uint64_t delay_every = 0;     ///< 0: no delays
  double stall_s = 0.0;              ///< the controller's thread sleeps this long ...
  std::uint64_t stall_every = 0;     ///< ... after every stall_every-th cycle (0: never)
  std::uint32_t seed = 1;
  /// The packet's elements (sentElements() of an ETHERNET configuration); empty: RIst, RSol,
  /// AIPos, ASPos, Delay and the unknown extras (EIPos, Tech, DiL).
  std::vector<RsiPacketElement> send_layout;
  /// Elements an answer must carry besides a valid <AK> (receivedElements()); empty: AK only.
  std::vector<RsiPacketElement> receive_layout;
  bool send_actual = true;              ///< false: no <AIPos> in the packets
  std::uint64_t malformed_every = 0;    ///< every N'th packet malformed: AIPos A1's quote lost
  std::uint64_t switch_port_after = 0;  ///< after N cycles, send from another source port
  std::uint64_t late_answer_every = 0;  ///< every N'th answer counts late (delayed on the way)
  /// Setpoints (ASPos) to record, one per cycle from the first (reserved before the run, so
  /// the cycle still allocates nothing); 0: none.
  std::size_t trace_capacity = 0;
};

/// Success when usable, otherwise the problem (naming the field and the value).
Result<void> validateRsiControllerSimSettings(const RsiControllerSimSettings& settings);

struct RsiControllerSimResult {
  std::uint64_t cycles = 0;         ///< packets due (sent or dropped)
  std::uint64_t answers = 0;        ///< answers that made their cycle
  std::uint64_t late_answers = 0;   ///< cycles without a timely valid answer (the Delay counter)
  std::uint64_t bad_answers = 0;    ///< malformed or wrong-type answers
  std::uint64_t stale_answers = 0;  ///< answers to an earlier cycle (arrived too late) or repeats
  std::uint64_t late_sends = 0;     ///< packets the simulator itself sent > ¼ cycle late (load)
  /// Cycles this thread slept through (a stall over kMaxCatchUpS): counted as sent and left
  /// unanswered, as a real controller, whose clock never stops, would count them.
  std::uint64_t stalled_cycles = 0;
  std::uint64_t dropped = 0, duplicated = 0, garbage = 0, delayed = 0;  ///< injected faults
  std::uint64_t malformed = 0, deemed_late = 0;  ///< injected: malformed packets, late answers
  bool switched_port = false;                    ///< injected: the source port changed
  std::uint64_t clamped_corrections = 0;         ///< AKs beyond max_correction_deg
  bool stopped_on_timeout = false;               ///< RSI stopped: late_answers > timeout
  rsi::Axes start_axes_deg{};
  rsi::Axes final_axes_deg{};  ///< the setpoints (ASPos) when it ended
  rsi::Axes final_correction_deg{};
  rsi::Axes max_axis_speed_deg_s{};  ///< largest |ΔASPos| per cycle / cycle, per axis
  double round_trip_p50_us = 0, round_trip_p99_us = 0, round_trip_p999_us = 0,
         round_trip_max_us = 0;  ///< send → timely answer received
  double elapsed_s = 0.0;
  std::vector<rsi::Axes> trace_deg;  ///< the setpoints of the first trace_capacity cycles, deg
};

/// Runs the controller until duration_s, `stop`, or the RSI timeout. `model` (optional, 6
/// joints) fills RIst/RSol by forward kinematics; without it they are zero. Throws LoadError
/// when the settings are invalid; the socket's error (nothing ran) when it cannot be opened.
Result<RsiControllerSimResult> runRsiControllerSim(const RsiControllerSimSettings& settings,
                                                   const KinematicModel* model = nullptr,
                                                   const std::atomic<bool>* stop = nullptr);

}  // namespace hg
