#pragma once
// Shared by the registration tests: synthetic scans of the KR 5 at home cached per settings, and
// seeds near the truth (home pose and pose error: tests/support/registration_truth.hpp).

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <tuple>

#include "core/registration/robot_registration.hpp"
#include "synthetic/synthetic_scene.hpp"
#include "tests/support/registration_truth.hpp"
#include "tests/support/robots.hpp"

namespace hg::test {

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
