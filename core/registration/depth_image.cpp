#include "core/registration/depth_image.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hg {

DepthCamera DepthCamera::lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                                double fov_rad, int size_px) {
  DepthCamera camera;
  Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  if (std::abs(z.dot(up)) > 0.99) up = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d x = z.cross(up).normalized();  // right
  const Eigen::Vector3d y = z.cross(x);                // down
  camera.T_world_camera.linear() << x, y, z;
  camera.T_world_camera.translation() = eye;
  camera.width_px = camera.height_px = size_px;
  camera.focal_px = 0.5 * size_px / std::tan(0.5 * std::clamp(fov_rad, 0.01, 3.0));
  return camera;
}

DepthImage::DepthImage(const DepthCamera& camera)
    : m_camera(camera),
      m_R_camera_world(camera.T_world_camera.linear().transpose().cast<float>()),
      m_t_camera_world(
          (-camera.T_world_camera.linear().transpose() * camera.T_world_camera.translation())
              .cast<float>()),
      m_depth(
          static_cast<std::size_t>(camera.width_px) * static_cast<std::size_t>(camera.height_px),
          std::numeric_limits<float>::infinity()) {}

void DepthImage::render(const TriangleMesh& mesh, const Eigen::Isometry3d& T_world_mesh) {
  const Eigen::Isometry3d T = m_camera.T_world_camera.inverse() * T_world_mesh;
  std::vector<Eigen::Vector3d> v(mesh.vertices.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = T * mesh.vertices[i].cast<double>();
  const double near = m_camera.near_m;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d* p[3] = {&v[t[0]], &v[t[1]], &v[t[2]]};
    const int in_front = ((*p[0]).z() >= near) + ((*p[1]).z() >= near) + ((*p[2]).z() >= near);
    if (in_front == 3) {
      rasterize(*p[0], *p[1], *p[2]);
    } else if (in_front > 0) {
      // Clip the triangle against the near plane (Sutherland–Hodgman, one plane).
      Eigen::Vector3d poly[4];
      int count = 0;
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d& a = *p[k];
        const Eigen::Vector3d& b = *p[(k + 1) % 3];
        const bool a_in = a.z() >= near, b_in = b.z() >= near;
        if (a_in) poly[count++] = a;
        if (a_in != b_in) poly[count++] = a + (b - a) * ((near - a.z()) / (b.z() - a.z()));
      }
      for (int k = 1; k + 1 < count; ++k) rasterize(poly[0], poly[k], poly[k + 1]);
    }
  }
}

void DepthImage::rasterize(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                           const Eigen::Vector3d& c) {
  const double f = m_camera.focal_px;
  const double cx = 0.5 * m_camera.width_px, cy = 0.5 * m_camera.height_px;
  const Eigen::Vector2d pa(f * a.x() / a.z() + cx, f * a.y() / a.z() + cy);
  const Eigen::Vector2d pb(f * b.x() / b.z() + cx, f * b.y() / b.z() + cy);
  const Eigen::Vector2d pc(f * c.x() / c.z() + cx, f * c.y() / c.z() + cy);
  const double area = (pb - pa).x() * (pc - pa).y() - (pb - pa).y() * (pc - pa).x();
  if (std::abs(area) < 1e-12) return;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min({pa.x(), pb.x(), pc.x()}))));
  const int x1 = std::min(m_camera.width_px - 1,
                          static_cast<int>(std::ceil(std::max({pa.x(), pb.x(), pc.x()}))));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min({pa.y(), pb.y(), pc.y()}))));
  const int y1 = std::min(m_camera.height_px - 1,
                          static_cast<int>(std::ceil(std::max({pa.y(), pb.y(), pc.y()}))));
  if (x0 > x1 || y0 > y1) return;
  const double inv_area = 1.0 / area;
  const double wa = 1.0 / a.z(), wb = 1.0 / b.z(), wc = 1.0 / c.z();
  for (int y = y0; y <= y1; ++y) {
    const double py = y + 0.5;
    for (int x = x0; x <= x1; ++x) {
      const double px = x + 0.5;
      // Barycentric coordinates in screen space; 1/z interpolates linearly there.
      const double l0 = ((pb.x() - px) * (pc.y() - py) - (pb.y() - py) * (pc.x() - px)) * inv_area;
      const double l1 = ((pc.x() - px) * (pa.y() - py) - (pc.y() - py) * (pa.x() - px)) * inv_area;
      const double l2 = 1.0 - l0 - l1;
      if (l0 < 0.0 || l1 < 0.0 || l2 < 0.0) continue;
      const double w = l0 * wa + l1 * wb + l2 * wc;
      float& depth = m_depth[static_cast<std::size_t>(y) * m_camera.width_px + x];
      depth = std::min(depth, static_cast<float>(1.0 / w));
    }
  }
}

bool DepthImage::inView(const Eigen::Vector3f& p_world) const {
  const Eigen::Vector3f p = m_R_camera_world * p_world + m_t_camera_world;
  if (p.z() < m_camera.near_m) return false;
  const float f = static_cast<float>(m_camera.focal_px);
  const float u = f * p.x() / p.z() + 0.5f * m_camera.width_px;
  const float v = f * p.y() / p.z() + 0.5f * m_camera.height_px;
  return u >= 0.0f && v >= 0.0f && u < m_camera.width_px && v < m_camera.height_px;
}

bool DepthImage::visible(const Eigen::Vector3f& p_world, float tolerance_m) const {
  const Eigen::Vector3f p = m_R_camera_world * p_world + m_t_camera_world;
  if (p.z() < m_camera.near_m) return false;
  const float f = static_cast<float>(m_camera.focal_px);
  const int u = static_cast<int>(std::floor(f * p.x() / p.z() + 0.5f * m_camera.width_px));
  const int v = static_cast<int>(std::floor(f * p.y() / p.z() + 0.5f * m_camera.height_px));
  if (u < 0 || v < 0 || u >= m_camera.width_px || v >= m_camera.height_px) return false;
  // Three pixel footprints of slack on top: surfaces seen at a slant change depth within a pixel.
  const float slack = tolerance_m + 3.0f * p.z() / f;
  return p.z() <= m_depth[static_cast<std::size_t>(v) * m_camera.width_px + u] + slack;
}

float DepthImage::distanceToSurface(const Eigen::Vector3f& p_world) const {
  const Eigen::Vector3f p = m_R_camera_world * p_world + m_t_camera_world;
  if (p.z() < m_camera.near_m) return std::nanf("");
  const float f = static_cast<float>(m_camera.focal_px);
  const int u = static_cast<int>(std::floor(f * p.x() / p.z() + 0.5f * m_camera.width_px));
  const int v = static_cast<int>(std::floor(f * p.y() / p.z() + 0.5f * m_camera.height_px));
  if (u < 0 || v < 0 || u >= m_camera.width_px || v >= m_camera.height_px) return std::nanf("");
  const float depth = m_depth[static_cast<std::size_t>(v) * m_camera.width_px + u];
  return (depth - p.z()) * p.norm() / p.z();  // camera z → along the ray
}

CubeDepthImage::CubeDepthImage(const Eigen::Vector3d& eye, int face_px) : m_eye(eye.cast<float>()) {
  const Eigen::Vector3d dirs[6] = {Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX(),
                                   Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitY(),
                                   Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ()};
  for (const auto& d : dirs) {
    // A little wider than 90° so that points on a face boundary land inside one image.
    m_faces.emplace_back(DepthCamera::lookAt(eye, eye + d, 0.5 * M_PI + 0.02, face_px));
  }
}

void CubeDepthImage::render(const TriangleMesh& mesh, const Eigen::Isometry3d& T_world_mesh) {
  for (auto& face : m_faces) face.render(mesh, T_world_mesh);
}

int CubeDepthImage::faceOf(const Eigen::Vector3f& p_world) const {
  const Eigen::Vector3f d = p_world - m_eye;
  int axis = 0;
  d.cwiseAbs().maxCoeff(&axis);
  return 2 * axis + (d[axis] < 0.0f ? 1 : 0);
}

bool CubeDepthImage::visible(const Eigen::Vector3f& p_world, float tolerance_m) const {
  return m_faces[faceOf(p_world)].visible(p_world, tolerance_m);
}

float CubeDepthImage::distanceToSurface(const Eigen::Vector3f& p_world) const {
  return m_faces[faceOf(p_world)].distanceToSurface(p_world);
}

}  // namespace hg
