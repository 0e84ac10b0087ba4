#pragma once
/// Synthetic headset scans of a robot cell with known ground truth: the robot posed at given joint
/// values on a floor, a table close to its base (the paper's problem case), a wall behind it and
/// clutter around it; only what one or two headset viewpoints 1.5–2.5 m away can see, with
/// Gaussian noise and a share of outliers. World frame: z up.

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "core/kinematics/kinematic_model.hpp"
#include "core/model/robot_model.hpp"
#include "core/registration/point_cloud.hpp"

namespace hg {

/// The cell, the scan and its imperfections.
struct SyntheticSceneSettings {
  std::uint64_t seed = 1;          ///< same seed, same scene
  std::size_t points = 16000;      ///< points in the scan (about this many vertices for meshes)
  double noise_m = 0.008;          ///< standard deviation of the Gaussian noise per axis
  double outlier_fraction = 0.02;  ///< share of points scattered uniformly over the cell
  int viewpoints = 0;              ///< 1 or 2; 0 picks one at random
  double table_gap_min_m = 0.15;   ///< gap between the robot's foot and the table edge
  double table_gap_max_m = 0.30;
  bool table = true;
  bool wall = true;
  bool clutter = true;
  bool mesh = false;            ///< also build the scan as a triangle mesh (spatial mesh)
  double max_range_m = 4.0;     ///< the headset sees no further
  double max_tilt_rad = 0.005;  ///< the base's random tilt (headset gravity error)
};

/// The scan and its ground truth.
struct SyntheticScene {
  PointCloud cloud;   ///< the scan, world frame (no normals)
  TriangleMesh mesh;  ///< the scan as a mesh, when requested
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();  ///< ground truth
  std::vector<Eigen::Vector3d> viewpoints;  ///< headset positions, world frame
  double table_gap_m = 0.0;                 ///< gap between the foot and the table (0: no table)
  double floor_z_m = 0.0;                   ///< floor height in the world frame
  std::size_t robot_points = 0;             ///< scan points that lie on the robot (before noise)
};

/// Builds a synthetic scan of the robot at joints `q`. Throws std::invalid_argument on a wrong
/// joint count or a robot without visual geometry.
SyntheticScene makeSyntheticScene(const RobotModel& model, const KinematicModel& kinematics,
                                  const Eigen::VectorXd& q, const SyntheticSceneSettings& settings);

}  // namespace hg
