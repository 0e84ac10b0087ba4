#include "widgets/viewport/picking.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hg {

std::optional<double> intersectMesh(const Ray& ray, const TriangleMesh& mesh,
                                    const Eigen::Affine3d& T_world_mesh) {
  // The ray in mesh coordinates; its direction is not renormalised, so t stays a world length.
  const Eigen::Affine3d T_mesh_world = T_world_mesh.inverse();
  const Eigen::Vector3f o = (T_mesh_world * ray.origin).cast<float>();
  const Eigen::Vector3f d = (T_mesh_world.linear() * ray.direction).cast<float>();
  float best = std::numeric_limits<float>::infinity();
  for (const auto& tri : mesh.triangles) {  // Möller–Trumbore
    const Eigen::Vector3f& v0 = mesh.vertices[tri[0]];
    const Eigen::Vector3f e1 = mesh.vertices[tri[1]] - v0;
    const Eigen::Vector3f e2 = mesh.vertices[tri[2]] - v0;
    const Eigen::Vector3f p = d.cross(e2);
    const float det = e1.dot(p);
    if (std::abs(det) < 1e-14f) continue;
    const float inv = 1.0f / det;
    const Eigen::Vector3f s = o - v0;
    const float u = s.dot(p) * inv;
    if (u < 0.0f || u > 1.0f) continue;
    const Eigen::Vector3f q = s.cross(e1);
    const float v = d.dot(q) * inv;
    if (v < 0.0f || u + v > 1.0f) continue;
    const float t = e2.dot(q) * inv;
    if (t > 0.0f && t < best) best = t;
  }
  if (!std::isfinite(best)) return std::nullopt;
  return static_cast<double>(best);
}

std::optional<double> intersectSphere(const Ray& ray, const Eigen::Vector3d& center,
                                      double radius) {
  const Eigen::Vector3d oc = ray.origin - center;
  const double b = oc.dot(ray.direction);
  const double c = oc.squaredNorm() - radius * radius;
  const double disc = b * b - c;
  if (disc < 0) return std::nullopt;
  const double root = std::sqrt(disc);
  const double t = -b - root > 0 ? -b - root : -b + root;
  if (t <= 0) return std::nullopt;
  return t;
}

std::optional<double> intersectPlane(const Ray& ray, const Eigen::Vector3d& point,
                                     const Eigen::Vector3d& normal) {
  const double denom = normal.dot(ray.direction);
  if (std::abs(denom) < 1e-9) return std::nullopt;
  const double t = normal.dot(point - ray.origin) / denom;
  if (t <= 0) return std::nullopt;
  return t;
}

std::optional<double> intersectRing(const Ray& ray, const Eigen::Vector3d& center,
                                    const Eigen::Vector3d& axis, double radius, double tolerance) {
  const auto t = intersectPlane(ray, center, axis);
  if (!t) return std::nullopt;
  const double r = (ray.at(*t) - center).norm();
  if (std::abs(r - radius) > tolerance) return std::nullopt;
  return t;
}

std::optional<double> intersectSegment(const Ray& ray, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, double tolerance) {
  const Eigen::Vector3d u = ray.direction;
  const Eigen::Vector3d v = b - a;
  const Eigen::Vector3d w = ray.origin - a;
  const double uv = u.dot(v), vv = v.squaredNorm(), uw = u.dot(w), vw = v.dot(w);
  const double denom = vv - uv * uv;                        // u is unit
  double s = denom > 1e-12 ? (vw - uv * uw) / denom : 0.0;  // along the segment, [0, 1]
  s = std::clamp(s, 0.0, 1.0);
  const double t = std::max(0.0, (a + s * v - ray.origin).dot(u));
  if ((ray.at(t) - (a + s * v)).norm() > tolerance || t <= 0) return std::nullopt;
  return t;
}

RobotPick pickRobot(const RobotModel& model, const KinematicModel& kinematics,
                    const std::vector<Eigen::Isometry3d>& T_base_link,
                    const Eigen::Affine3d& T_world_display, const Ray& ray) {
  RobotPick pick;
  double best = std::numeric_limits<double>::infinity();
  for (const Link& link : model.links) {
    const int frame = kinematics.frameIndex(link.name);
    if (frame < 0 || frame >= static_cast<int>(T_base_link.size())) continue;
    for (const LinkGeometry& geometry : link.visuals) {
      const Eigen::Affine3d T_world_geometry =
          T_world_display * T_base_link[frame] * geometry.T_link_geometry;
      const auto t = intersectMesh(ray, geometry.mesh, T_world_geometry);
      if (t && *t < best) {
        best = *t;
        pick.frame = frame;
      }
    }
  }
  if (pick.frame >= 0) {
    pick.t = best;
    pick.point = ray.at(best);
  }
  return pick;
}

}  // namespace hg
