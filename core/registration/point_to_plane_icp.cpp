#include "core/registration/point_to_plane_icp.hpp"

#include <algorithm>
#include <cmath>

namespace hg {

IcpResult pointToPlaneIcp(const IcpProblem& problem, const Eigen::Isometry3d& guess,
                          const IcpSettings& settings) {
  IcpResult result;
  result.T_scene_model = guess;
  const bool from_model = settings.pairing == IcpPairing::ModelToScene;
  if (!problem.model || !problem.scene || problem.model->empty() || !problem.model->hasNormals() ||
      problem.scene->empty())
    return result;
  if ((from_model && (!problem.scene_tree || problem.scene_tree->empty())) ||
      (!from_model && (!problem.model_tree || problem.model_tree->empty())))
    return result;
  const PointCloud& model = *problem.model;
  const std::vector<Eigen::Vector3f>& scene = *problem.scene;
  const std::size_t n = from_model ? model.size() : scene.size();
  struct Pair {
    Eigen::Vector3f q;  ///< scene point
    Eigen::Vector3f n;  ///< model normal, scene frame
    float r;            ///< point-to-plane residual n·(p − q)
    float d2;           ///< squared distance
  };
  std::vector<Pair> pairs;
  pairs.reserve(n);
  std::vector<float> d2s;
  d2s.reserve(n);
  // Each point's partner of the previous iteration starts its next search (the same pairs,
  // found sooner).
  std::vector<int> partner(n, -1);
  const float max_d2 =
      static_cast<float>(settings.max_correspondence_m * settings.max_correspondence_m);
  const double k2 = settings.kernel_scale_m * settings.kernel_scale_m;
  Eigen::Isometry3d T = guess;
  for (int iteration = 0; iteration < settings.max_iterations; ++iteration) {
    if (problem.progress &&
        !problem.progress->update("icp", static_cast<std::size_t>(iteration),
                                  static_cast<std::size_t>(settings.max_iterations))) {
      result.cancelled = true;
      break;
    }
    const Eigen::Matrix3f R = T.linear().cast<float>();
    const Eigen::Vector3f t = T.translation().cast<float>();
    pairs.clear();
    d2s.clear();
    if (from_model) {
      for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector3f p = R * model.points[i] + t;
        const KdTree::Neighbor nb = problem.scene_tree->nearest(p, max_d2, partner[i]);
        partner[i] = nb.index;
        if (nb.index < 0) continue;
        const Eigen::Vector3f& q = scene[nb.index];
        const Eigen::Vector3f nn = R * model.normals[i];
        pairs.push_back({q, nn, nn.dot(p - q), nb.distance2});
        d2s.push_back(nb.distance2);
      }
    } else {
      const Eigen::Matrix3f Rt = R.transpose();
      for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector3f& q = scene[i];
        const KdTree::Neighbor nb = problem.model_tree->nearest(Rt * (q - t), max_d2, partner[i]);
        partner[i] = nb.index;
        if (nb.index < 0) continue;
        const Eigen::Vector3f p = R * model.points[nb.index] + t;
        const Eigen::Vector3f nn = R * model.normals[nb.index];
        pairs.push_back({q, nn, nn.dot(p - q), nb.distance2});
        d2s.push_back(nb.distance2);
      }
    }
    result.correspondences = static_cast<int>(pairs.size());
    if (pairs.size() < 6) break;
    // Trimming: keep the closest (1 − trim) share of the pairs.
    float limit = max_d2;
    if (settings.trim_fraction > 0.0) {
      const auto keep = static_cast<std::size_t>(
          std::ceil((1.0 - settings.trim_fraction) * static_cast<double>(d2s.size())));
      if (keep > 0 && keep < d2s.size()) {
        std::nth_element(d2s.begin(), d2s.begin() + static_cast<long>(keep - 1), d2s.end());
        limit = d2s[keep - 1];
      }
    }
    // Gauss–Newton on the left perturbation T ← exp(ξ) T, ξ = (ω, v): with the model normal n
    // rotating along, ∂r/∂ω = q × n and ∂r/∂v = n. Planar: ω = θ·up, ∂r/∂θ = (q × n)·up.
    Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    const Eigen::Vector3d up = settings.up.normalized();
    double sum_r2 = 0.0, sum_w = 0.0;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    int used = 0;
    for (const Pair& pair : pairs) {
      if (pair.d2 > limit) continue;
      centroid += pair.q.cast<double>();
      const double r = pair.r;
      const double w = k2 / (k2 + r * r);
      const double weight = w * w;  // Geman–McClure
      Eigen::Matrix<double, 6, 1> J;
      const Eigen::Vector3d qxn = pair.q.cast<double>().cross(pair.n.cast<double>());
      if (settings.planar)
        J << qxn.dot(up), 0.0, 0.0, pair.n.cast<double>();
      else
        J << qxn, pair.n.cast<double>();
      H.noalias() += weight * J * J.transpose();
      g.noalias() += weight * r * J;
      sum_r2 += weight * r * r;
      sum_w += weight;
      ++used;
    }
    result.correspondences = used;
    result.residual_rms_m = sum_w > 0.0 ? std::sqrt(sum_r2 / sum_w) : 0.0;
    result.residual_history_m.push_back(result.residual_rms_m);
    if (used < 6) break;
    result.information = H;
    if (settings.planar) H(1, 1) = H(2, 2) = 1.0;
    H.diagonal().array() += 1e-9 * (H.trace() / 6.0 + 1e-12);
    const Eigen::Matrix<double, 6, 1> xi = H.ldlt().solve(-g);
    if (!xi.allFinite()) break;
    const Eigen::Vector3d omega =
        settings.planar ? Eigen::Vector3d(xi[0] * up) : Eigen::Vector3d(xi.head<3>());
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    const double angle = omega.norm();
    if (angle > 1e-12) step.linear() = Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix();
    step.translation() = xi.tail<3>();
    T = step * T;
    result.iterations = iteration + 1;
    // The step measured where the data is: how far it moves the paired points' centroid (v is
    // the motion of the scene origin, which may lie metres away).
    centroid /= static_cast<double>(used);
    const double moved = (step * centroid - centroid).norm();
    if (moved < settings.min_step_m && angle < settings.min_step_rad) {
      result.converged = true;
      break;
    }
  }
  // Keep the rotation orthonormal after many small updates.
  const Eigen::Quaterniond unit(T.linear());
  T.linear() = unit.normalized().toRotationMatrix();
  result.T_scene_model = T;
  return result;
}

}  // namespace hg
