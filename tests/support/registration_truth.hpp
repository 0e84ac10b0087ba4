#pragma once
/// Header-only helpers for checking registration results against ground truth, shared by the
/// registration tests, the e2e CLI tests, the widget tests and the registration benchmark.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "tests/support/robots.hpp"

namespace hg::test {

/// The KR 5's home pose from its SRDF (tests/support/robots.hpp).
inline Eigen::VectorXd homePose() { return kr5Home(); }

/// How far an estimated pose lies from the truth: its origin (mm) and its rotation (degrees).
struct PoseError {
  double mm = 0.0;
  double deg = 0.0;
};

inline PoseError poseError(const Eigen::Isometry3d& truth, const Eigen::Isometry3d& estimate) {
  const Eigen::Matrix3d R = truth.linear().transpose() * estimate.linear();
  return {1000.0 * (truth.translation() - estimate.translation()).norm(),
          std::acos(std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0)) * 180.0 / M_PI};
}

/// The true T_world_base of the robot in resources/scans/demo_cell.ply, as its README gives it.
inline Eigen::Isometry3d demoScanTruth() {
  Eigen::Isometry3d T;
  T.matrix() << 0.305569582, -0.952169716, -0.000250464, 0.962195450,  //
      0.952160376, 0.305567730, -0.004356662, 0.679254924,             //
      0.004224815, 0.001092782, 0.999990478, -1.688499508,             //
      0, 0, 0, 1;
  return T;
}

}  // namespace hg::test
