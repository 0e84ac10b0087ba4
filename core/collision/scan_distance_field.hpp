#pragma once
/// The scan's Euclidean distance field in the robot base frame, for the check on every
/// controller cycle (scan_cycle_check.hpp): octomap's DynamicEDT3D (Debian
/// libdynamicedt3d-dev, linked privately) on a grid of `resolution_m` cells over the scan's
/// points within `region_radius_m` of `region_centre`, distances stored up to `range_m`.
///
/// The field at the cell centres c (r the resolution, h = √3·r/2 half a cell diagonal):
/// - the EDT gives D(c), the distance to the nearest occupied cell centre; a point moves by at
///   most h to its cell's centre, so |D − d| ≤ h for the true point distance d;
/// - within exact_band_m of the scan (D − h ≤ the band) each centre takes the exact distance to
///   its nearest point (a k-d tree, off the cycle thread), beyond it D − h: either way a value
///   v(c) ≤ d(c), exact where the robot stops.
/// d is 1-Lipschitz, so each of the 8 centres c_i around p bounds d(p) ≥ v(c_i) − |c_i − p|, and
/// so does the trilinear mean raw(p) − e(p), with e(p) = Σ w_i·|c_i − p| ≤ h. distance(p) is the
/// largest of these nine bounds: conservative (≤ d(p), so a stop never comes later than FCL's),
/// and within the band d(p) − distance(p) ≤ e(p) + (raw − d) ≤ 2h; on a plane raw = d.
/// Beyond range_m, or outside the grid, distance() is range_m − h (a lower bound there too);
/// outside the box of grid_radius_m, where the grid is cropped, it is 0.
///
/// Threading: build once (the constructor, off the cycle thread; it may be cancelled from any
/// other thread); then the const queries from any thread. Queries neither allocate nor lock.

#include <Eigen/Core>
#include <atomic>
#include <limits>
#include <memory>
#include <vector>

namespace hg {

struct ScanDistanceFieldSettings {
  double resolution_m = 0.01;  ///< cell edge
  double range_m = 0.15;       ///< distances stored up to this (beyond: range_m)
  double exact_band_m = 0.06;  ///< exact point distances at the cell centres up to this
  Eigen::Vector3d region_centre = Eigen::Vector3d::Zero();  ///< base frame
  double region_radius_m = 2.0;  ///< points farther than this from the centre are left out
  /// The grid's cells only within this of the centre along each axis (the queries' region, the
  /// links' reach); a point beyond it is moved onto the grid's box for the EDT, which brings it
  /// nearer every cell (still a lower bound there). Queries outside the box get 0.
  double grid_radius_m = std::numeric_limits<double>::infinity();
};

class ScanDistanceField {
 public:
  /// Builds the field of `points_base` (robot base frame). No point within the region: an empty
  /// field, every distance range_m − h. When `cancel` turns true the build stops early: the
  /// field is not complete() and every distance is 0 (a newer placement wants another field).
  ScanDistanceField(const std::vector<Eigen::Vector3f>& points_base,
                    const ScanDistanceFieldSettings& settings = {},
                    const std::atomic<bool>* cancel = nullptr);
  ~ScanDistanceField();
  ScanDistanceField(const ScanDistanceField&) = delete;
  ScanDistanceField& operator=(const ScanDistanceField&) = delete;

  /// The conservative distance at `p` (≤ the distance to the nearest point), m; its gradient
  /// (of the interpolated field) into `gradient` when given.
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient = nullptr) const;
  /// The trilinear field at `p` (within the band, within h of the true distance), m.
  double rawDistance(const Eigen::Vector3d& p) const;
  /// raw(p) − distance(p) ∈ [0, h]: the amount subtracted at `p`, m.
  double subtracted(const Eigen::Vector3d& p) const;

  const ScanDistanceFieldSettings& settings() const;
  std::size_t points() const;      ///< points inside the region
  Eigen::Vector3i cells() const;   ///< grid size
  double buildSeconds() const;     ///< time the whole build took (wall)
  double edtSeconds() const;       ///< of it, DynamicEDT3D's grid and update (wall)
  bool complete() const;           ///< built to the end (not cancelled)
  double halfDiagonal() const;     ///< h, m
  std::size_t exactCells() const;  ///< cell centres with the exact point distance

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace hg
