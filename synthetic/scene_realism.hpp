#pragma once
/// Synthetic-scene internals: what makes a scan look like a headset's spatial mesh rather than a
/// clean sampling of the model (a smooth warp, a dress pack on the arm, floating fragments, the
/// fused mesh with holes where the view grazes). Used by synthetic_scene.cpp only.

#include <Eigen/Geometry>
#include <functional>
#include <vector>

#include "core/kinematics/kinematic_model.hpp"
#include "core/model/triangle_mesh.hpp"
#include "core/registration/depth_image.hpp"
#include "core/registration/point_cloud.hpp"
#include "core/registration/random.hpp"

namespace hg::scene_detail {

/// A smooth displacement field: three plane waves of random direction, polarisation and phase,
/// wavelengths 2–6 m (room scale), so |d(p)| ≤ amplitude everywhere.
struct Warp {
  struct Wave {
    Eigen::Vector3d k = Eigen::Vector3d::Zero();  ///< wave vector, rad/m
    Eigen::Vector3d u = Eigen::Vector3d::Zero();  ///< displacement direction × amplitude, m
    double phase = 0.0;
  };
  std::vector<Wave> waves;
  static Warp random(Rng& rng, double amplitude_m);
  Eigen::Vector3d displacement(const Eigen::Vector3d& p) const;
  Eigen::Vector3f apply(const Eigen::Vector3f& p) const {
    return p + displacement(p.cast<double>()).cast<float>();
  }
};

/// A dress pack (two hoses, 1.5–2.2 cm radius) from the back of the base up the upper arm and
/// along the forearm to the wrist, at joints q; base frame.
TriangleMesh dressPack(const KinematicModel& kinematics, const Eigen::VectorXd& q, Rng& rng);

/// What a headset meshes of `world` (world frame) rendered into `views`: the surface points half a
/// voxel apart that are `visible` and not seen only more than `grazing_rad` from their normal
/// (those leave holes) mark where the views' depth is fused into a TSDF of `voxel_m`, and its
/// mesh is extracted. `on_robot` (world, optional) receives the kept points of the first
/// `robot_triangles` triangles of `world`.
TriangleMesh headsetMesh(const TriangleMesh& world, std::size_t robot_triangles,
                         const std::vector<const CubeDepthImage*>& views,
                         const std::function<bool(const Eigen::Vector3f&)>& visible, double voxel_m,
                         double grazing_rad, double max_range_m, std::uint64_t seed,
                         std::vector<Eigen::Vector3f>* on_robot);

/// Triangles of 2–6 cm floating about, `area_m2` of them in all: half anywhere in [lo, hi],
/// half 3–20 cm off a random point of `near`.
TriangleMesh outlierFragments(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
                              const std::vector<Eigen::Vector3f>& near, double area_m2, Rng& rng);

/// The least-squares rigid motion taking `points` to their warped positions (Kabsch).
Eigen::Isometry3d rigidFitOfWarp(const std::vector<Eigen::Vector3f>& points, const Warp& warp);

}  // namespace hg::scene_detail
