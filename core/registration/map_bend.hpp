#pragma once
/// How far a fused map bends: the low-frequency warp of the scan's large planes (floor, walls,
/// table tops), which a rigid fit to the robot cannot see but which moves the robot's surface
/// in the map alike (issue 27: a headset's map warps by 1–2 cm over metres).

#include <Eigen/Core>
#include <vector>

#include "core/registration/point_cloud.hpp"

namespace hg {

/// The RMS bend of the large planes `planes` (n·p + d = 0) in `scan` within `radius_m` of
/// `centre`, m: per plane, the points within 4 cm of it, the mean square distance to the
/// least-squares plane less that to the least-squares quadric height field (the noise cancels,
/// the bend stays), weighted by their counts. Planes with fewer than 500 such points, or
/// spanning less than 1 m, do not count; 0 when none does.
double mapBend(const PointCloud& scan, const std::vector<Eigen::Vector4d>& planes,
               const Eigen::Vector3d& centre, double radius_m);

}  // namespace hg
