#include "core/registration/registration_metrics.hpp"

#include <algorithm>
#include <cmath>

namespace hg::registration_detail {

/// Inlier share of `model` (base frame) posed by T: points with a scene point within `inlier_m`.
double fitnessOf(const PointCloud& model, const KdTree& scene, const Eigen::Isometry3d& T,
                 double inlier_m) {
  if (model.empty()) return 0.0;
  const Eigen::Matrix3f R = T.linear().cast<float>();
  const Eigen::Vector3f t = T.translation().cast<float>();
  const float limit = static_cast<float>(inlier_m * inlier_m);
  std::size_t inliers = 0;
  for (const auto& p : model.points)
    if (scene.nearest(R * p + t, limit).index >= 0) ++inliers;
  return static_cast<double>(inliers) / static_cast<double>(model.size());
}

/// Scene points within the posed model's bounding sphere (plus `margin_m`).
std::vector<Eigen::Vector3f> sceneNear(const PointCloud& scene, const Model& model,
                                       const Eigen::Isometry3d& T, double margin_m) {
  std::vector<Eigen::Vector3f> out;
  const Eigen::Vector3f c = (T * model.centre).cast<float>();
  const float r = static_cast<float>(model.half_diagonal + margin_m);
  for (const auto& p : scene.points)
    if ((p - c).squaredNorm() <= r * r) out.push_back(p);
  return out;
}

/// The points farther than `band_m` from every plane.
namespace {

bool onAnyPlane(const Eigen::Vector3f& p, const std::vector<Eigen::Vector4d>& planes,
                double band_m) {
  for (const auto& plane : planes)
    if (std::abs(plane.head<3>().dot(p.cast<double>()) + plane[3]) < band_m) return true;
  return false;
}

}  // namespace

std::vector<Eigen::Vector3f> offPlanes(const std::vector<Eigen::Vector3f>& points,
                                       const std::vector<Eigen::Vector4d>& planes, double band_m) {
  std::vector<Eigen::Vector3f> out;
  for (const auto& p : points)
    if (!onAnyPlane(p, planes, band_m)) out.push_back(p);
  return out;
}

std::vector<Eigen::Vector3f> offLargePlanes(const std::vector<Eigen::Vector3f>& points,
                                            const std::vector<Eigen::Vector4d>& planes,
                                            const KdTree& rest, double band_m, double near_rest_m) {
  std::vector<Eigen::Vector3f> out;
  const float near2 = static_cast<float>(near_rest_m * near_rest_m);
  for (const auto& p : points)
    if (!onAnyPlane(p, planes, band_m) || rest.nearest(p, near2).index >= 0) out.push_back(p);
  return out;
}

/// How well the scene explains the posed model: every scan point whose nearest model sample is
/// within 3 cm adds 1 − (r / 2.5 cm)² for its distance r to that sample's tangent plane.
double supportOf(const std::vector<Eigen::Vector3f>& scene, const PointCloud& model,
                 const KdTree& model_tree, const Eigen::Isometry3d& T) {
  const Eigen::Matrix3f Rt = T.linear().cast<float>().transpose();
  const Eigen::Vector3f t = T.translation().cast<float>();
  constexpr float near2 = 0.03f * 0.03f, band = 0.025f;
  double sum = 0.0;
  for (const auto& q : scene) {
    const Eigen::Vector3f local = Rt * (q - t);
    const KdTree::Neighbor nb = model_tree.nearest(local, near2);
    if (nb.index < 0) continue;
    const float r = model.normals[nb.index].dot(local - model.points[nb.index]) / band;
    if (r * r < 1.0f) sum += 1.0 - r * r;
  }
  return sum;
}

/// Closest-point RMS from the scene to the model surface: for every scene point whose nearest
/// model sample lies within `inlier_m`, its distance to that sample's tangent plane.
double surfaceRms(const std::vector<Eigen::Vector3f>& scene, const PointCloud& model,
                  const KdTree& model_tree, const Eigen::Isometry3d& T, double inlier_m) {
  const Eigen::Matrix3f Rt = T.linear().cast<float>().transpose();
  const Eigen::Vector3f t = T.translation().cast<float>();
  const float limit = static_cast<float>(inlier_m * inlier_m);
  double sum = 0.0;
  std::size_t count = 0;
  for (const auto& q : scene) {
    const Eigen::Vector3f local = Rt * (q - t);
    const KdTree::Neighbor nb = model_tree.nearest(local, limit);
    if (nb.index < 0) continue;
    const double r = model.normals[nb.index].dot(local - model.points[nb.index]);
    sum += r * r;
    ++count;
  }
  return count ? std::sqrt(sum / static_cast<double>(count)) : 0.0;
}

double rotationAngle(const Eigen::Matrix3d& R) {
  return std::acos(std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0));
}

double explainedShare(const PointCloud& scene, const Model& model, const KdTree& model_tree,
                      const Eigen::Isometry3d& T) {
  const Eigen::Matrix3f Rt = T.linear().cast<float>().transpose();
  const Eigen::Vector3f t = T.translation().cast<float>();
  std::size_t on = 0, off = 0, beyond = 0;
  for (const auto& q : sceneNear(scene, model, T, 0.1)) {
    const Eigen::Vector3f local = Rt * (q - t);
    const KdTree::Neighbor nb = model_tree.nearest(local, 0.095f * 0.095f);
    if (nb.index < 0) continue;
    const float r = model.samples.normals[nb.index].dot(local - model.samples.points[nb.index]);
    if (nb.distance2 < 0.025f * 0.025f && std::abs(r) < 0.02f)
      ++on;
    else if (nb.distance2 < 0.06f * 0.06f)
      ++off;
    else
      ++beyond;
  }
  const double background = static_cast<double>(beyond) / 7.0;  // per cm of shell
  const double signal = std::max(0.0, static_cast<double>(on) - 4.0 * background);
  const double misfit = std::max(0.0, static_cast<double>(off) - 8.0 * background);
  return signal > 0.0 ? signal / (static_cast<double>(on) + misfit) : 0.0;
}

bool samePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double metres, double rad) {
  return (a.translation() - b.translation()).norm() < metres &&
         rotationAngle(a.linear().transpose() * b.linear()) < rad;
}

}  // namespace hg::registration_detail
