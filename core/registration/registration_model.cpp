#include "core/registration/registration_model.hpp"

#include <cmath>
#include <limits>

#include "core/registration/cloud_ops.hpp"
#include "core/registration/depth_image.hpp"
#include "core/registration/robot_surface.hpp"
#include "core/registration/surface_sampling.hpp"

namespace hg::registration_detail {

std::shared_ptr<const DepthImage> SelfOcclusionMemo::find(const Eigen::Vector3d& head_base) const {
  const std::lock_guard lock(m_mutex);
  for (const auto& [head, image] : m_images)
    if (head == head_base) return image;
  return nullptr;
}

void SelfOcclusionMemo::store(const Eigen::Vector3d& head_base,
                              std::shared_ptr<const DepthImage> depth) {
  const std::lock_guard lock(m_mutex);
  if (m_images.size() < kKept) {
    m_images.emplace_back(head_base, std::move(depth));
    return;
  }
  m_images[m_next] = {head_base, std::move(depth)};
  m_next = (m_next + 1) % kKept;
}

Model buildModel(const RobotModel& robot, const KinematicModel& kinematics,
                 const Eigen::VectorXd& q, const RegistrationSettings& settings,
                 std::size_t samples) {
  return buildModel(posedRobotMesh(robot, kinematics, q, settings.geometry),
                    posedRobotMesh(robot, kinematics, q, RobotGeometry::Collision), settings,
                    samples);
}

Model buildModel(const TriangleMesh& surface, const TriangleMesh& collision,
                 const RegistrationSettings& settings, std::size_t samples) {
  Model model;
  model.occluder = collision.empty() ? surface : collision;
  SurfaceSamplingSettings sampling;
  sampling.samples = samples;
  sampling.seed = settings.seed * 7919 + 17;
  const PointCloud all = sampleSurface(surface, sampling);
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max()), hi = -lo;
  for (const auto& v : surface.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
    model.radius = std::max(model.radius, static_cast<double>(v.norm()));
  }
  if (surface.vertices.empty()) return model;
  model.centre = (0.5f * (lo + hi)).cast<double>();
  model.half_diagonal = 0.5 * static_cast<double>((hi - lo).norm());
  // Meshes made of interpenetrating shells have faces inside the body: keep only the samples
  // that some viewpoint around the robot can see (10 directions: the cube's faces and its upper
  // corners).
  std::vector<char> exterior(all.size(), 0);
  for (int k = 0; k < 10; ++k) {
    Eigen::Vector3d dir =
        k < 6 ? Eigen::Vector3d(Eigen::Vector3d::Unit(k / 2) * (k % 2 ? -1.0 : 1.0))
              : Eigen::Vector3d((k - 6) & 1 ? -1 : 1, (k - 6) & 2 ? -1 : 1, 1).normalized();
    const double distance = model.half_diagonal + 2.0;
    const Eigen::Vector3d eye = model.centre + distance * dir;
    const double fov = 2.0 * std::atan2(1.1 * model.half_diagonal, distance);
    DepthImage depth(DepthCamera::lookAt(eye, model.centre, fov, 128));
    depth.render(model.occluder);
    const Eigen::Vector3f e = eye.cast<float>();
    for (std::size_t i = 0; i < all.size(); ++i)
      if (!exterior[i] && all.normals[i].dot(e - all.points[i]) > 0.0f)
        exterior[i] = depth.visible(all.points[i], 0.01f);
  }
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (!exterior[i]) continue;
    model.samples.points.push_back(all.points[i]);
    model.samples.normals.push_back(all.normals[i]);
  }
  const double voxels[3] = {0.08, 0.04, 0.02};
  for (int k = 0; k < 3; ++k) model.levels[k] = voxelDownsample(model.samples, voxels[k]);
  return model;
}

/// Which model samples the headset at `head_base` (base frame) could see: facing it and not
/// hidden by the robot itself.
std::vector<char> visibleFrom(const Model& model, const PointCloud& points,
                              const Eigen::Vector3d& head_base) {
  std::shared_ptr<const DepthImage> image = model.self_occlusion->find(head_base);
  if (!image) {
    const double distance = (head_base - model.centre).norm();
    const double fov = 2.0 * std::atan2(1.1 * model.half_diagonal, std::max(distance, 1e-3));
    auto rendered = std::make_shared<DepthImage>(
        DepthCamera::lookAt(head_base, model.centre, std::min(fov, 2.6), 160));
    rendered->render(model.occluder);
    model.self_occlusion->store(head_base, rendered);
    image = std::move(rendered);
  }
  const DepthImage& depth = *image;
  const Eigen::Vector3f head = head_base.cast<float>();
  std::vector<char> mask(points.size(), 0);
  for (std::size_t i = 0; i < mask.size(); ++i) {
    const Eigen::Vector3f& p = points.points[i];
    if (points.normals[i].dot(head - p) <= 0.0f) continue;
    mask[i] = depth.visible(p, 0.015f);
  }
  return mask;
}

std::vector<char> visibleFrom(const Model& model, const Eigen::Vector3d& head_base) {
  return visibleFrom(model, model.samples, head_base);
}

/// Facing the headset only (no occlusion test): cheap enough for every yaw of the search.
std::vector<char> facing(const PointCloud& cloud, const Eigen::Vector3d& head_base) {
  std::vector<char> mask(cloud.size(), 0);
  const Eigen::Vector3f head = head_base.cast<float>();
  for (std::size_t i = 0; i < cloud.size(); ++i)
    mask[i] = cloud.normals[i].dot(head - cloud.points[i]) > 0.0f;
  return mask;
}

PointCloud select(const PointCloud& cloud, const std::vector<char>& mask) {
  PointCloud out;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!mask.empty() && !mask[i]) continue;
    out.points.push_back(cloud.points[i]);
    if (cloud.hasNormals()) out.normals.push_back(cloud.normals[i]);
  }
  return out;
}

/// At most `cap` points, evenly strided (deterministic).
std::vector<Eigen::Vector3f> capped(const std::vector<Eigen::Vector3f>& points, std::size_t cap) {
  if (points.size() <= cap || cap == 0) return points;
  std::vector<Eigen::Vector3f> out;
  const double step = static_cast<double>(points.size()) / static_cast<double>(cap);
  for (std::size_t k = 0; k < cap; ++k)
    out.push_back(points[static_cast<std::size_t>(static_cast<double>(k) * step)]);
  return out;
}

/// At most `cap` points, evenly strided (deterministic); normals keep their points.
PointCloud capped(const PointCloud& cloud, std::size_t cap) {
  PointCloud out;
  out.points = capped(cloud.points, cap);
  if (cloud.hasNormals()) out.normals = capped(cloud.normals, cap);
  return out;
}

}  // namespace hg::registration_detail
