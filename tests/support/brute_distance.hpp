#pragma once
/// Brute-force distances, the independent reference for the collision tests and benchmark:
/// point–triangle (Ericson, Real-Time Collision Detection §5.1.5), segment–segment (§5.1.9)
/// and triangle–triangle as the least of the six vertex–face and nine edge–edge distances
/// (exact for triangles that do not intersect). Header-only, no FCL.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "core/model/triangle_mesh.hpp"

namespace hg::test {

using V3 = Eigen::Vector3d;

inline double pointTriangleDistance(const V3& p, const V3& a, const V3& b, const V3& c) {
  const V3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const V3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + ab * (d1 / (d1 - d3)))).norm();
  const V3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + ac * (d2 / (d2 - d6)))).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).norm();
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

inline double segmentDistance(const V3& p1, const V3& q1, const V3& p2, const V3& q2) {
  const V3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  if (a <= 1e-18 && e <= 1e-18) return r.norm();
  if (a <= 1e-18) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= 1e-18) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom != 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p1 + d1 * s) - (p2 + d2 * t)).norm();
}

inline double triangleDistance(const std::array<V3, 3>& x, const std::array<V3, 3>& y) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    best = std::min(best, pointTriangleDistance(x[i], y[0], y[1], y[2]));
    best = std::min(best, pointTriangleDistance(y[i], x[0], x[1], x[2]));
    for (int j = 0; j < 3; ++j)
      best = std::min(best, segmentDistance(x[i], x[(i + 1) % 3], y[j], y[(j + 1) % 3]));
  }
  return best;
}

/// A mesh's triangles in double precision with their bounding spheres (for pruning).
struct BruteMesh {
  std::vector<std::array<V3, 3>> triangles;
  std::vector<V3> centres;
  std::vector<double> radii;
};

/// `mesh` mapped by T.
inline BruteMesh bruteMesh(const TriangleMesh& mesh,
                           const Eigen::Isometry3d& T = Eigen::Isometry3d::Identity()) {
  BruteMesh out;
  for (const auto& t : mesh.triangles) {
    std::array<V3, 3> tri;
    for (int k = 0; k < 3; ++k) tri[k] = T * mesh.vertices[t[k]].cast<double>();
    const V3 centre = (tri[0] + tri[1] + tri[2]) / 3.0;
    double radius = 0;
    for (const V3& v : tri) radius = std::max(radius, (v - centre).norm());
    out.triangles.push_back(tri);
    out.centres.push_back(centre);
    out.radii.push_back(radius);
  }
  return out;
}

/// Every triangle pair (pruned only by bounding spheres, which cannot change the minimum).
inline double meshDistance(const BruteMesh& a, const BruteMesh& b) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < a.triangles.size(); ++i)
    for (std::size_t j = 0; j < b.triangles.size(); ++j) {
      if ((a.centres[i] - b.centres[j]).norm() - a.radii[i] - b.radii[j] >= best) continue;
      best = std::min(best, triangleDistance(a.triangles[i], b.triangles[j]));
    }
  return best;
}

/// Every point against every triangle (pruned by the mesh's box and the triangles' bounding
/// spheres, which cannot change the minimum).
inline double pointsDistance(const std::vector<V3>& points, const BruteMesh& mesh) {
  double best = std::numeric_limits<double>::infinity();
  V3 lo = V3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& t : mesh.triangles)
    for (const V3& v : t) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
  for (const V3& p : points) {
    if ((p.cwiseMax(lo).cwiseMin(hi) - p).norm() >= best) continue;
    for (std::size_t j = 0; j < mesh.triangles.size(); ++j) {
      if ((p - mesh.centres[j]).norm() - mesh.radii[j] >= best) continue;
      const auto& t = mesh.triangles[j];
      best = std::min(best, pointTriangleDistance(p, t[0], t[1], t[2]));
    }
  }
  return best;
}

}  // namespace hg::test
