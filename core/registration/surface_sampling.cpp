#include "core/registration/surface_sampling.hpp"

#include <algorithm>
#include <cmath>

#include "core/registration/kd_tree.hpp"
#include "core/registration/random.hpp"

namespace hg {
namespace {

PointCloud uniformSamples(const TriangleMesh& mesh, std::size_t count, bool normals, Rng& rng,
                          ProgressSink* progress, bool& cancelled) {
  PointCloud out;
  const std::size_t n = mesh.triangles.size();
  std::vector<double> cdf(n);
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& t = mesh.triangles[i];
    const Eigen::Vector3f e1 = mesh.vertices[t[1]] - mesh.vertices[t[0]];
    const Eigen::Vector3f e2 = mesh.vertices[t[2]] - mesh.vertices[t[0]];
    const double area = 0.5 * static_cast<double>(e1.cross(e2).norm());
    total += std::isfinite(area) ? area : 0.0;
    cdf[i] = total;
  }
  if (!(total > 0.0) || count == 0) return out;
  out.points.resize(count);
  if (normals) out.normals.resize(count);
  // Stratified area-uniform sampling: sample s falls uniformly in the s-th of `count` equal
  // slices of the cumulative area, so one linear sweep over the triangles finds them all.
  constexpr std::size_t chunk = 1u << 15;
  std::size_t i = 0;
  const double slice = total / static_cast<double>(count);
  for (std::size_t s = 0; s < count; ++s) {
    if (progress && s % chunk == 0 && !progress->update("sample", s, count)) {
      cancelled = true;
      return {};
    }
    const double u = (static_cast<double>(s) + rng.uniform()) * slice;
    while (i + 1 < n && cdf[i] <= u) ++i;
    const auto& t = mesh.triangles[i];
    const Eigen::Vector3f& a = mesh.vertices[t[0]];
    const Eigen::Vector3f& b = mesh.vertices[t[1]];
    const Eigen::Vector3f& c = mesh.vertices[t[2]];
    // Uniform barycentric coordinates: fold the unit square onto the triangle.
    float r1 = static_cast<float>(rng.uniform()), r2 = static_cast<float>(rng.uniform());
    if (r1 + r2 > 1.0f) {
      r1 = 1.0f - r1;
      r2 = 1.0f - r2;
    }
    out.points[s] = a + r1 * (b - a) + r2 * (c - a);
    if (normals) out.normals[s] = (b - a).cross(c - a).normalized();
  }
  // Shuffle, so that any prefix is itself an area-uniform sample.
  for (std::size_t s = count - 1; s > 0; --s) {
    const std::size_t j = rng.below(s + 1);
    std::swap(out.points[s], out.points[j]);
    if (normals) std::swap(out.normals[s], out.normals[j]);
  }
  return out;
}

/// Weighted sample elimination (Yuksel 2015, Eq. 1 with α = 8): removes the most crowded
/// candidate until `count` remain.
PointCloud eliminate(const PointCloud& candidates, std::size_t count, double area,
                     ProgressSink* progress, bool& cancelled) {
  const std::size_t n = candidates.size();
  // r_max for a 2-D surface: hexagonal packing of `count` disks over `area` (Yuksel Eq. 5).
  const double r_max = std::sqrt(area / (2.0 * std::sqrt(3.0) * static_cast<double>(count)));
  const float reach = static_cast<float>(2.0 * r_max);
  const KdTree tree(candidates.points);
  // Every candidate's neighbours within 2·r_max and the weight each adds, in one flat table
  // (row i: first[i] .. first[i + 1]).
  std::vector<std::size_t> first(n + 1, 0);
  std::vector<int> neighbor;
  std::vector<float> pair_weight;
  neighbor.reserve(16 * n);
  pair_weight.reserve(16 * n);
  std::vector<double> weight(n, 0.0);
  std::vector<int> found;
  for (std::size_t i = 0; i < n; ++i) {
    if (progress && i % 32768 == 0 && !progress->update("sample", i, 2 * n)) {
      cancelled = true;
      return {};
    }
    found.clear();
    tree.radius(candidates.points[i], reach, found);
    for (int j : found) {
      if (static_cast<std::size_t>(j) == i) continue;
      const float d = (candidates.points[i] - candidates.points[j]).norm();
      float x = 1.0f - std::min(1.0f, d / reach);  // (1 − d / 2r_max)^8
      x *= x;
      x *= x;
      x *= x;
      neighbor.push_back(j);
      pair_weight.push_back(x);
      weight[i] += x;
    }
    first[i + 1] = neighbor.size();
  }
  // An indexed max-heap on the weights: weights only fall, so an update sifts down in place
  // (no stale entries, a heap of n, not of every update).
  std::vector<int> heap(n), at(n);
  for (std::size_t i = 0; i < n; ++i) heap[i] = at[i] = static_cast<int>(i);
  std::size_t size = n;
  auto siftDown = [&](std::size_t k) {
    const int item = heap[k];
    for (;;) {
      std::size_t child = 2 * k + 1;
      if (child >= size) break;
      if (child + 1 < size && weight[heap[child + 1]] > weight[heap[child]]) ++child;
      if (weight[heap[child]] <= weight[item]) break;
      heap[k] = heap[child];
      at[heap[k]] = static_cast<int>(k);
      k = child;
    }
    heap[k] = item;
    at[item] = static_cast<int>(k);
  };
  for (std::size_t k = n / 2; k-- > 0;) siftDown(k);
  std::vector<char> removed(n, 0);
  while (size > count) {
    const int i = heap[0];
    removed[i] = 1;
    heap[0] = heap[--size];
    at[heap[0]] = 0;
    siftDown(0);
    for (std::size_t k = first[i]; k < first[i + 1]; ++k) {
      const int j = neighbor[k];
      if (removed[j]) continue;
      weight[j] -= pair_weight[k];
      siftDown(static_cast<std::size_t>(at[j]));
    }
  }
  PointCloud out;
  out.points.reserve(count);
  for (std::size_t i = 0; i < n; ++i) {
    if (removed[i]) continue;
    out.points.push_back(candidates.points[i]);
    if (candidates.hasNormals()) out.normals.push_back(candidates.normals[i]);
  }
  return out;
}

}  // namespace

PointCloud sampleSurface(const TriangleMesh& mesh, const SurfaceSamplingSettings& settings,
                         ProgressSink* progress) {
  Rng rng(settings.seed);
  bool cancelled = false;
  if (!settings.poisson_disk) {
    PointCloud out =
        uniformSamples(mesh, settings.samples, settings.normals, rng, progress, cancelled);
    return cancelled ? PointCloud{} : out;
  }
  const auto candidates = static_cast<std::size_t>(
      std::ceil(static_cast<double>(settings.samples) * std::max(1.0, settings.oversampling)));
  PointCloud pool = uniformSamples(mesh, candidates, settings.normals, rng, progress, cancelled);
  if (cancelled || pool.size() <= settings.samples) return pool;
  PointCloud out = eliminate(pool, settings.samples, mesh.area(), progress, cancelled);
  return cancelled ? PointCloud{} : out;
}

PointCloud transformed(const PointCloud& cloud, const Eigen::Isometry3d& T) {
  PointCloud out;
  const Eigen::Matrix3f R = T.linear().cast<float>();
  const Eigen::Vector3f t = T.translation().cast<float>();
  out.points.resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) out.points[i] = R * cloud.points[i] + t;
  if (cloud.hasNormals()) {
    out.normals.resize(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) out.normals[i] = R * cloud.normals[i];
  }
  return out;
}

}  // namespace hg
