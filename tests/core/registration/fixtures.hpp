#pragma once
// Shared by the registration tests: the KR 5 at home, synthetic scans cached per settings, and
// the ground-truth pose error.

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <tuple>

#include "core/registration/robot_registration.hpp"
#include "core/registration/synthetic_scene.hpp"
#include "tests/support/robots.hpp"

namespace hg::test {

/// KUKA's home position A1..A6 = 0, −90, 90, 0, 90, 0 degrees.
inline Eigen::VectorXd homePose() {
  Eigen::VectorXd q(6);
  q << 0, -M_PI / 2, M_PI / 2, 0, M_PI / 2, 0;
  return q;
}

struct PoseError {
  double mm = 0.0;
  double deg = 0.0;
};

inline PoseError poseError(const Eigen::Isometry3d& truth, const Eigen::Isometry3d& estimate) {
  const Eigen::Matrix3d R = truth.linear().transpose() * estimate.linear();
  return {1000.0 * (truth.translation() - estimate.translation()).norm(),
          std::acos(std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0)) * 180.0 / M_PI};
}

/// A synthetic scan of the KR 5 at home, made once per (seed, points, gap range).
inline const SyntheticScene& cachedScene(std::uint64_t seed, std::size_t points,
                                         double gap_min = 0.15, double gap_max = 0.3) {
  static std::map<std::tuple<std::uint64_t, std::size_t, double, double>, SyntheticScene> cache;
  const auto key = std::make_tuple(seed, points, gap_min, gap_max);
  auto it = cache.find(key);
  if (it == cache.end()) {
    SyntheticSceneSettings settings;
    settings.seed = seed;
    settings.points = points;
    settings.table_gap_min_m = gap_min;
    settings.table_gap_max_m = gap_max;
    it = cache.emplace(key, makeSyntheticScene(kr5().model, kr5().kinematics, homePose(), settings))
             .first;
  }
  return it->second;
}

inline Scan asScan(const SyntheticScene& scene) {
  Scan scan;
  scan.cloud = scene.cloud;
  return scan;
}

/// The true pose moved by `offset` (world, m) and turned by `yaw_deg` about the vertical through
/// the base origin, with its tilt dropped (a seed is placed upright).
inline Eigen::Isometry3d seedNear(const Eigen::Isometry3d& truth, const Eigen::Vector3d& offset,
                                  double yaw_deg) {
  const Eigen::Vector3d x = truth.linear().col(0);
  return seedPose(truth.translation() + offset, std::atan2(x.y(), x.x()) + yaw_deg * M_PI / 180.0);
}

}  // namespace hg::test
