#pragma once
/// The PCL parts of registration behind a PCL-free interface (PCL headers stay in one .cpp):
/// Moving Least Squares smoothing and PCL's point-to-point IterativeClosestPoint (the paper's).

#include <Eigen/Geometry>

#include "core/common/progress.hpp"
#include "core/registration/point_cloud.hpp"

namespace hg {

/// Parameters of pcl::MovingLeastSquares.
struct MlsSettings {
  double radius_m = 0.05;    ///< pcl::MovingLeastSquares search radius
  int polynomial_order = 2;  ///< 2: a quadric per neighbourhood (PCL's default)
};

/// The smoothed cloud, or the cancellation.
struct MlsResult {
  PointCloud cloud;  ///< smoothed points (PCL drops points it cannot fit)
  bool cancelled = false;
};

/// MLS projection of every point onto its local polynomial surface. Runs in spatial slabs of
/// about 2,000 points (each with its full neighbourhood, so the result equals one global run)
/// and checks `progress` (stage "mls") between slabs.
MlsResult mlsSmooth(const PointCloud& cloud, const MlsSettings& settings,
                    ProgressSink* progress = nullptr);

/// The paper baseline's PCL ICP parameters (the paper gives none; these reproduce its behaviour
/// from user seeds: the bounded correspondence distance keeps the floor and the table from
/// pulling the model away).
struct PclIcpSettings {
  double max_correspondence_m = 0.03;    ///< setMaxCorrespondenceDistance
  int max_iterations = 200;              ///< setMaximumIterations
  double transformation_epsilon = 1e-8;  ///< setTransformationEpsilon (squared translation, m²)
  double fitness_epsilon = 1e-8;         ///< setEuclideanFitnessEpsilon (relative MSE change)
};

/// What PCL's ICP returned.
struct PclIcpResult {
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
  bool converged = false;  ///< PCL's hasConverged() (true on max iterations too, as in PCL)
  bool hit_max_iterations = false;
  int iterations = 0;
  double fitness_score = 0.0;  ///< PCL's getFitnessScore(): mean squared distance, m²
  bool cancelled = false;
};

/// pcl::IterativeClosestPoint<PointXYZ, PointXYZ> from `guess`; source is aligned to target.
/// Checks `progress` (stage "icp") once per iteration.
PclIcpResult pclIcp(const PointCloud& source, const PointCloud& target,
                    const Eigen::Isometry3d& guess, const PclIcpSettings& settings,
                    ProgressSink* progress = nullptr);

}  // namespace hg
