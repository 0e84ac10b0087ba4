#pragma once
/// Our fine alignment: point-to-plane ICP on the model's exact normals, with a Geman–McClure
/// kernel and trimmed correspondences. Pairs come from either direction: each model point's
/// nearest scene point (robust when the scene is cluttered and far off), or each scene point's
/// nearest model point (unbiased on curved parts when the model is denser than the scan).

#include <Eigen/Geometry>
#include <vector>

#include "core/common/progress.hpp"
#include "core/registration/kd_tree.hpp"
#include "core/registration/point_cloud.hpp"

namespace hg {

/// Which side's points look for partners in the other side's k-d tree.
enum class IcpPairing { ModelToScene, SceneToModel };

/// One ICP run's parameters (metres, radians).
struct IcpSettings {
  double max_correspondence_m = 0.05;  ///< pairs further apart are ignored
  double kernel_scale_m = 0.01;        ///< Geman–McClure scale of the point-to-plane residual
  double trim_fraction = 0.1;          ///< share of the farthest pairs dropped each iteration
  int max_iterations = 30;
  double min_step_m = 1e-5;    ///< converged when the step moves the paired points' centroid
                               ///< less than this…
  double min_step_rad = 1e-5;  ///< …and the rotation step below this
  bool planar = false;         ///< 4 DoF: x, y, z and the rotation about `up` only
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();  ///< unit; the axis of planar rotations
  IcpPairing pairing = IcpPairing::ModelToScene;
};

/// Where the ICP ended and how.
struct IcpResult {
  Eigen::Isometry3d T_scene_model = Eigen::Isometry3d::Identity();
  int iterations = 0;
  bool converged = false;
  bool cancelled = false;     ///< the progress sink asked to stop
  int correspondences = 0;    ///< pairs used in the last iteration
  double residual_rms_m = 0;  ///< point-to-plane RMS over the pairs used in the last iteration
  std::vector<double> residual_history_m;  ///< residual_rms_m of every iteration, in order
  /// Gauss–Newton information of the last iteration, Σ w·J·Jᵀ over ξ = (ω, v) (planar: the
  /// ω rows hold (θ, unused, unused)); σ²·H⁻¹ approximates the pose covariance.
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();
};

/// Both sides of an alignment: the model (points with unit normals, model frame) and the scene
/// (points, scene frame), each with its k-d tree (the tree of the side that is searched must
/// be built; the other may be empty).
struct IcpProblem {
  const PointCloud* model = nullptr;
  const KdTree* model_tree = nullptr;  ///< needed for SceneToModel
  const std::vector<Eigen::Vector3f>* scene = nullptr;
  const KdTree* scene_tree = nullptr;  ///< needed for ModelToScene
  ProgressSink* progress = nullptr;    ///< asked once per iteration (stage "icp")
};

/// Aligns the model to the scene starting from `guess` (T_scene_model).
IcpResult pointToPlaneIcp(const IcpProblem& problem, const Eigen::Isometry3d& guess,
                          const IcpSettings& settings);

}  // namespace hg
