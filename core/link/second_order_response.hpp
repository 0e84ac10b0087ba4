#pragma once
/// A joint's measured motion behind its setpoint: x'' = ωn²(u − x) − 2ζωn·x', the setpoint u
/// linear between two cycles (first-order hold), advanced by the exact discretisation
/// (the matrix exponential of the augmented system [x, x', u, u'], computed once). Because the
/// input's speed over a cycle is the setpoint's mean speed, the response's speed never exceeds
/// the setpoints' speed bound by more than the filter's L1 gain (1 + M)/(1 − M), M the overshoot
/// e^(−πζ/√(1−ζ²)).
///
/// Threading: none; owned by the simulator's cycle. No method allocates.

#include <Eigen/Core>

#include "core/motion/joint_vector.hpp"

namespace hg {

class SecondOrderResponse {
 public:
  /// Throws LoadError unless the frequency, the damping and the cycle are positive and finite.
  SecondOrderResponse(double natural_frequency_hz, double damping_ratio, double cycle_s);

  /// At rest at `position` (setpoint = position).
  void reset(const JointVector& position);
  /// Advances one cycle while the setpoint moves linearly to `setpoint`.
  void step(const JointVector& setpoint);
  /// Holds the position inside [lower, upper] (an arm stops at its software limits): a joint
  /// beyond one is put on it at rest.
  void clamp(const JointVector& lower, const JointVector& upper);

  const JointVector& position() const { return m_position; }
  const JointVector& velocity() const { return m_velocity; }
  /// The response's L1 gain (1 + M)/(1 − M) (1 when ζ ≥ 1): bounds its speed, see above.
  double speedGain() const;

 private:
  Eigen::Matrix<double, 2, 4> m_phi;  ///< rows x, x' of exp(A·T) acting on [x, x', u0, (u1−u0)/T]
  double m_cycle_s;
  double m_damping;
  JointVector m_position, m_velocity, m_setpoint;
};

}  // namespace hg
