#pragma once
/// Synthetic headset scans of a robot cell with known ground truth: the robot posed at given joint
/// values on a floor, a table close to its base (the paper's problem case), a wall behind it and
/// clutter around it; only what one or two headset viewpoints 1.5–2.5 m away can see, with
/// Gaussian noise and a share of outliers. World frame: z up.
///
/// Two variants. The ideal one (the defaults) samples the very surface the model uses, stands the
/// base level on the floor and keeps every visible surface. The realistic one
/// (realisticSceneSettings()) is made like a headset's spatial mesh: depth images of the cell
/// fused into a TSDF at 2–5 cm and its mesh extracted (another tessellation than the model's),
/// holes where the view grazes, a smooth warp, a dress pack on the arm, the base tilted from the
/// floor or on a plinth, and 2–15 % floating fragments. The scan can also show the robot's
/// collision surface (coarser, 6 mm larger on the bundled KR 5) instead of its visual one.

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "core/kinematics/kinematic_model.hpp"
#include "core/model/robot_model.hpp"
#include "core/registration/point_cloud.hpp"
#include "core/registration/robot_surface.hpp"

namespace hg {

/// The cell, the scan and its imperfections.
struct SyntheticSceneSettings {
  std::uint64_t seed = 1;          ///< same seed, same scene
  std::size_t points = 16000;      ///< points in the scan (about this many vertices for meshes)
  double noise_m = 0.008;          ///< standard deviation of the Gaussian noise per axis
  double outlier_fraction = 0.02;  ///< share of points scattered uniformly over the cell
  int viewpoints = 0;              ///< 1 or 2; 0 picks one at random
  std::vector<double> view_azimuths_deg;  ///< where the viewpoints stand about the robot (its
                                          ///< base frame's +x = 0°, +y = 90°); empty: at random
                                          ///< (−100…100°); given, one viewpoint each (at most 2)
  double table_gap_min_m = 0.15;  ///< gap between the robot's foot and the table edge
  double table_gap_max_m = 0.30;
  bool table = true;
  bool wall = true;
  bool clutter = true;
  bool mesh = false;            ///< also build the scan as a triangle mesh (spatial mesh)
  double max_range_m = 4.0;     ///< the headset sees no further
  double max_tilt_rad = 0.005;  ///< the base's random tilt (headset gravity error)

  // What the realistic variant changes (all off by default).
  RobotGeometry scan_geometry = RobotGeometry::Visual;  ///< the robot surface the headset sees
  bool cables = false;           ///< a dress pack along the arm (seen, but not in the model)
  double base_tilt_rad = 0.0;    ///< the base tilted from the floor by this much
  double plinth_height_m = 0.0;  ///< > 0: the base stands on a plinth this high
  double fusion_voxel_m = 0.0;   ///< > 0: the scan is the mesh of a TSDF with this voxel, fused
                                 ///< from the visible surface (the cloud is sampled from it)
  double grazing_deg = 90.0;     ///< surfaces only seen more obliquely than this leave holes
  double warp_m = 0.0;           ///< amplitude of a smooth warp (wavelengths 2–6 m)
};

/// The realistic variant for `seed`: 2–5 cm TSDF, 0–2 cm warp, holes beyond 75°, a dress pack
/// on every other seed, the base tilted 0–2° or (every other seed) on a
/// 0.1–0.4 m plinth, 2–15 % outliers, one or two viewpoints.
SyntheticSceneSettings realisticSceneSettings(std::uint64_t seed);

/// The scan and its ground truth.
struct SyntheticScene {
  PointCloud cloud;   ///< the scan, world frame (no normals)
  TriangleMesh mesh;  ///< the scan as a mesh, when requested
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();  ///< ground truth
  std::vector<Eigen::Vector3d> viewpoints;  ///< headset positions, world frame
  double table_gap_m = 0.0;                 ///< gap between the foot and the table (0: no table)
  double floor_z_m = 0.0;                   ///< floor height in the world frame
  std::size_t robot_points = 0;             ///< scan points that lie on the robot (before noise)
  /// The pose that best explains the warped robot surface: the truth moved by the least-squares
  /// rigid fit of the robot's visible points to their warped positions (the truth when unwarped).
  Eigen::Isometry3d T_world_base_warped = Eigen::Isometry3d::Identity();
  double outlier_fraction = 0.0;  ///< as made
  double warp_m = 0.0;            ///< as made
  /// The dress pack as made (base frame; empty without one): what the scan shows beside the
  /// robot that its model lacks (the registration bench's --oracle-dress-pack adds it).
  TriangleMesh dress_pack;
};

/// Builds a synthetic scan of the robot at joints `q`. Throws std::invalid_argument on a wrong
/// joint count or a robot without visual geometry.
SyntheticScene makeSyntheticScene(const RobotModel& model, const KinematicModel& kinematics,
                                  const Eigen::VectorXd& q, const SyntheticSceneSettings& settings);

}  // namespace hg
