#pragma once
/// The 95 % bound on a registration's error: the point-to-plane normal equations' 1σ (σ²·H⁻¹,
/// align_ours.cpp) inflated for correlated residuals, plus what a fused mesh cannot resolve.
///
/// Neighbouring scan points of a fused mesh share their errors over about one mesh edge, so
/// of N correspondences spaced s apart only N·(s/h)² are independent (h: the mesh's median edge
/// length; a cloud's points are independent, h = s): σ grows by h/s. A TSDF mesh also bends
/// and shifts the surface by a fraction of its resolution that no fit can see (the synthetic
/// realistic variant's warp; a headset's fused map): a systematic term proportional to h, one
/// proportional to how far the map's large planes bend (map_bend.hpp) and a least rotation.
/// The constants were calibrated on the registration bench (tests/bench/RESULTS.md).

#include <Eigen/Core>

#include "core/registration/scan_io.hpp"

namespace hg {

/// A 95 % bound on the base origin's translation error and the rotation error.
struct RegistrationBound {
  double mm = 0.0;
  double deg = 0.0;
};

/// The scan's own resolution near `centre` (within `radius_m`): the median edge length of the
/// mesh's triangles there, m; 0 for clouds and for meshes with no triangle there.
double meshResolution(const Scan& scan, const Eigen::Vector3d& centre, double radius_m);

/// The bound from the fit's 1σ errors (mm, deg), the scan's point spacing and its mesh
/// resolution (m; 0 for clouds, which get no fused map's terms), the robot's radius (m, the lever
/// of a rotation error) and the RMS bend of the scan's large planes (m, mapBend()).
RegistrationBound registrationBound(double sigma_mm, double sigma_deg, double spacing_m,
                                    double resolution_m, double robot_radius_m, double bend_m);

}  // namespace hg
