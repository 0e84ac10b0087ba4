#include "widgets/viewport/camera.hpp"

#include <algorithm>
#include <cmath>

namespace hg {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxPitch = kPi / 2;

}  // namespace

void OrbitCamera::setViewport(int width_px, int height_px) {
  m_width = std::max(1, width_px);
  m_height = std::max(1, height_px);
}

void OrbitCamera::orbit(double dx_px, double dy_px) {
  setOrientation(m_yaw - dx_px * 0.01, m_pitch + dy_px * 0.01);
}

void OrbitCamera::pan(double dx_px, double dy_px) {
  const double s = pixelSize(m_distance);
  m_target += (-dx_px * right() + dy_px * up()) * s;
}

void OrbitCamera::zoom(double steps) {
  m_distance = std::clamp(m_distance * std::pow(0.85, steps), 0.05, 500.0);
}

void OrbitCamera::zoomAt(double steps, double x_px, double y_px) {
  const Ray ray = rayThrough(x_px, y_px);
  // The ray's point at the target's depth (along forward) is the centre of the zoom.
  const double along = ray.direction.dot(forward());
  const Eigen::Vector3d pivot = ray.at(along > 1e-9 ? m_distance / along : m_distance);
  const double before = m_distance;
  zoom(steps);
  // Scaling the eye and the target about the pivot keeps the orientation and moves every point
  // of the ray (eye → pivot) along it, so they all stay under the pixel.
  const double scale = m_distance / before;
  m_target = pivot + (m_target - pivot) * scale;
}

void OrbitCamera::fit(const Eigen::Vector3d& center, double radius_m) {
  m_target = center;
  const double half_fov = std::min(std::atan(tanHalfFov() * std::min(1.0, aspect())), kPi / 2);
  m_distance = std::clamp(1.15 * std::max(radius_m, 0.05) / std::sin(half_fov), 0.1, 500.0);
}

void OrbitCamera::setPreset(ViewPreset preset) {
  switch (preset) {
    case ViewPreset::Front:
      setOrientation(0.0, 0.0);
      break;
    case ViewPreset::Side:
      setOrientation(-kPi / 2, 0.0);
      break;
    case ViewPreset::Top:
      setOrientation(0.0, kMaxPitch);
      break;
    case ViewPreset::Iso:
      setOrientation(-0.9, 0.45);
      break;
  }
}

void OrbitCamera::setOrientation(double yaw_rad, double pitch_rad) {
  m_yaw = std::remainder(yaw_rad, 2 * kPi);
  m_pitch = std::clamp(pitch_rad, -kMaxPitch, kMaxPitch);
}

void OrbitCamera::setView(const Eigen::Vector3d& target, double distance_m, double yaw_rad,
                          double pitch_rad) {
  m_target = target;
  m_distance = std::clamp(distance_m, 0.05, 500.0);
  setOrientation(yaw_rad, pitch_rad);
}

Eigen::Vector3d OrbitCamera::eye() const { return m_target - m_distance * forward(); }

Eigen::Vector3d OrbitCamera::forward() const {
  const double cp = std::cos(m_pitch);
  return -Eigen::Vector3d(cp * std::cos(m_yaw), cp * std::sin(m_yaw), std::sin(m_pitch));
}

// Defined from the yaw alone, so it stays valid when looking straight down.
Eigen::Vector3d OrbitCamera::right() const {
  return Eigen::Vector3d(-std::sin(m_yaw), std::cos(m_yaw), 0.0);
}

Eigen::Vector3d OrbitCamera::up() const { return right().cross(forward()); }

Eigen::Matrix4d OrbitCamera::view() const {
  Eigen::Matrix3d R_camera_world;
  R_camera_world.row(0) = right().transpose();
  R_camera_world.row(1) = up().transpose();
  R_camera_world.row(2) = -forward().transpose();
  Eigen::Matrix4d V = Eigen::Matrix4d::Identity();
  V.topLeftCorner<3, 3>() = R_camera_world;
  V.topRightCorner<3, 1>() = -R_camera_world * eye();
  return V;
}

Eigen::Matrix4d OrbitCamera::projection() const {
  const double near_m = std::clamp(m_distance * 0.01, 0.005, 1.0);
  const double far_m = m_distance * 20.0 + 50.0;
  const double f = 1.0 / tanHalfFov();
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = f / aspect();
  P(1, 1) = f;
  P(2, 2) = (far_m + near_m) / (near_m - far_m);
  P(2, 3) = 2.0 * far_m * near_m / (near_m - far_m);
  P(3, 2) = -1.0;
  return P;
}

Ray OrbitCamera::rayThrough(double x_px, double y_px) const {
  const double ndc_x = 2.0 * x_px / m_width - 1.0;
  const double ndc_y = 1.0 - 2.0 * y_px / m_height;
  const double t = tanHalfFov();
  Ray ray;
  ray.origin = eye();
  ray.direction = (forward() + ndc_x * t * aspect() * right() + ndc_y * t * up()).normalized();
  return ray;
}

Eigen::Vector3d OrbitCamera::project(const Eigen::Vector3d& p_world) const {
  const Eigen::Vector3d d = p_world - eye();
  const double depth = d.dot(forward());
  const double t = tanHalfFov();
  const double safe = std::abs(depth) < 1e-12 ? 1e-12 : depth;
  const double ndc_x = d.dot(right()) / (safe * t * aspect());
  const double ndc_y = d.dot(up()) / (safe * t);
  return {(ndc_x + 1.0) * 0.5 * m_width, (1.0 - ndc_y) * 0.5 * m_height, depth};
}

double OrbitCamera::pixelSize(double depth_m) const {
  return 2.0 * depth_m * tanHalfFov() / m_height;
}

double OrbitCamera::aspect() const { return static_cast<double>(m_width) / m_height; }

double OrbitCamera::tanHalfFov() const { return std::tan(m_fov_y / 2); }

}  // namespace hg
