#pragma once
/// The viewport's orbit camera: a target point, a distance and two angles about the world z axis
/// (the world frame is z up). Pure math without GL, so picking, rendering and tests share one
/// projection. Pixels are logical widget pixels with the origin at the top left.

#include <Eigen/Geometry>

namespace hg {

/// A half-line in the world frame.
struct Ray {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  ///< unit

  Eigen::Vector3d at(double t) const { return origin + t * direction; }
};

/// Standard views: front looks along −x (the KR 5 faces +x), side along +y, top along −z.
enum class ViewPreset { Front, Side, Top, Iso };

class OrbitCamera {
 public:
  /// Widget size in logical pixels.
  void setViewport(int width_px, int height_px);
  /// Rotates about the target by a mouse motion in pixels.
  void orbit(double dx_px, double dy_px);
  /// Moves the target so the scene follows a mouse motion in pixels.
  void pan(double dx_px, double dy_px);
  /// Wheel steps: positive moves closer.
  void zoom(double steps);
  /// Zooms by wheel steps towards the point under a pixel: the view scales about the point where
  /// that pixel's ray meets the target's depth, so every world point on the ray stays under it.
  void zoomAt(double steps, double x_px, double y_px);
  /// Frames a sphere (world frame) with a margin.
  void fit(const Eigen::Vector3d& center, double radius_m);
  /// Keeps target and distance, sets the angles of a standard view.
  void setPreset(ViewPreset preset);
  void setOrientation(double yaw_rad, double pitch_rad);
  /// A saved view: the target, the eye's distance (clamped to the zoom's 0.05 ... 500 m) and
  /// the angles (as setOrientation()).
  void setView(const Eigen::Vector3d& target, double distance_m, double yaw_rad, double pitch_rad);

  Eigen::Vector3d eye() const;
  /// Unit vectors of the camera in the world frame.
  Eigen::Vector3d forward() const;
  Eigen::Vector3d right() const;
  Eigen::Vector3d up() const;
  /// World → camera (OpenGL convention: the camera looks along −z).
  Eigen::Matrix4d view() const;
  /// Camera → clip space.
  Eigen::Matrix4d projection() const;
  /// The world ray through a pixel.
  Ray rayThrough(double x_px, double y_px) const;
  /// World point → (x_px, y_px, depth along forward in metres).
  Eigen::Vector3d project(const Eigen::Vector3d& p_world) const;
  /// World size of one pixel at `depth_m` in front of the camera.
  double pixelSize(double depth_m) const;

  const Eigen::Vector3d& target() const { return m_target; }
  double distance() const { return m_distance; }
  double yaw() const { return m_yaw; }
  double pitch() const { return m_pitch; }
  int width() const { return m_width; }
  int height() const { return m_height; }

 private:
  double aspect() const;
  double tanHalfFov() const;

  Eigen::Vector3d m_target{0.3, 0.0, 0.5};
  double m_distance = 3.0;        ///< m
  double m_yaw = -0.9;            ///< rad, eye direction about world z (0: eye on +x)
  double m_pitch = 0.45;          ///< rad, elevation of the eye
  double m_fov_y = 0.7853981634;  ///< rad, vertical field of view
  int m_width = 800, m_height = 600;
};

}  // namespace hg
