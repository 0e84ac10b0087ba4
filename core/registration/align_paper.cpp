#include "core/registration/cloud_ops.hpp"
#include "core/registration/pcl_bridge.hpp"
#include "core/registration/registration_context.hpp"
#include "core/registration/surface_sampling.hpp"

namespace hg::registration_detail {

/// The paper's pipeline: PCL MLS over the cropped scan, then PCL's point-to-point ICP from the
/// seed, aligning the whole robot surface sampled as pcl_mesh_sampling does (100,000 samples on
/// a 1 cm voxel grid). The paper names no parameters beyond the 2.5 m crop and the cloud sizes;
/// PclIcpSettings holds the ones used.
void alignPaper(const Context& c, const TriangleMesh& surface, RegistrationResult& result) {
  const double mls_radius = methodMlsRadius(c.settings);
  PointCloud smoothed = c.cropped;
  if (mls_radius > 0.0) {
    MlsResult mls = mlsSmooth(c.cropped, {mls_radius, 2}, c.progress);
    if (mls.cancelled) throw Cancelled{};
    smoothed = std::move(mls.cloud);
  }
  c.stages.lap("mls");
  SurfaceSamplingSettings sampling;
  sampling.samples = 100000;
  sampling.seed = c.settings.seed;
  c.stages.check("model", 0, 1);
  const PointCloud samples = sampleSurface(surface, sampling, c.progress);
  c.stages.check("model", 1, 2);
  const PointCloud model_cloud = voxelDownsample(samples, 0.01);
  c.stages.check("model", 2, 2);
  c.stages.lap("model cloud");
  const PclIcpResult icp = pclIcp(model_cloud, smoothed, c.guess, PclIcpSettings{}, c.progress);
  if (icp.cancelled) throw Cancelled{};
  c.stages.lap("icp");
  result.T_world_base = icp.T_target_source;
  result.iterations = icp.iterations;
  result.converged = icp.converged;
  result.hit_max_iterations = icp.hit_max_iterations;
  result.hypotheses = 1;
  result.scene_points = smoothed.size();
  result.model_points = model_cloud.size();
}

}  // namespace hg::registration_detail
