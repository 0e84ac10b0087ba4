// The one translation unit of registration that includes PCL (slow to compile: keep it small).
#include "core/registration/pcl_bridge.hpp"

// GCC 12 reports a false -Warray-bounds inside PCL's TransformationEstimationSVD (Eigen packet
// loads of a Vector3f); it is PCL's code, not ours.
#pragma GCC diagnostic ignored "-Warray-bounds"
#include <pcl/console/print.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/correspondence_estimation.h>
#include <pcl/registration/icp.h>
#include <pcl/search/kdtree.h>
#include <pcl/surface/mls.h>

#include <algorithm>
#include <numeric>

namespace hg {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

Cloud::Ptr toPcl(const PointCloud& cloud) {
  Cloud::Ptr out(new Cloud);
  out->points.resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i)
    out->points[i] = pcl::PointXYZ(cloud.points[i].x(), cloud.points[i].y(), cloud.points[i].z());
  out->width = static_cast<std::uint32_t>(cloud.size());
  out->height = 1;
  out->is_dense = true;
  return out;
}

/// PCL's correspondence estimation (the same nearest-neighbour loop as
/// CorrespondenceEstimation::determineCorrespondences for one point type), with a cancellation
/// check every 2,048 source points: a cancelled run returns no correspondences, which makes PCL's
/// ICP stop at once.
class CancellableCorrespondences
    : public pcl::registration::CorrespondenceEstimation<pcl::PointXYZ, pcl::PointXYZ, float> {
 public:
  using Ptr = pcl::shared_ptr<CancellableCorrespondences>;
  CancellableCorrespondences(ProgressSink* progress, int total)
      : m_progress(progress), m_total(total) {}

  void determineCorrespondences(pcl::Correspondences& correspondences,
                                double max_distance) override {
    if (m_progress && !m_progress->update("icp", static_cast<std::size_t>(m_calls),
                                          static_cast<std::size_t>(m_total))) {
      m_cancelled = true;
      correspondences.clear();
      return;
    }
    ++m_calls;
    if (!initCompute()) return;
    const double max_dist_sqr = max_distance * max_distance;
    correspondences.resize(indices_->size());
    pcl::Indices index(1);
    std::vector<float> distance(1);
    std::size_t valid = 0, done = 0;
    for (const auto& idx : *indices_) {
      if (m_progress && ++done % 2048 == 0 &&
          !m_progress->update("icp", static_cast<std::size_t>(m_calls),
                              static_cast<std::size_t>(m_total))) {
        m_cancelled = true;
        correspondences.clear();
        return;
      }
      tree_->nearestKSearch((*input_)[idx], 1, index, distance);
      if (distance[0] > max_dist_sqr) continue;
      correspondences[valid++] = pcl::Correspondence(idx, index[0], distance[0]);
    }
    correspondences.resize(valid);
    deinitCompute();
  }
  bool cancelled() const { return m_cancelled; }

 private:
  ProgressSink* m_progress;
  int m_total;
  int m_calls = 0;
  bool m_cancelled = false;
};

/// PCL's ICP, with its iteration count readable.
class Icp : public pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> {
 public:
  int iterations() const { return nr_iterations_; }
};

/// Silences PCL's console (it prints on "not enough correspondences") for one scope.
class QuietPcl {
 public:
  QuietPcl() : m_level(pcl::console::getVerbosityLevel()) {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  }
  ~QuietPcl() { pcl::console::setVerbosityLevel(m_level); }

 private:
  pcl::console::VERBOSITY_LEVEL m_level;
};

}  // namespace

MlsResult mlsSmooth(const PointCloud& cloud, const MlsSettings& settings, ProgressSink* progress) {
  MlsResult result;
  if (cloud.empty()) return result;
  const QuietPcl quiet;
  // Slabs along the longest axis; each slab's MLS sees its neighbours within the radius.
  Eigen::Vector3f lo = cloud.points.front(), hi = lo;
  for (const auto& p : cloud.points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  std::vector<int> order(cloud.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return cloud.points[a][axis] < cloud.points[b][axis]; });
  const std::size_t slab = 2000;
  const float margin = static_cast<float>(settings.radius_m) * 1.01f;
  for (std::size_t begin = 0; begin < order.size(); begin += slab) {
    if (progress && !progress->update("mls", begin, cloud.size())) {
      result.cancelled = true;
      result.cloud = {};
      return result;
    }
    const std::size_t end = std::min(order.size(), begin + slab);
    const float from = cloud.points[order[begin]][axis] - margin;
    const float to = cloud.points[order[end - 1]][axis] + margin;
    // Input: the slab and its margins (sorted order makes this a contiguous range).
    std::size_t in_begin = begin, in_end = end;
    while (in_begin > 0 && cloud.points[order[in_begin - 1]][axis] >= from) --in_begin;
    while (in_end < order.size() && cloud.points[order[in_end]][axis] <= to) ++in_end;
    Cloud::Ptr input(new Cloud);
    input->points.reserve(in_end - in_begin);
    for (std::size_t i = in_begin; i < in_end; ++i) {
      const auto& p = cloud.points[order[i]];
      input->points.emplace_back(p.x(), p.y(), p.z());
    }
    input->width = static_cast<std::uint32_t>(input->points.size());
    input->height = 1;
    pcl::IndicesPtr own(new pcl::Indices);
    for (std::size_t i = begin; i < end; ++i) own->push_back(static_cast<int>(i - in_begin));

    pcl::MovingLeastSquares<pcl::PointXYZ, pcl::PointXYZ> mls;
    mls.setInputCloud(input);
    mls.setIndices(own);
    mls.setSearchMethod(
        pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
    mls.setSearchRadius(settings.radius_m);
    mls.setPolynomialOrder(settings.polynomial_order);
    mls.setComputeNormals(false);
    Cloud output;
    mls.process(output);
    for (const auto& p : output.points)
      if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
        result.cloud.points.emplace_back(p.x, p.y, p.z);
  }
  return result;
}

PclIcpResult pclIcp(const PointCloud& source, const PointCloud& target,
                    const Eigen::Isometry3d& guess, const PclIcpSettings& settings,
                    ProgressSink* progress) {
  PclIcpResult result;
  result.T_target_source = guess;
  if (source.size() < 3 || target.size() < 3) return result;
  const QuietPcl quiet;
  Icp icp;
  icp.setInputSource(toPcl(source));
  icp.setInputTarget(toPcl(target));
  auto estimation = CancellableCorrespondences::Ptr(
      new CancellableCorrespondences(progress, settings.max_iterations));
  icp.setCorrespondenceEstimation(estimation);
  icp.setMaxCorrespondenceDistance(settings.max_correspondence_m);
  icp.setMaximumIterations(settings.max_iterations);
  icp.setTransformationEpsilon(settings.transformation_epsilon);
  icp.setEuclideanFitnessEpsilon(settings.fitness_epsilon);
  Cloud aligned;
  icp.align(aligned, guess.matrix().cast<float>());
  result.cancelled = estimation->cancelled();
  result.converged = icp.hasConverged() && !result.cancelled;
  result.iterations = icp.iterations();
  result.hit_max_iterations =
      icp.getConvergeCriteria()->getConvergenceState() ==
      pcl::registration::DefaultConvergenceCriteria<float>::CONVERGENCE_CRITERIA_ITERATIONS;
  Eigen::Matrix4d T = icp.getFinalTransformation().cast<double>();
  result.T_target_source.matrix() = T;
  // Re-orthonormalise: PCL works in float.
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(T.topLeftCorner<3, 3>(),
                                        Eigen::ComputeFullU | Eigen::ComputeFullV);
  result.T_target_source.linear() = svd.matrixU() * svd.matrixV().transpose();
  if (!result.cancelled) result.fitness_score = icp.getFitnessScore(settings.max_correspondence_m);
  return result;
}

}  // namespace hg
