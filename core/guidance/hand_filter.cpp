#include "core/guidance/hand_filter.hpp"

#include <cmath>
#include <numbers>

namespace hg {
namespace {

/// Smoothing factor of a first-order low-pass at `cutoff_hz` for a step of `dt` seconds.
double smoothingFactor(double dt, double cutoff_hz) {
  const double tau = 1.0 / (2.0 * std::numbers::pi * cutoff_hz);
  return 1.0 / (1.0 + tau / dt);
}

}  // namespace

HandFilter::HandFilter(const HandFilterSettings& settings) : m_settings(settings) {}

void HandFilter::setSettings(const HandFilterSettings& settings) { m_settings = settings; }

void HandFilter::reset() { m_has_previous = false; }

HandSample HandFilter::filter(double time_s, const Eigen::Vector3d& raw,
                              Eigen::Vector3d& filtered) {
  if (!raw.allFinite() || !std::isfinite(time_s)) {
    ++m_not_finite;
    return HandSample::NotFinite;
  }
  if (m_has_previous && (raw - m_previous_raw).norm() > m_settings.max_jump_m) {
    ++m_jumps;
    return HandSample::Jump;
  }
  if (!m_has_previous) {
    m_has_previous = true;
    m_previous_time = time_s;
    m_previous_raw = raw;
    m_previous_filtered = raw;
    m_previous_speed.setZero();
    m_deadband_anchor = raw;
    filtered = raw;
    return HandSample::Accepted;
  }

  Eigen::Vector3d value = raw;
  const double dt = time_s - m_previous_time;
  if (m_settings.one_euro && dt > 0) {
    // One Euro: low-pass the speed, then low-pass the position with a speed-dependent cutoff.
    const Eigen::Vector3d speed = (raw - m_previous_filtered) / dt;
    const double alpha_d = smoothingFactor(dt, m_settings.derivative_cutoff_hz);
    const Eigen::Vector3d smooth_speed = alpha_d * speed + (1 - alpha_d) * m_previous_speed;
    const double cutoff = m_settings.min_cutoff_hz + m_settings.beta * smooth_speed.norm();
    const double alpha = smoothingFactor(dt, cutoff);
    value = alpha * raw + (1 - alpha) * m_previous_filtered;
    m_previous_speed = smooth_speed;
  }
  m_previous_time = time_s;
  m_previous_raw = raw;
  m_previous_filtered = value;

  if (m_settings.deadband_m > 0) {
    // The output trails the hand by at most the deadband: tremor inside it never moves the
    // output, and a real motion drags it along continuously (no step when leaving the band).
    const Eigen::Vector3d offset = value - m_deadband_anchor;
    const double distance = offset.norm();
    if (distance > m_settings.deadband_m)
      m_deadband_anchor += offset * ((distance - m_settings.deadband_m) / distance);
    value = m_deadband_anchor;
  }
  filtered = value;
  return HandSample::Accepted;
}

}  // namespace hg
