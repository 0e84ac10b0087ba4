#include "core/link/second_order_response.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/common/error.hpp"

namespace hg {
namespace {

/// exp(M) by scaling and squaring with a Taylor series (M small after scaling).
Eigen::Matrix4d expm(const Eigen::Matrix4d& m) {
  const double norm = m.cwiseAbs().rowwise().sum().maxCoeff();
  int squarings = 0;
  while (std::ldexp(norm, -squarings) > 0.125) ++squarings;
  const Eigen::Matrix4d scaled = m * std::ldexp(1.0, -squarings);
  Eigen::Matrix4d sum = Eigen::Matrix4d::Identity(), term = Eigen::Matrix4d::Identity();
  for (int k = 1; k <= 20; ++k) {
    term = term * scaled / k;
    sum += term;
  }
  for (int i = 0; i < squarings; ++i) sum = sum * sum;
  return sum;
}

void check(bool ok, const char* field, double value) {
  if (!ok)
    throw LoadError(
        "", 0, "simulated joint response",
        std::string(field) + " = " + std::to_string(value) + " must be positive and finite");
}

}  // namespace

SecondOrderResponse::SecondOrderResponse(double natural_frequency_hz, double damping_ratio,
                                         double cycle_s)
    : m_cycle_s(cycle_s), m_damping(damping_ratio) {
  check(natural_frequency_hz > 0 && std::isfinite(natural_frequency_hz), "natural_frequency_hz",
        natural_frequency_hz);
  check(damping_ratio > 0 && std::isfinite(damping_ratio), "damping_ratio", damping_ratio);
  check(cycle_s > 0 && std::isfinite(cycle_s), "cycle_s", cycle_s);
  const double wn = 2.0 * M_PI * natural_frequency_hz;
  Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
  a(0, 1) = 1.0;       // x' = v
  a(1, 0) = -wn * wn;  // v' = ωn²(u − x) − 2ζωn v
  a(1, 1) = -2.0 * damping_ratio * wn;
  a(1, 2) = wn * wn;
  a(2, 3) = 1.0;  // u' = s (constant over the cycle)
  m_phi = expm(a * cycle_s).topRows<2>();
}

void SecondOrderResponse::reset(const JointVector& position) {
  m_position = position;
  m_setpoint = position;
  m_velocity.setZero(position.size());
}

void SecondOrderResponse::step(const JointVector& setpoint) {
  for (int i = 0; i < m_position.size(); ++i) {
    const Eigen::Vector4d z(m_position[i], m_velocity[i], m_setpoint[i],
                            (setpoint[i] - m_setpoint[i]) / m_cycle_s);
    m_position[i] = m_phi.row(0).dot(z);
    m_velocity[i] = m_phi.row(1).dot(z);
  }
  m_setpoint = setpoint;
}

void SecondOrderResponse::clamp(const JointVector& lower, const JointVector& upper) {
  for (int i = 0; i < m_position.size(); ++i) {
    if (m_position[i] < lower[i] || m_position[i] > upper[i]) {
      m_position[i] = std::clamp(m_position[i], lower[i], upper[i]);
      m_velocity[i] = 0.0;
    }
  }
}

double SecondOrderResponse::speedGain() const {
  if (m_damping >= 1.0) return 1.0;
  const double overshoot = std::exp(-M_PI * m_damping / std::sqrt(1.0 - m_damping * m_damping));
  return (1.0 + overshoot) / (1.0 - overshoot);
}

}  // namespace hg
