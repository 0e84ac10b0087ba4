#pragma once
/// Registration internals: the coarse 4-DoF search of our pipeline. A truncated "closeness"
/// field of the scene is scored for every yaw of a ring and every translation of a grid around
/// the seed; the strongest peaks are re-scored on a sharp field. Used by core/registration only.

#include <Eigen/Geometry>
#include <vector>

#include "core/registration/point_cloud.hpp"
#include "core/registration/registration_context.hpp"
#include "core/registration/registration_model.hpp"

namespace hg::registration_detail {

/// One pose hypothesis on its way through the search, the refinement and the fine alignment.
struct Candidate {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  double score = 0.0;
  double search_score = 0.0;
  double yaw = 0.0;
  int iterations = 0;
  bool converged = false;
};

/// The best `settings.hypotheses` distinct poses (20 cm / 20° apart) of the search about the
/// seed's vertical, best first.
std::vector<Candidate> coarseSearch(const Model& model, const PointCloud& scene,
                                    const Eigen::Isometry3d& guess, const HeadPosition& head_world,
                                    const RegistrationSettings& settings, const Stages& stages);

}  // namespace hg::registration_detail
