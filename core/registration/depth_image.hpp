#pragma once
/// A software z-buffer: renders triangle meshes from a pinhole camera and answers "is this point
/// visible from the camera?". Used for the robot model's self-occlusion and for synthetic scans.

#include <Eigen/Geometry>
#include <vector>

#include "core/model/triangle_mesh.hpp"

namespace hg {

/// A pinhole camera looking along its z axis (x right, y down), principal point at the centre.
struct DepthCamera {
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
  int width_px = 256;
  int height_px = 256;
  double focal_px = 128.0;  ///< focal length in pixels (same for x and y)
  double near_m = 0.05;     ///< geometry closer than this is clipped

  /// A camera at `eye` looking at `target` (world up = z) whose square image spans `fov_rad`.
  static DepthCamera lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                            double fov_rad, int size_px);
};

/// The depth (camera z) of the nearest surface per pixel of a DepthCamera.
class DepthImage {
 public:
  explicit DepthImage(const DepthCamera& camera);

  /// Draws every triangle of `mesh` (given in the frame `T_world_mesh` maps to world).
  void render(const TriangleMesh& mesh,
              const Eigen::Isometry3d& T_world_mesh = Eigen::Isometry3d::Identity());
  /// True when `p_world` is in the image and no rendered surface lies more than `tolerance_m`
  /// in front of it.
  bool visible(const Eigen::Vector3f& p_world, float tolerance_m) const;
  /// True when `p_world` projects inside the image, in front of the near plane.
  bool inView(const Eigen::Vector3f& p_world) const;
  /// How far beyond `p_world`, along its ray, the rendered surface of its pixel lies: > 0 in
  /// free space, < 0 behind the surface; +inf where nothing was rendered, NaN outside the image.
  float distanceToSurface(const Eigen::Vector3f& p_world) const;
  const DepthCamera& camera() const { return m_camera; }

 private:
  void rasterize(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c);

  DepthCamera m_camera;
  Eigen::Matrix3f m_R_camera_world;
  Eigen::Vector3f m_t_camera_world;
  std::vector<float> m_depth;  ///< camera z per pixel, +inf where empty
};

/// Six 90° depth images around a point: line-of-sight visibility in every direction.
class CubeDepthImage {
 public:
  CubeDepthImage(const Eigen::Vector3d& eye, int face_px);
  void render(const TriangleMesh& mesh,
              const Eigen::Isometry3d& T_world_mesh = Eigen::Isometry3d::Identity());
  bool visible(const Eigen::Vector3f& p_world, float tolerance_m) const;
  /// DepthImage::distanceToSurface() in the face that holds `p_world`.
  float distanceToSurface(const Eigen::Vector3f& p_world) const;
  const Eigen::Vector3f& eye() const { return m_eye; }

 private:
  int faceOf(const Eigen::Vector3f& p_world) const;
  Eigen::Vector3f m_eye;
  std::vector<DepthImage> m_faces;  ///< +x, −x, +y, −y, +z, −z
};

}  // namespace hg
