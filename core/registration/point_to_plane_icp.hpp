#pragma once
/// Our fine alignment: point-to-plane ICP (model normals) with a Geman–McClure kernel and trimmed
/// correspondences, model points searched in the scene's k-d tree.

#include <Eigen/Geometry>
#include <vector>

#include "core/registration/kd_tree.hpp"
#include "core/registration/point_cloud.hpp"

namespace hg {

struct IcpSettings {
  double max_correspondence_m = 0.05;  ///< pairs further apart are ignored
  double kernel_scale_m = 0.01;        ///< Geman–McClure scale of the point-to-plane residual
  double trim_fraction = 0.1;          ///< share of the farthest pairs dropped each iteration
  int max_iterations = 30;
  double min_step_m = 1e-5;    ///< converged when the translation step is below this…
  double min_step_rad = 1e-5;  ///< …and the rotation step below this
  bool planar = false;         ///< 4 DoF: only x, y, z and the yaw about world z
};

struct IcpResult {
  Eigen::Isometry3d T_scene_model = Eigen::Isometry3d::Identity();
  int iterations = 0;
  bool converged = false;
  int correspondences = 0;    ///< pairs used in the last iteration
  double residual_rms_m = 0;  ///< point-to-plane RMS over the pairs used in the last iteration
};

/// Aligns `model` (points with unit normals, model frame) to the scene points in `scene_tree`
/// starting from `guess`.
IcpResult pointToPlaneIcp(const PointCloud& model, const KdTree& scene_tree,
                          const std::vector<Eigen::Vector3f>& scene_points,
                          const Eigen::Isometry3d& guess, const IcpSettings& settings);

}  // namespace hg
