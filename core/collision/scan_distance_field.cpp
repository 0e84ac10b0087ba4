#include "core/collision/scan_distance_field.hpp"

#include <dynamicEDT3D/dynamicEDT3D.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

namespace hg {
namespace {

/// Below an exact distance by more than its rounding to float and PCL's float points, m.
constexpr double kFloatMargin = 1e-5;
/// Cells along z of one slab of the EDT (each adds a margin of range + 2 cells on either side).
constexpr int kSlabCells = 96;

}  // namespace

struct ScanDistanceField::Impl {
  ScanDistanceFieldSettings settings;
  std::size_t points = 0;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< centre of cell (0, 0, 0), base frame
  Eigen::Vector3i size = Eigen::Vector3i::Zero();
  std::vector<float> distance_m;  ///< v ≤ d at the cell centres, x fastest
  double resolution = 0.01, half_diagonal = 0.0, build_s = 0.0, edt_s = 0.0;
  std::size_t exact_cells = 0;
  bool complete = false;

  float at(int x, int y, int z) const {
    return distance_m[(static_cast<std::size_t>(z) * size.y() + y) * size.x() + x];
  }

  /// The lower bound off the grid: 0 unbuilt or outside the cropped box, else range − h (the
  /// grid covers every cell within range of a point).
  double outside(const Eigen::Vector3d& p) const {
    if (!complete) return 0.0;
    if (points > 0 &&
        ((p - settings.region_centre).cwiseAbs().array() > settings.grid_radius_m).any())
      return 0.0;
    return settings.range_m - half_diagonal;
  }

  /// Trilinear D at p, its gradient and the lower bound L(p) of D(p); false outside the grid.
  bool interpolate(const Eigen::Vector3d& p, double& raw, Eigen::Vector3d* gradient,
                   double* lower) const {
    if (distance_m.empty()) return false;
    const Eigen::Vector3d u = (p - origin) / resolution;
    const Eigen::Vector3d floor = u.array().floor();
    const int x = static_cast<int>(floor.x()), y = static_cast<int>(floor.y()),
              z = static_cast<int>(floor.z());
    if (!u.allFinite() || x < 0 || y < 0 || z < 0 || x > size.x() - 2 || y > size.y() - 2 ||
        z > size.z() - 2)
      return false;
    const Eigen::Vector3d f = u - floor;
    const double c000 = at(x, y, z), c100 = at(x + 1, y, z), c010 = at(x, y + 1, z),
                 c110 = at(x + 1, y + 1, z), c001 = at(x, y, z + 1), c101 = at(x + 1, y, z + 1),
                 c011 = at(x, y + 1, z + 1), c111 = at(x + 1, y + 1, z + 1);
    const double c00 = c000 + (c100 - c000) * f.x(), c10 = c010 + (c110 - c010) * f.x();
    const double c01 = c001 + (c101 - c001) * f.x(), c11 = c011 + (c111 - c011) * f.x();
    const double c0 = c00 + (c10 - c00) * f.y(), c1 = c01 + (c11 - c01) * f.y();
    raw = c0 + (c1 - c0) * f.z();
    if (gradient) {
      const double dx0 = (c100 - c000) + (c110 - c010 - c100 + c000) * f.y();
      const double dx1 = (c101 - c001) + (c111 - c011 - c101 + c001) * f.y();
      *gradient = Eigen::Vector3d(dx0 + (dx1 - dx0) * f.z(),
                                  (c10 - c00) + (c11 - c10 - c01 + c00) * f.z(), c1 - c0) /
                  resolution;
    }
    if (lower) {
      const std::array<double, 8> value{c000, c100, c010, c110, c001, c101, c011, c111};
      double e = 0.0, best = -INFINITY;
      for (int corner = 0; corner < 8; ++corner) {
        const Eigen::Vector3d offset((corner & 1) ? 1.0 : 0.0, (corner & 2) ? 1.0 : 0.0,
                                     (corner & 4) ? 1.0 : 0.0);
        const Eigen::Vector3d w = (offset.array() > 0.5).select(f, Eigen::Vector3d::Ones() - f);
        const double away = (offset - f).norm() * resolution;  // |c_i − p|
        e += w.prod() * away;
        best = std::max(best, value[corner] - away);  // D(p) ≥ D(c_i) − |c_i − p|
      }
      *lower = std::max(best, raw - e);
    }
    return true;
  }
};

ScanDistanceField::ScanDistanceField(const std::vector<Eigen::Vector3f>& points_base,
                                     const ScanDistanceFieldSettings& settings,
                                     const std::atomic<bool>* cancel)
    : m_impl(std::make_unique<Impl>()) {
  Impl& impl = *m_impl;
  const auto start = std::chrono::steady_clock::now();
  const auto seconds = [&start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const auto cancelled = [cancel] { return cancel && cancel->load(std::memory_order_relaxed); };
  impl.settings = settings;
  impl.resolution = settings.resolution_m;
  impl.half_diagonal = std::sqrt(3.0) * 0.5 * settings.resolution_m;
  std::vector<Eigen::Vector3d> inside;
  inside.reserve(points_base.size());
  const double r2 = settings.region_radius_m * settings.region_radius_m;
  for (const Eigen::Vector3f& p : points_base)
    if (p.allFinite() && (p.cast<double>() - settings.region_centre).squaredNorm() <= r2)
      inside.push_back(p.cast<double>());
  impl.points = inside.size();
  if (inside.empty()) {
    impl.complete = true;
    return;
  }
  Eigen::Vector3d low = inside.front(), high = inside.front();
  for (const Eigen::Vector3d& p : inside) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  // Cell centres reach range + 2 cells beyond every point: outside them d > range. Cropped to
  // the box the queries come from, plus 2 cells for the trilinear stencil.
  const double pad = settings.range_m + 2.0 * impl.resolution;
  const Eigen::Vector3d crop =
      Eigen::Vector3d::Constant(std::min(settings.grid_radius_m + 2.0 * impl.resolution, 1e6));
  // The crop keeps the uncropped grid's lattice (its origin a whole number of cells on), so
  // the cells it keeps are the very same.
  const Eigen::Vector3d full_low = low.array() - pad;
  const Eigen::Vector3d skip =
      (((settings.region_centre - crop - full_low) / impl.resolution).array().ceil().max(0.0));
  const Eigen::Vector3d grid_low = full_low + skip * impl.resolution;
  const Eigen::Vector3d grid_high =
      (high.array() + pad).min((settings.region_centre + crop).array());
  if ((grid_high.array() <= grid_low.array()).any()) {
    impl.complete = true;  // no point near the queries' box: nothing within range of it
    return;
  }
  impl.origin = grid_low;
  impl.size = ((grid_high - grid_low) / impl.resolution).array().ceil().cast<int>() + 1;
  // A point off the grid goes onto its box: nearer every cell, so D stays ≤ d + h.
  const Eigen::Vector3i last = impl.size - Eigen::Vector3i::Ones();
  std::vector<Eigen::Vector3i> occupied;
  occupied.reserve(inside.size());
  for (const Eigen::Vector3d& p : inside)
    occupied.push_back(
        ((p - impl.origin) / impl.resolution).array().round().cast<int>().max(0).min(last.array()));
  std::sort(occupied.begin(), occupied.end(),
            [](const Eigen::Vector3i& a, const Eigen::Vector3i& b) { return a.z() < b.z(); });
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (const Eigen::Vector3d& p : inside) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(cloud);
  std::vector<int> index(1);
  std::vector<float> squared(1);
  impl.distance_m.resize(static_cast<std::size_t>(impl.size.prod()));
  const double h = impl.half_diagonal;
  const double range = settings.range_m - h;
  const double exact_r2 = crop.x() * crop.x();
  const std::size_t slice = static_cast<std::size_t>(impl.size.x()) * impl.size.y();
  // The EDT slab by slab along z (its memory, and a cancel between two slabs): a slab's cells
  // depend only on the points within range of it, so each one's EDT spans the slab and a
  // margin of range + 2 cells on either side; a slab with no point there holds range − h.
  const int range_cells = static_cast<int>(std::ceil(settings.range_m / impl.resolution));
  const int margin = range_cells + 2;
  for (int z0 = 0; z0 < impl.size.z(); z0 += kSlabCells) {
    if (cancelled()) {
      impl.distance_m.clear();
      return;
    }
    const int z1 = std::min(z0 + kSlabCells, impl.size.z());
    const int zb = std::max(0, z0 - margin), ze = std::min(impl.size.z(), z1 + margin);
    const auto first = std::lower_bound(occupied.begin(), occupied.end(), zb,
                                        [](const Eigen::Vector3i& c, int z) { return c.z() < z; });
    const auto end = std::lower_bound(first, occupied.end(), ze,
                                      [](const Eigen::Vector3i& c, int z) { return c.z() < z; });
    if (first == end) {
      std::fill(impl.distance_m.begin() + z0 * slice, impl.distance_m.begin() + z1 * slice,
                static_cast<float>(range));
      continue;
    }
    const auto edt_start = std::chrono::steady_clock::now();
    DynamicEDT3D edt(range_cells * range_cells);
    edt.initializeEmpty(impl.size.x(), impl.size.y(), ze - zb, true);
    for (auto c = first; c != end; ++c) edt.occupyCell(c->x(), c->y(), c->z() - zb);
    edt.update(true);
    impl.edt_s +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - edt_start).count();
    // v(c): the exact point distance within exact_band_m (a k-d tree's nearest point, seeded by
    // the EDT's band), D − h beyond it; both ≤ d(c), and v ≤ range − h. The exact distance only
    // within the queries' sphere (grid_radius_m): beyond it D − h, a lower bound too.
    std::size_t i = z0 * slice;
    for (int z = z0; z < z1; ++z) {
      if (cancelled()) {
        impl.distance_m.clear();
        return;
      }
      for (int y = 0; y < impl.size.y(); ++y)
        for (int x = 0; x < impl.size.x(); ++x) {
          const float cells = edt.getDistance(x, y, z - zb);
          const double edt_m = cells < 0.0f ? settings.range_m : cells * impl.resolution;
          double v = std::min(edt_m, settings.range_m) - h;
          if (edt_m - h <= settings.exact_band_m) {  // d ≤ D + h: maybe within the band
            const Eigen::Vector3d c = impl.origin + Eigen::Vector3d(x, y, z) * impl.resolution;
            if ((c - settings.region_centre).squaredNorm() <= exact_r2 &&
                tree.nearestKSearch(pcl::PointXYZ(c.x(), c.y(), c.z()), 1, index, squared) == 1) {
              v = std::sqrt(double(squared[0])) - kFloatMargin;
              ++impl.exact_cells;
            }
          }
          impl.distance_m[i++] = static_cast<float>(std::min(v, range));
        }
    }
  }
  impl.complete = true;
  impl.build_s = seconds();
}

ScanDistanceField::~ScanDistanceField() = default;

double ScanDistanceField::distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const {
  double raw = 0.0, lower = 0.0;
  if (!m_impl->interpolate(p, raw, gradient, &lower)) {
    if (gradient) gradient->setZero();
    return m_impl->outside(p);
  }
  return lower;
}

double ScanDistanceField::rawDistance(const Eigen::Vector3d& p) const {
  double raw = 0.0;
  if (!m_impl->interpolate(p, raw, nullptr, nullptr)) return m_impl->outside(p);
  return raw;
}

double ScanDistanceField::subtracted(const Eigen::Vector3d& p) const {
  return rawDistance(p) - distance(p);
}

const ScanDistanceFieldSettings& ScanDistanceField::settings() const { return m_impl->settings; }
std::size_t ScanDistanceField::points() const { return m_impl->points; }
Eigen::Vector3i ScanDistanceField::cells() const { return m_impl->size; }
double ScanDistanceField::buildSeconds() const { return m_impl->build_s; }
double ScanDistanceField::halfDiagonal() const { return m_impl->half_diagonal; }
std::size_t ScanDistanceField::exactCells() const { return m_impl->exact_cells; }
double ScanDistanceField::edtSeconds() const { return m_impl->edt_s; }
bool ScanDistanceField::complete() const { return m_impl->complete; }

}  // namespace hg
