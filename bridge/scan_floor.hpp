#pragma once
/// The floor of a spatial scan: its largest plane within 25° of level (RANSAC on a subsample,
/// core/registration removeLargePlanes), so the viewport can draw the grid on it.

#include <Eigen/Geometry>
#include <optional>

#include "bridge/scan_data.hpp"

namespace hg {

/// The floor plane n·p + d = 0 (|n| = 1, n pointing up: n_z > 0), or nullopt when the scan has
/// no large near-level plane.
std::optional<Eigen::Vector4d> findScanFloor(const ScanData& scan);

/// A frame on `plane`: z along its normal, the origin where the plane meets the vertical line
/// through `near` (world), x as close to world x as the plane allows.
Eigen::Isometry3d floorFrame(const Eigen::Vector4d& plane, const Eigen::Vector3d& near);

}  // namespace hg
