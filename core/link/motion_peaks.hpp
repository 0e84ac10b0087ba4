#pragma once
/// Peaks of the generator's setpoint stream, written by a link's cycle thread after each step
/// and read by any thread (relaxed atomics: monotone maxima need no ordering).

#include <atomic>

#include "core/link/robot_link.hpp"
#include "core/motion/motion_controller.hpp"

namespace hg {

class MotionPeaks {
 public:
  /// Records the controller's current setpoint (cycle thread only).
  void record(const MotionController& controller) {
    raise(m_velocity, controller.velocity().cwiseAbs().maxCoeff());
    raise(m_acceleration, controller.acceleration().cwiseAbs().maxCoeff());
    raise(m_tcp_speed, controller.tcpSpeed());
  }
  /// Clears the peaks (at connect()).
  void reset() {
    m_velocity.store(0, std::memory_order_relaxed);
    m_acceleration.store(0, std::memory_order_relaxed);
    m_tcp_speed.store(0, std::memory_order_relaxed);
  }
  /// Copies the peaks into `stats`.
  void fill(LinkStatistics& stats) const {
    stats.peak_velocity_rad_s = m_velocity.load(std::memory_order_relaxed);
    stats.peak_acceleration_rad_s2 = m_acceleration.load(std::memory_order_relaxed);
    stats.peak_tcp_speed_mps = m_tcp_speed.load(std::memory_order_relaxed);
  }

 private:
  static void raise(std::atomic<double>& peak, double value) {
    if (value > peak.load(std::memory_order_relaxed)) peak.store(value, std::memory_order_relaxed);
  }
  std::atomic<double> m_velocity{0}, m_acceleration{0}, m_tcp_speed{0};
};

}  // namespace hg
