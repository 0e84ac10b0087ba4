#pragma once
/// Turning a triangle mesh into a point cloud: area-uniform random samples, optionally thinned to
/// a Poisson-disk (blue-noise) set by weighted sample elimination (Yuksel 2015).

#include <cstddef>
#include <cstdint>

#include "core/common/progress.hpp"
#include "core/model/triangle_mesh.hpp"
#include "core/registration/point_cloud.hpp"

namespace hg {

/// How many samples, which kind, and the random seed.
struct SurfaceSamplingSettings {
  std::size_t samples = 16000;  ///< points to produce (the paper used 16,000 and 256,000)
  bool poisson_disk = false;    ///< blue noise: eliminate from `oversampling`× uniform candidates
  double oversampling = 4.0;    ///< candidates per output point for Poisson-disk sampling
  bool normals = true;          ///< attach each sample's (area-weighted) face normal
  std::uint64_t seed = 1;       ///< same seed, same samples
};

/// Samples the mesh's surface. Degenerate triangles get no samples. An empty mesh (or one of zero
/// area) gives an empty cloud. Progress stage "sample"; returns an empty cloud when cancelled.
PointCloud sampleSurface(const TriangleMesh& mesh, const SurfaceSamplingSettings& settings,
                         ProgressSink* progress = nullptr);

}  // namespace hg
