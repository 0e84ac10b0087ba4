#include "core/registration/registration_bound.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace hg {
namespace {

// Calibrated on the registration bench (tests/bench/RESULTS.md, scenes 100–131 of each variant;
// reported on scenes 0–31): the smallest factors for which the truth lies within the bound for
// ≥ 95 % of accepted results, at the lowest median bound / error.
/// σ → 95 %: the normal equations' worst-axis 1σ understates the error (the model's sampling and
/// visibility bias it, not noise alone; χ² alone would give 2.8), so the factors are measured:
/// on the ideal variant the translation error reaches 6.4 σ, the rotation error 7 σ.
constexpr double kTranslationFactor = 6.5;
constexpr double kRotationFactor = 5.5;
/// The fused mesh's systematic error as a share of its resolution h: the base origin's, and the
/// rotation's over the robot's radius.
constexpr double kSystematicShare = 0.08;
constexpr double kSystematicTurnShare = 0.675;
/// A fused map's warp moves the robot's surface as it bends the planes around it (map_bend.hpp):
/// the base origin by up to this many times the planes' RMS bend (issue 27's 1.5 cm warps: the
/// best rigid fit to the warped robot lies up to 12.7 mm off the truth, the bend 1–3 mm). 6 was
/// calibrated first; re-run on the bench's calibration scenes (code 956cfd5) the translation
/// grid's coverage read 94.5 % with it, not the 95.7 % first recorded (the cause was not found),
/// and 95.3 % with 7 (RESULTS.md, "Issue 27: the failure table").
constexpr double kBendFactor = 7.0;
/// A fused map also moves and turns the robot by what neither the fit nor the bend shows: the
/// least bound on a mesh, mm and deg.
constexpr double kMeshShiftMm = 3.0;
constexpr double kMeshTurnDeg = 0.2;

}  // namespace

double meshResolution(const Scan& scan, const Eigen::Vector3d& centre, double radius_m) {
  if (!scan.isMesh()) return 0.0;
  const Eigen::Vector3f c = centre.cast<float>();
  const float r2 = static_cast<float>(radius_m * radius_m);
  std::vector<float> edges;
  const auto& v = scan.mesh.vertices;
  const std::size_t stride = std::max<std::size_t>(1, scan.mesh.triangles.size() / 200000);
  for (std::size_t k = 0; k < scan.mesh.triangles.size(); k += stride) {
    const auto& t = scan.mesh.triangles[k];
    if (t.maxCoeff() >= v.size() || (v[t[0]] - c).squaredNorm() > r2) continue;
    edges.push_back((v[t[0]] - v[t[1]]).norm());
    edges.push_back((v[t[1]] - v[t[2]]).norm());
    edges.push_back((v[t[2]] - v[t[0]]).norm());
  }
  if (edges.empty()) return 0.0;
  const auto middle = edges.begin() + static_cast<std::ptrdiff_t>(edges.size() / 2);
  std::nth_element(edges.begin(), middle, edges.end());
  return *middle;
}

RegistrationBound registrationBound(double sigma_mm, double sigma_deg, double spacing_m,
                                    double resolution_m, double robot_radius_m, double bend_m) {
  const double inflation =
      spacing_m > 0.0 && resolution_m > spacing_m ? resolution_m / spacing_m : 1.0;
  const double stat_mm = kTranslationFactor * inflation * sigma_mm;
  const double stat_deg = kRotationFactor * inflation * sigma_deg;
  if (!(resolution_m > 0.0)) return {stat_mm, stat_deg};  // a cloud: no fused map's errors
  const double sys_mm = 1000.0 * kSystematicShare * resolution_m;
  const double warp_mm = 1000.0 * kBendFactor * bend_m;
  const double sys_deg = robot_radius_m > 0.0
                             ? 180.0 / M_PI * kSystematicTurnShare * resolution_m / robot_radius_m
                             : 0.0;
  return {std::sqrt(stat_mm * stat_mm + sys_mm * sys_mm + warp_mm * warp_mm +
                    kMeshShiftMm * kMeshShiftMm),
          std::sqrt(stat_deg * stat_deg + sys_deg * sys_deg + kMeshTurnDeg * kMeshTurnDeg)};
}

}  // namespace hg
