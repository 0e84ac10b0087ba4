#pragma once
/// Input conditioning for hand positions: rejection of bad frames (NaN, tracking glitches), an
/// optional One Euro filter (Casiez et al., CHI 2012) and an optional deadband against tremor.

#include <Eigen/Core>
#include <cstdint>
#include <limits>

namespace hg {

struct HandFilterSettings {
  bool one_euro = false;              ///< off by default (and in the CLI unless --filter one-euro)
  double min_cutoff_hz = 1.0;         ///< One Euro: cutoff at rest
  double beta = 10.0;                 ///< One Euro: cutoff increase (Hz) per m/s of speed
  double derivative_cutoff_hz = 1.0;  ///< One Euro: cutoff of the speed estimate
  double deadband_m = 0.0;            ///< the output trails the hand by up to this; 0 = off
  double max_jump_m = 0.05;           ///< a larger jump between frames is a glitch; inf = off
};

enum class HandSample {
  Accepted,   ///< use the filtered position
  NotFinite,  ///< NaN or infinite: ignored and counted
  Jump        ///< farther than max_jump_m from the last accepted sample: ignored and counted
};

class HandFilter {
 public:
  explicit HandFilter(const HandFilterSettings& settings = {});
  void setSettings(const HandFilterSettings& settings);
  const HandFilterSettings& settings() const { return m_settings; }

  /// Conditions one sample taken at `time_s`. On Accepted, `filtered` holds the position to use.
  HandSample filter(double time_s, const Eigen::Vector3d& raw, Eigen::Vector3d& filtered);
  /// Forgets the history (call on release, so the next hold starts fresh).
  void reset();

  std::uint64_t rejectedNotFinite() const { return m_not_finite; }
  std::uint64_t rejectedJumps() const { return m_jumps; }

 private:
  HandFilterSettings m_settings;
  bool m_has_previous = false;
  double m_previous_time = 0.0;
  Eigen::Vector3d m_previous_raw = Eigen::Vector3d::Zero();
  Eigen::Vector3d m_previous_filtered = Eigen::Vector3d::Zero();
  Eigen::Vector3d m_previous_speed = Eigen::Vector3d::Zero();
  Eigen::Vector3d m_deadband_anchor = Eigen::Vector3d::Zero();
  std::uint64_t m_not_finite = 0;
  std::uint64_t m_jumps = 0;
};

}  // namespace hg
