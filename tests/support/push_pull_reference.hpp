#pragma once
/// An independent implementation of the link push/pull rules (core/guidance/RULES.md) for tests:
/// joint frames from KDL (not our kinematics), rotations by the paper's quaternion sandwich (Eq.
/// 5–7), and the angle by the paper's arccos·sign (Eq. 3) with the corrections of
/// core/guidance/RULES.md.

#include <kdl/chain.hpp>

#include <Eigen/Core>
#include <string>
#include <vector>

namespace hg::test {

class PushPullReference {
 public:
  /// The chain from the URDF's base to tip as KDL parses it; limits given explicitly.
  PushPullReference(const std::string& urdf_path, const std::string& base, const std::string& tip,
                    Eigen::VectorXd lower, Eigen::VectorXd upper);

  /// One held frame on the link named `link`; returns the new joints.
  Eigen::VectorXd step(const Eigen::VectorXd& q, const std::string& link,
                       const Eigen::Vector3d& h_previous, const Eigen::Vector3d& h_current,
                       double gain) const;

 private:
  KDL::Chain m_chain;
  Eigen::VectorXd m_lower, m_upper;
};

}  // namespace hg::test
