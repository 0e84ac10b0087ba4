#pragma once
/// A headset's way of meshing a room: depth images fused into a truncated signed distance field
/// (TSDF) on a voxel grid, projectively as KinectFusion and the HoloLens/Quest room meshes do,
/// and its zero level set extracted as a triangle mesh (marching tetrahedra: the six Kuhn
/// tetrahedra of every cube, so no case table is needed and neighbouring cubes share faces).

#include <vector>

#include "core/model/triangle_mesh.hpp"
#include "core/registration/depth_image.hpp"

namespace hg {

/// The voxel size and how far the field reaches from the surface.
struct TsdfSettings {
  double voxel_m = 0.03;           ///< grid spacing (headset room meshes: 2–5 cm)
  double truncation_voxels = 2.0;  ///< signed distances are kept within ± this many voxels
  double max_range_m = 4.0;        ///< a view fuses nothing farther than this
};

/// Fuses what `views` saw into a TSDF and returns its zero level set: a welded mesh, counter-
/// clockwise towards free space. Only the voxels within the truncation of `surface` (points of
/// the surface the headset measured, at most half a voxel apart) are fused, so parts without
/// such points stay holes; each takes the truncated distance along its ray to the surface of
/// every view that sees it in front of (or less than the truncation behind) that surface.
/// Surfaces thinner than about a voxel shrink or vanish and corners round off, as on a headset.
TriangleMesh fuseViews(const std::vector<Eigen::Vector3f>& surface,
                       const std::vector<const CubeDepthImage*>& views,
                       const TsdfSettings& settings);

}  // namespace hg
