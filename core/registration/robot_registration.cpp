#include "core/registration/robot_registration.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "core/registration/cloud_ops.hpp"
#include "core/registration/depth_image.hpp"
#include "core/registration/kd_tree.hpp"
#include "core/registration/pcl_bridge.hpp"
#include "core/registration/point_to_plane_icp.hpp"
#include "core/registration/surface_sampling.hpp"

namespace hg {
namespace {

using Clock = std::chrono::steady_clock;

/// Unwinds registerRobot() when the progress sink asks to stop.
struct Cancelled {};

class Stages {
 public:
  Stages(std::vector<StageTime>& out, ProgressSink* progress)
      : m_out(out), m_progress(progress), m_start(Clock::now()), m_lap(m_start) {}
  /// Closes the running stage under `name`.
  void lap(const char* name) {
    const auto now = Clock::now();
    m_out.push_back({name, std::chrono::duration<double, std::milli>(now - m_lap).count()});
    m_lap = now;
  }
  double totalMs() const {
    return std::chrono::duration<double, std::milli>(Clock::now() - m_start).count();
  }
  /// Reports progress; throws Cancelled when the sink says stop.
  void check(const char* stage, std::size_t done, std::size_t total) const {
    if (m_progress && !m_progress->update(stage, done, total)) throw Cancelled{};
  }
  ProgressSink* sink() const { return m_progress; }

 private:
  std::vector<StageTime>& m_out;
  ProgressSink* m_progress;
  Clock::time_point m_start, m_lap;
};

// ---------------------------------------------------------------------------------------------
// The model

struct Model {
  TriangleMesh occluder;  ///< what hides what (collision meshes when there are any), base frame
  PointCloud samples;     ///< the posed surface, base frame, outward normals
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< bounding-box centre, base frame
  double radius = 0.0;         ///< largest distance of the surface from the base origin
  double half_diagonal = 0.0;  ///< of the bounding box
  PointCloud levels[3];        ///< the samples on 8, 4 and 2 cm voxel grids (normals averaged)
};

Model buildModel(const RobotModel& robot, const KinematicModel& kinematics,
                 const Eigen::VectorXd& q, const RegistrationSettings& settings,
                 std::size_t samples) {
  Model model;
  const TriangleMesh surface = posedRobotMesh(robot, kinematics, q, settings.geometry);
  model.occluder = posedRobotMesh(robot, kinematics, q, RobotGeometry::Collision);
  if (model.occluder.empty()) model.occluder = surface;
  SurfaceSamplingSettings sampling;
  sampling.samples = samples;
  sampling.seed = settings.seed * 7919 + 17;
  const PointCloud all = sampleSurface(surface, sampling);
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max()), hi = -lo;
  for (const auto& v : surface.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
    model.radius = std::max(model.radius, static_cast<double>(v.norm()));
  }
  if (surface.vertices.empty()) return model;
  model.centre = (0.5f * (lo + hi)).cast<double>();
  model.half_diagonal = 0.5 * static_cast<double>((hi - lo).norm());
  // Meshes made of interpenetrating shells have faces inside the body: keep only the samples
  // that some viewpoint around the robot can see (10 directions: the cube's faces and its upper
  // corners).
  std::vector<char> exterior(all.size(), 0);
  for (int k = 0; k < 10; ++k) {
    Eigen::Vector3d dir =
        k < 6 ? Eigen::Vector3d(Eigen::Vector3d::Unit(k / 2) * (k % 2 ? -1.0 : 1.0))
              : Eigen::Vector3d((k - 6) & 1 ? -1 : 1, (k - 6) & 2 ? -1 : 1, 1).normalized();
    const double distance = model.half_diagonal + 2.0;
    const Eigen::Vector3d eye = model.centre + distance * dir;
    const double fov = 2.0 * std::atan2(1.1 * model.half_diagonal, distance);
    DepthImage depth(DepthCamera::lookAt(eye, model.centre, fov, 128));
    depth.render(model.occluder);
    const Eigen::Vector3f e = eye.cast<float>();
    for (std::size_t i = 0; i < all.size(); ++i)
      if (!exterior[i] && all.normals[i].dot(e - all.points[i]) > 0.0f)
        exterior[i] = depth.visible(all.points[i], 0.01f);
  }
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (!exterior[i]) continue;
    model.samples.points.push_back(all.points[i]);
    model.samples.normals.push_back(all.normals[i]);
  }
  const double voxels[3] = {0.08, 0.04, 0.02};
  for (int k = 0; k < 3; ++k) model.levels[k] = voxelDownsample(model.samples, voxels[k]);
  return model;
}

/// Which model samples the headset at `head_base` (base frame) could see: facing it and not
/// hidden by the robot itself.
std::vector<char> visibleFrom(const Model& model, const PointCloud& points,
                              const Eigen::Vector3d& head_base) {
  const double distance = (head_base - model.centre).norm();
  const double fov = 2.0 * std::atan2(1.1 * model.half_diagonal, std::max(distance, 1e-3));
  DepthImage depth(DepthCamera::lookAt(head_base, model.centre, std::min(fov, 2.6), 160));
  depth.render(model.occluder);
  const Eigen::Vector3f head = head_base.cast<float>();
  std::vector<char> mask(points.size(), 0);
  for (std::size_t i = 0; i < mask.size(); ++i) {
    const Eigen::Vector3f& p = points.points[i];
    if (points.normals[i].dot(head - p) <= 0.0f) continue;
    mask[i] = depth.visible(p, 0.015f);
  }
  return mask;
}

std::vector<char> visibleFrom(const Model& model, const Eigen::Vector3d& head_base) {
  return visibleFrom(model, model.samples, head_base);
}

/// Facing the headset only (no occlusion test): cheap enough for every yaw of the search.
std::vector<char> facing(const PointCloud& cloud, const Eigen::Vector3d& head_base) {
  std::vector<char> mask(cloud.size(), 0);
  const Eigen::Vector3f head = head_base.cast<float>();
  for (std::size_t i = 0; i < cloud.size(); ++i)
    mask[i] = cloud.normals[i].dot(head - cloud.points[i]) > 0.0f;
  return mask;
}

PointCloud select(const PointCloud& cloud, const std::vector<char>& mask) {
  PointCloud out;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!mask.empty() && !mask[i]) continue;
    out.points.push_back(cloud.points[i]);
    if (cloud.hasNormals()) out.normals.push_back(cloud.normals[i]);
  }
  return out;
}

/// At most `cap` points, evenly strided (deterministic).
std::vector<Eigen::Vector3f> capped(const std::vector<Eigen::Vector3f>& points, std::size_t cap) {
  if (points.size() <= cap || cap == 0) return points;
  std::vector<Eigen::Vector3f> out;
  const double step = static_cast<double>(points.size()) / static_cast<double>(cap);
  for (std::size_t k = 0; k < cap; ++k)
    out.push_back(points[static_cast<std::size_t>(static_cast<double>(k) * step)]);
  return out;
}

/// At most `cap` points, evenly strided (deterministic).
PointCloud capped(const PointCloud& cloud, std::size_t cap) {
  if (cloud.size() <= cap || cap == 0) return cloud;
  PointCloud out;
  const double step = static_cast<double>(cloud.size()) / static_cast<double>(cap);
  for (std::size_t k = 0; k < cap; ++k) {
    const auto i = static_cast<std::size_t>(static_cast<double>(k) * step);
    out.points.push_back(cloud.points[i]);
    if (cloud.hasNormals()) out.normals.push_back(cloud.normals[i]);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Evaluation

/// Inlier share of `model` (base frame) posed by T: points with a scene point within `inlier_m`.
double fitnessOf(const PointCloud& model, const KdTree& scene, const Eigen::Isometry3d& T,
                 double inlier_m) {
  if (model.empty()) return 0.0;
  const Eigen::Matrix3f R = T.linear().cast<float>();
  const Eigen::Vector3f t = T.translation().cast<float>();
  const float limit = static_cast<float>(inlier_m * inlier_m);
  std::size_t inliers = 0;
  for (const auto& p : model.points)
    if (scene.nearest(R * p + t, limit).index >= 0) ++inliers;
  return static_cast<double>(inliers) / static_cast<double>(model.size());
}

/// Scene points within the posed model's bounding sphere (plus `margin_m`).
std::vector<Eigen::Vector3f> sceneNear(const PointCloud& scene, const Model& model,
                                       const Eigen::Isometry3d& T, double margin_m) {
  std::vector<Eigen::Vector3f> out;
  const Eigen::Vector3f c = (T * model.centre).cast<float>();
  const float r = static_cast<float>(model.half_diagonal + margin_m);
  for (const auto& p : scene.points)
    if ((p - c).squaredNorm() <= r * r) out.push_back(p);
  return out;
}

/// The points farther than `band_m` from every plane.
std::vector<Eigen::Vector3f> offPlanes(const std::vector<Eigen::Vector3f>& points,
                                       const std::vector<Eigen::Vector4d>& planes, double band_m) {
  std::vector<Eigen::Vector3f> out;
  for (const auto& p : points) {
    bool on = false;
    for (const auto& plane : planes)
      on = on || std::abs(plane.head<3>().dot(p.cast<double>()) + plane[3]) < band_m;
    if (!on) out.push_back(p);
  }
  return out;
}

/// How well the scene explains the posed model: every scan point whose nearest model sample is
/// within 3 cm adds 1 − (r / 2.5 cm)² for its distance r to that sample's tangent plane.
double supportOf(const std::vector<Eigen::Vector3f>& scene, const PointCloud& model,
                 const KdTree& model_tree, const Eigen::Isometry3d& T) {
  const Eigen::Matrix3f Rt = T.linear().cast<float>().transpose();
  const Eigen::Vector3f t = T.translation().cast<float>();
  constexpr float near2 = 0.03f * 0.03f, band = 0.025f;
  double sum = 0.0;
  for (const auto& q : scene) {
    const Eigen::Vector3f local = Rt * (q - t);
    const KdTree::Neighbor nb = model_tree.nearest(local, near2);
    if (nb.index < 0) continue;
    const float r = model.normals[nb.index].dot(local - model.points[nb.index]) / band;
    if (r * r < 1.0f) sum += 1.0 - r * r;
  }
  return sum;
}

/// Closest-point RMS from the scene to the model surface: for every scene point whose nearest
/// model sample lies within `inlier_m`, its distance to that sample's tangent plane.
double surfaceRms(const std::vector<Eigen::Vector3f>& scene, const PointCloud& model,
                  const KdTree& model_tree, const Eigen::Isometry3d& T, double inlier_m) {
  const Eigen::Matrix3f Rt = T.linear().cast<float>().transpose();
  const Eigen::Vector3f t = T.translation().cast<float>();
  const float limit = static_cast<float>(inlier_m * inlier_m);
  double sum = 0.0;
  std::size_t count = 0;
  for (const auto& q : scene) {
    const Eigen::Vector3f local = Rt * (q - t);
    const KdTree::Neighbor nb = model_tree.nearest(local, limit);
    if (nb.index < 0) continue;
    const double r = model.normals[nb.index].dot(local - model.points[nb.index]);
    sum += r * r;
    ++count;
  }
  return count ? std::sqrt(sum / static_cast<double>(count)) : 0.0;
}

double rotationAngle(const Eigen::Matrix3d& R) {
  return std::acos(std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0));
}

bool samePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double metres, double rad) {
  return (a.translation() - b.translation()).norm() < metres &&
         rotationAngle(a.linear().transpose() * b.linear()) < rad;
}

// ---------------------------------------------------------------------------------------------
// Scene preparation

struct Level {
  double voxel = 0.0;
  PointCloud cloud;
  KdTree tree;
};

Level makeLevel(const PointCloud& cloud, double voxel) {
  Level level;
  level.voxel = voxel;
  level.cloud = voxelDownsample(cloud, voxel);
  level.tree = KdTree(level.cloud.points);
  return level;
}

/// The cropped scan as a cloud: meshes are sampled (area-uniform or Poisson-disk).
PointCloud cropScene(const Scan& scene, const Eigen::Vector3d& centre, double radius,
                     const RegistrationSettings& settings, const Stages& stages) {
  if (!scene.isMesh()) return cropSphere(scene.cloud, centre, radius);
  const TriangleMesh cropped = cropSphere(scene.mesh, centre, radius);
  SurfaceSamplingSettings sampling;
  sampling.samples = settings.scene_points > 0 ? settings.scene_points : 16000;
  sampling.poisson_disk = settings.poisson_disk;
  sampling.normals = false;
  sampling.seed = settings.seed;
  PointCloud cloud = sampleSurface(cropped, sampling, stages.sink());
  if (cloud.empty() && !cropped.empty()) stages.check("prepare", 0, 1);  // cancelled?
  return cropSphere(cloud, centre, radius);
}

std::string describe(const Eigen::Vector3d& p) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.2f, %.2f, %.2f)", p.x(), p.y(), p.z());
  return text;
}

// ---------------------------------------------------------------------------------------------
// The coarse search: a truncated "closeness" field of the scene, scored for every yaw of a ring
// and every translation of a grid around the seed.

class ClosenessField {
 public:
  ClosenessField(const PointCloud& scene, double cell, double kernel) : m_cell(cell) {
    Eigen::Vector3f lo = scene.points.front(), hi = lo;
    for (const auto& p : scene.points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const float pad = static_cast<float>(kernel + cell);
    m_origin = lo - Eigen::Vector3f::Constant(pad);
    const Eigen::Vector3f size = hi - lo + Eigen::Vector3f::Constant(2 * pad);
    for (int k = 0; k < 3; ++k)
      m_dims[k] = std::max(1, static_cast<int>(std::ceil(size[k] / cell)));
    m_values.assign(static_cast<std::size_t>(m_dims[0]) * m_dims[1] * m_dims[2], 0);
    const int reach = static_cast<int>(std::ceil(kernel / cell));
    const double k2 = kernel * kernel;
    for (const auto& p : scene.points) {
      const Eigen::Vector3f g = (p - m_origin) / static_cast<float>(cell);
      const int cx = static_cast<int>(g.x()), cy = static_cast<int>(g.y()),
                cz = static_cast<int>(g.z());
      for (int x = std::max(0, cx - reach); x <= std::min(m_dims[0] - 1, cx + reach); ++x)
        for (int y = std::max(0, cy - reach); y <= std::min(m_dims[1] - 1, cy + reach); ++y)
          for (int z = std::max(0, cz - reach); z <= std::min(m_dims[2] - 1, cz + reach); ++z) {
            const Eigen::Vector3f c =
                m_origin + Eigen::Vector3f(x + 0.5f, y + 0.5f, z + 0.5f) * static_cast<float>(cell);
            const double d2 = (c - p).squaredNorm();
            if (d2 >= k2) continue;
            // 1 − d²/τ² (an Epanechnikov kernel), as 0..255.
            const auto v = static_cast<std::uint8_t>(255.0 * (1.0 - d2 / k2));
            std::uint8_t& slot = m_values[index(x, y, z)];
            slot = std::max(slot, v);
          }
    }
  }

  double cell() const { return m_cell; }
  const Eigen::Vector3f& origin() const { return m_origin; }
  int dim(int k) const { return m_dims[k]; }
  std::size_t index(int x, int y, int z) const {
    return (static_cast<std::size_t>(x) * m_dims[1] + y) * m_dims[2] + z;
  }
  std::uint8_t at(int x, int y, int z) const {
    if (x < 0 || y < 0 || z < 0 || x >= m_dims[0] || y >= m_dims[1] || z >= m_dims[2]) return 0;
    return m_values[index(x, y, z)];
  }

 private:
  double m_cell;
  Eigen::Vector3f m_origin;
  int m_dims[3] = {1, 1, 1};
  std::vector<std::uint8_t> m_values;
};

/// The headset's position while scanning, seen from a hypothesis.
struct HeadPosition {
  std::optional<Eigen::Vector3d> world;
  /// In the base frame of the hypothesis T_world_base.
  Eigen::Vector3d in(const Eigen::Isometry3d& T_world_base) const {
    return world ? Eigen::Vector3d(T_world_base.inverse() * *world)
                 : Eigen::Vector3d(2.0, 0.0, 1.6);
  }
};

struct Candidate {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  double score = 0.0;
  double search_score = 0.0;
  double yaw = 0.0;
  int iterations = 0;
  bool converged = false;
};

/// How many of the blurred search's strongest peaks sharpen() re-scores.
constexpr std::size_t kSharpenedPeaks = 128;

/// The sum of `field` over `points` posed by T, 0..1.
double fieldScore(const ClosenessField& field, const PointCloud& points,
                  const Eigen::Isometry3d& T) {
  const Eigen::Matrix3f R = T.linear().cast<float>();
  const Eigen::Vector3f t = T.translation().cast<float>();
  const float inv = 1.0f / static_cast<float>(field.cell());
  long sum = 0;
  for (const auto& p : points.points) {
    const Eigen::Vector3f g = (R * p + t - field.origin()) * inv;
    sum += field.at(static_cast<int>(std::floor(g.x())), static_cast<int>(std::floor(g.y())),
                    static_cast<int>(std::floor(g.z())));
  }
  return points.empty() ? 0.0
                        : static_cast<double>(sum) / (255.0 * static_cast<double>(points.size()));
}

/// Re-scores the strongest peaks of the blurred search on a sharp field (2 cm cells, 6 cm
/// kernel), each at its best pose of a small local grid (±5 cm, ±5°): the blurred field finds
/// the basins, the sharp one tells the robot from clutter of its size.
void sharpen(const Model& model, const PointCloud& scene, const HeadPosition& head_world,
             const RegistrationSettings& settings, const Stages& stages,
             std::vector<Candidate>& peaks) {
  const ClosenessField field(scene, 0.02, 0.06);
  const std::size_t count = std::min(peaks.size(), kSharpenedPeaks);
  for (std::size_t k = 0; k < count; ++k) {
    if (k % 16 == 0) stages.check("search", k, count);
    Candidate& peak = peaks[k];
    const PointCloud pts =
        capped(settings.visible_only
                   ? select(model.levels[1], facing(model.levels[1], head_world.in(peak.T)))
                   : model.levels[1],
               250);
    double best = -1.0;
    Eigen::Isometry3d best_T = peak.T;
    for (int dyaw = -1; dyaw <= 1; ++dyaw) {
      Eigen::Isometry3d T = peak.T;
      T.linear() =
          peak.T.linear() *
          Eigen::AngleAxisd(dyaw * 5.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      const Eigen::Vector3d origin = T.translation();
      for (int a = -1; a <= 1; ++a)
        for (int b = -1; b <= 1; ++b)
          for (int c = -1; c <= 1; ++c) {
            T.translation() = origin + 0.05 * Eigen::Vector3d(a, b, c);
            const double v = fieldScore(field, pts, T);
            if (v > best) {
              best = v;
              best_T = T;
            }
          }
    }
    peak.T = best_T;
    peak.score = best;
    peak.search_score = best;
  }
  peaks.resize(count);
  std::sort(peaks.begin(), peaks.end(),
            [](const Candidate& x, const Candidate& y) { return x.score > y.score; });
}

std::vector<Candidate> coarseSearch(const Model& model, const PointCloud& scene,
                                    const Eigen::Isometry3d& guess, const HeadPosition& head_world,
                                    const RegistrationSettings& settings, const Stages& stages) {
  const double cell = 0.04, kernel = 0.15, step = 0.1;
  const ClosenessField field(scene, cell, kernel);
  const PointCloud& coarse_model = model.levels[0];
  const int yaws =
      std::max(1, static_cast<int>(std::lround(360.0 / std::max(1.0, settings.yaw_step_deg))));
  const int reach = static_cast<int>(std::floor(settings.search_extent_m / step + 1e-9));
  const int step_cells = static_cast<int>(std::lround(step / cell));
  const int side = 2 * reach + 1;
  std::vector<Candidate> all;
  std::vector<int> base;
  std::vector<int> scores(static_cast<std::size_t>(side) * side * side);
  for (int k = 0; k < yaws; ++k) {
    stages.check("search", static_cast<std::size_t>(k), static_cast<std::size_t>(yaws));
    const double yaw = 2.0 * M_PI * k / yaws;
    Eigen::Isometry3d T = guess;
    T.linear() =
        guess.linear() * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d head_base = head_world.in(T);
    const PointCloud pts =
        capped(settings.visible_only ? select(coarse_model, facing(coarse_model, head_base))
                                     : coarse_model,
               240);
    if (pts.empty()) continue;
    base.clear();
    for (const auto& p : pts.points) {
      const Eigen::Vector3f g = ((T.cast<float>() * p) - field.origin()) / static_cast<float>(cell);
      base.push_back(static_cast<int>(std::floor(g.x())));
      base.push_back(static_cast<int>(std::floor(g.y())));
      base.push_back(static_cast<int>(std::floor(g.z())));
    }
    std::fill(scores.begin(), scores.end(), 0);
    for (int a = 0; a < side; ++a)
      for (int b = 0; b < side; ++b)
        for (int c = 0; c < side; ++c) {
          const int ox = (a - reach) * step_cells, oy = (b - reach) * step_cells,
                    oz = (c - reach) * step_cells;
          int sum = 0;
          for (std::size_t i = 0; i < base.size(); i += 3)
            sum += field.at(base[i] + ox, base[i + 1] + oy, base[i + 2] + oz);
          scores[(static_cast<std::size_t>(a) * side + b) * side + c] = sum;
        }
    // Local maxima of this yaw's translation grid.
    const double norm = 255.0 * static_cast<double>(pts.size());
    for (int a = 0; a < side; ++a)
      for (int b = 0; b < side; ++b)
        for (int c = 0; c < side; ++c) {
          const int s = scores[(static_cast<std::size_t>(a) * side + b) * side + c];
          if (s == 0) continue;
          bool peak = true;
          for (int da = -1; da <= 1 && peak; ++da)
            for (int db = -1; db <= 1 && peak; ++db)
              for (int dc = -1; dc <= 1 && peak; ++dc) {
                const int x = a + da, y = b + db, z = c + dc;
                if ((da || db || dc) && x >= 0 && y >= 0 && z >= 0 && x < side && y < side &&
                    z < side && scores[(static_cast<std::size_t>(x) * side + y) * side + z] > s)
                  peak = false;
              }
          if (!peak) continue;
          Candidate candidate;
          candidate.T = T;
          candidate.T.translation() +=
              Eigen::Vector3d(a - reach, b - reach, c - reach) * (step_cells * cell);
          candidate.score = s / norm;
          candidate.search_score = candidate.score;
          candidate.yaw = yaw;
          all.push_back(candidate);
        }
  }
  std::sort(all.begin(), all.end(),
            [](const Candidate& x, const Candidate& y) { return x.score > y.score; });
  sharpen(model, scene, head_world, settings, stages, all);
  // Non-maximum suppression in pose space.
  std::vector<Candidate> kept;
  for (const auto& candidate : all) {
    bool distinct = true;
    for (const auto& k : kept)
      if (samePose(candidate.T, k.T, 0.2, 20.0 * M_PI / 180.0)) {
        distinct = false;
        break;
      }
    if (distinct) kept.push_back(candidate);
    if (static_cast<int>(kept.size()) >= std::max(1, settings.hypotheses)) break;
  }
  return kept;
}

// ---------------------------------------------------------------------------------------------

double methodMlsRadius(const RegistrationSettings& settings) {
  if (settings.mls_radius_m >= 0.0) return settings.mls_radius_m;
  return settings.method == RegistrationMethod::Paper ? 0.05 : 0.0;
}

/// What both pipelines share once the inputs are read: the model and the scan around the seed.
struct Context {
  const RegistrationSettings& settings;
  Stages& stages;
  ProgressSink* progress;
  const Eigen::Isometry3d& guess;
  HeadPosition head;  ///< where the headset was
  const Model& model;
  const KdTree& model_tree;   ///< over model.samples (base frame)
  const PointCloud& cropped;  ///< the scan within the crop radius
  const PointCloud& fine;     ///< the same on the finest voxel grid (evaluation, ours)
  const KdTree& fine_tree;
  double inlier = 0.02;  ///< fitness inlier distance, m
};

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
  result.hypotheses = 1;
  result.scene_points = smoothed.size();
  result.model_points = model_cloud.size();
}

/// The finest level of the scan and the 8, 4 and 2 cm levels above it, each from the one below.
struct Pyramid {
  PointCloud smoothed;  ///< the MLS-smoothed fine level, when MLS is on
  Level levels[4];      ///< 0: 8 cm … 3: the finest (its tree unused: Context::fine_tree)
  const PointCloud* aligned = nullptr;  ///< what the fine alignment uses
};

void buildPyramid(const Context& c, Pyramid& pyramid) {
  const double fine_voxel = c.settings.voxel_m > 0.0 ? c.settings.voxel_m : 0.012;
  const double mls_radius = methodMlsRadius(c.settings);
  if (mls_radius > 0.0) {
    MlsResult mls = mlsSmooth(c.fine, {mls_radius, 2}, c.progress);
    if (mls.cancelled) throw Cancelled{};
    pyramid.smoothed = std::move(mls.cloud);
    c.stages.lap("mls");
  }
  pyramid.aligned = mls_radius > 0.0 ? &pyramid.smoothed : &c.fine;
  const double voxels[3] = {0.08, 0.04, 0.02};
  pyramid.levels[3].voxel = fine_voxel;
  pyramid.levels[3].cloud = *pyramid.aligned;
  for (int k = 2; k >= 0; --k) {
    c.stages.check("prepare", 3, 3);
    pyramid.levels[k] = makeLevel(pyramid.levels[k + 1].cloud, std::max(voxels[k], fine_voxel));
  }
}

/// The best few distinct entries of `candidates` by score (sorted in place).
std::vector<Candidate> bestDistinct(std::vector<Candidate>& candidates, std::size_t count) {
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& x, const Candidate& y) { return x.score > y.score; });
  std::vector<Candidate> kept;
  for (const auto& candidate : candidates) {
    bool distinct = true;
    for (const auto& k : kept)
      distinct = distinct && !samePose(candidate.T, k.T, 0.05, 5.0 * M_PI / 180.0);
    if (distinct) kept.push_back(candidate);
    if (kept.size() >= count) break;
  }
  return kept;
}

/// Coarse ICP of the search's candidates, 4 DoF about the seed's up: every candidate on the 8 cm
/// level (model points facing the headset), the best 10 on the 4 cm level (with self-occlusion).
/// Returns the best three distinct ones.
std::vector<Candidate> refineCandidates(const Context& c, const Pyramid& pyramid,
                                        std::vector<Candidate>& candidates) {
  const Eigen::Vector3d seed_up = c.guess.linear().col(2);
  const IcpSettings level0{.max_correspondence_m = 0.25,
                           .kernel_scale_m = 0.05,
                           .trim_fraction = 0.2,
                           .max_iterations = 12,
                           .min_step_m = 1e-3,
                           .min_step_rad = 1e-3,
                           .planar = true,
                           .up = seed_up};
  const IcpSettings level1{.max_correspondence_m = 0.10,
                           .kernel_scale_m = 0.02,
                           .trim_fraction = 0.15,
                           .max_iterations = 12,
                           .min_step_m = 5e-4,
                           .min_step_rad = 5e-4,
                           .planar = true,
                           .up = seed_up};
  const Model& model = c.model;
  const bool visible = c.settings.visible_only;
  const Level* levels = pyramid.levels;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    c.stages.check("refine", k, 2 * candidates.size());
    Candidate& candidate = candidates[k];
    const Eigen::Vector3d head = c.head.in(candidate.T);
    const PointCloud pts = capped(
        visible ? select(model.levels[0], facing(model.levels[0], head)) : model.levels[0], 300);
    const IcpResult icp = pointToPlaneIcp(
        {&pts, nullptr, &levels[0].cloud.points, &levels[0].tree, c.progress}, candidate.T, level0);
    if (icp.cancelled) throw Cancelled{};
    candidate.T = icp.T_scene_model;
    candidate.iterations += icp.iterations;
    const PointCloud check = capped(
        visible ? select(model.levels[1], facing(model.levels[1], head)) : model.levels[1], 700);
    candidate.score = fitnessOf(check, levels[1].tree, candidate.T, 0.04);
  }
  std::vector<Candidate> shortlist = bestDistinct(candidates, 10);
  for (std::size_t k = 0; k < shortlist.size(); ++k) {
    c.stages.check("refine", candidates.size() + k, 2 * candidates.size());
    Candidate& candidate = shortlist[k];
    const Eigen::Vector3d head = c.head.in(candidate.T);
    const PointCloud pts =
        capped(visible ? select(model.levels[1], visibleFrom(model, model.levels[1], head))
                       : model.levels[1],
               700);
    const IcpResult icp = pointToPlaneIcp(
        {&pts, nullptr, &levels[1].cloud.points, &levels[1].tree, c.progress}, candidate.T, level1);
    if (icp.cancelled) throw Cancelled{};
    candidate.T = icp.T_scene_model;
    candidate.iterations += icp.iterations;
    candidate.score = fitnessOf(pts, levels[1].tree, candidate.T, 0.04);
  }
  return bestDistinct(shortlist, 3);
}

/// The floor: the largest plane within 10° of level (refined by least squares on the finest
/// level); nullopt when there is none.
std::optional<Eigen::Vector4d> findFloor(const Context& c, const PlaneRemovalResult& planes) {
  const Eigen::Vector3d seed_up = c.guess.linear().col(2);
  std::optional<Eigen::Vector4d> floor;
  std::size_t most = 0;
  for (std::size_t k = 0; k < planes.planes.size(); ++k) {
    const Eigen::Vector3d n = planes.planes[k].head<3>();
    if (std::abs(n.dot(seed_up)) < std::cos(10.0 * M_PI / 180.0) || planes.inliers[k] <= most)
      continue;
    most = planes.inliers[k];
    Eigen::Vector4d plane = refinePlane(c.fine, refinePlane(c.fine, planes.planes[k], 0.03), 0.02);
    if (plane.head<3>().dot(seed_up) < 0.0) plane = -plane;
    floor = plane;
  }
  return floor;
}

/// Expected 1σ errors of a fine ICP result from σ²·H⁻¹ over ξ = (ω, v): the rotation (worst
/// axis) and the base origin's translation δt = ω × t + v (worst axis).
void expectedPrecision(const IcpResult& icp, const Eigen::Isometry3d& T, bool planar,
                       const Eigen::Vector3d& up, RegistrationResult& result) {
  const double s2 = icp.residual_rms_m * icp.residual_rms_m;
  Eigen::Matrix<double, 6, 6> H = icp.information;
  if (planar) {  // only θ (row 0) and v: fill the unused rows with identity
    H.row(1).setZero();
    H.row(2).setZero();
    H.col(1).setZero();
    H.col(2).setZero();
    H(1, 1) = H(2, 2) = 1.0;
  }
  const Eigen::FullPivLU<Eigen::Matrix<double, 6, 6>> lu(H);
  if (!lu.isInvertible() || !(s2 > 0.0)) return;
  Eigen::Matrix<double, 6, 6> cov = s2 * lu.inverse();
  Eigen::Matrix<double, 6, 6> map = Eigen::Matrix<double, 6, 6>::Identity();
  if (planar) {  // ω = θ·up
    cov.row(1).setZero();
    cov.row(2).setZero();
    cov.col(1).setZero();
    cov.col(2).setZero();
    map.block<3, 1>(0, 0) = up;
    map(1, 1) = map(2, 2) = 0.0;
  }
  const Eigen::Matrix<double, 6, 6> full = map * cov * map.transpose();
  const Eigen::Vector3d t = T.translation();
  Eigen::Matrix3d skew;
  skew << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  Eigen::Matrix<double, 3, 6> Jt;
  Jt << -skew, Eigen::Matrix3d::Identity();
  auto worst = [](const Eigen::Matrix3d& m) {
    return std::sqrt(
        std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(m).eigenvalues().maxCoeff()));
  };
  result.sigma_translation_mm = 1000.0 * worst(Jt * full * Jt.transpose());
  result.sigma_rotation_deg = 180.0 / M_PI * worst(full.topLeftCorner<3, 3>());
}

/// Our pipeline after preparation: search, coarse refinement, fine alignment of the finalists
/// (scored by support, the winner polished at full resolution), ambiguity.
void alignOurs(const Context& c, RegistrationResult& result) {
  Pyramid pyramid;
  buildPyramid(c, pyramid);
  const PointCloud& aligned = *pyramid.aligned;
  result.scene_points = aligned.size();
  c.stages.lap("pyramid");

  // Large planes (floor, walls, table tops) are never the robot: the search ignores them.
  PlaneRemovalSettings plane_settings;
  plane_settings.seed = c.settings.seed;
  plane_settings.min_points = 187;  // 0.3 m² on the 4 cm level
  const PlaneRemovalResult planes = removeLargePlanes(pyramid.levels[1].cloud, plane_settings);
  const PointCloud& search_scene = planes.rest.size() >= 30 ? planes.rest : pyramid.levels[1].cloud;
  std::vector<Candidate> candidates =
      coarseSearch(c.model, search_scene, c.guess, c.head, c.settings, c.stages);
  c.stages.lap("search");
  if (candidates.empty())
    throw std::runtime_error("the search found no pose that touches the scan");

  std::vector<Candidate> finalists = refineCandidates(c, pyramid, candidates);
  c.stages.lap("refine");

  // A level floor fixes the base's z axis (the robot stands on it): the fine alignment keeps
  // 4 DoF about its normal, and the floor's points stay out of it.
  const std::optional<Eigen::Vector4d> floor = findFloor(c, planes);
  result.floor_found = floor.has_value();
  const std::vector<Eigen::Vector4d> floor_planes =
      floor ? std::vector<Eigen::Vector4d>{*floor} : std::vector<Eigen::Vector4d>{};
  const bool level = floor.has_value() && c.settings.level_floor;
  const Eigen::Vector3d up = level ? Eigen::Vector3d(floor->head<3>()) : c.guess.linear().col(2);
  const IcpSettings medium_icp{.max_correspondence_m = 0.05,
                               .kernel_scale_m = 0.015,
                               .trim_fraction = 0.1,
                               .max_iterations = 15,
                               .min_step_m = 1e-4,
                               .min_step_rad = 1e-4,
                               .planar = level,
                               .up = up};
  const IcpSettings fine_icp{.max_correspondence_m = 0.05,
                             .kernel_scale_m = 0.03,
                             .trim_fraction = c.settings.trim_fraction,
                             .max_iterations = 30,
                             .min_step_m = 1e-5,
                             .min_step_rad = 1e-5,
                             .planar = level,
                             .up = up,
                             .pairing = IcpPairing::SceneToModel};
  IcpSettings rank_icp = fine_icp;
  rank_icp.max_iterations = 15;
  rank_icp.min_step_m = rank_icp.min_step_rad = 1e-4;
  const Model& model = c.model;
  const Level& level2 = pyramid.levels[2];
  for (std::size_t k = 0; k < finalists.size(); ++k) {
    c.stages.check("icp", k, finalists.size());
    Candidate& candidate = finalists[k];
    if (level)  // tip the candidate's z onto the floor normal
      candidate.T.linear() =
          Eigen::Quaterniond::FromTwoVectors(candidate.T.linear().col(2), up).toRotationMatrix() *
          candidate.T.linear();
    // The 2 cm level, model to scene (visible model points).
    const PointCloud medium = capped(
        c.settings.visible_only
            ? select(model.levels[2], visibleFrom(model, model.levels[2], c.head.in(candidate.T)))
            : model.levels[2],
        1500);
    IcpResult icp =
        pointToPlaneIcp({&medium, nullptr, &level2.cloud.points, &level2.tree, c.progress},
                        candidate.T, medium_icp);
    if (icp.cancelled) throw Cancelled{};
    candidate.T = icp.T_scene_model;
    candidate.iterations += icp.iterations;
    // Scene to model needs no visibility: every scan point of the robot has its partner on the
    // whole (exterior) surface.
    const std::vector<Eigen::Vector3f> near =
        capped(offPlanes(sceneNear(aligned, model, candidate.T, 0.1), floor_planes, 0.02), 3000);
    icp = pointToPlaneIcp({&model.samples, &c.model_tree, &near, nullptr, c.progress}, candidate.T,
                          rank_icp);
    if (icp.cancelled) throw Cancelled{};
    candidate.T = icp.T_scene_model;
    candidate.iterations += icp.iterations;
    candidate.converged = icp.converged;
    candidate.score = supportOf(
        capped(offPlanes(sceneNear(c.fine, model, candidate.T, 0.05), floor_planes, 0.02), 6000),
        model.samples, c.model_tree, candidate.T);
  }
  for (const auto& candidate : candidates)
    result.candidates.push_back({candidate.T, candidate.search_score, candidate.score, false});
  for (const auto& finalist : finalists)
    result.candidates.push_back({finalist.T, finalist.search_score, finalist.score, true});

  // The best supported wins; the runner-up among the poses of other basins (15 cm / 15° away)
  // gives the ambiguity.
  std::size_t chosen = 0;
  for (std::size_t k = 1; k < finalists.size(); ++k)
    if (finalists[k].score > finalists[chosen].score) chosen = k;
  double second = 0.0;
  for (std::size_t k = 0; k < finalists.size(); ++k)
    if (k != chosen && !samePose(finalists[k].T, finalists[chosen].T, 0.15, 15.0 * M_PI / 180.0))
      second = std::max(second, finalists[k].score);
  Candidate& winner = finalists[chosen];
  // The winner at full resolution: every scan point near the robot (up to 20,000), first a
  // strided 4,000 of them (cheap iterations go the long way).
  const std::vector<Eigen::Vector3f> near =
      capped(offPlanes(sceneNear(aligned, model, winner.T, 0.1), floor_planes, 0.02), 20000);
  const std::vector<Eigen::Vector3f> sparse = capped(near, 4000);
  IcpResult icp = pointToPlaneIcp({&model.samples, &c.model_tree, &sparse, nullptr, c.progress},
                                  winner.T, fine_icp);
  if (icp.cancelled) throw Cancelled{};
  icp = pointToPlaneIcp({&model.samples, &c.model_tree, &near, nullptr, c.progress},
                        icp.T_scene_model, fine_icp);
  if (icp.cancelled) throw Cancelled{};
  winner.T = icp.T_scene_model;
  winner.iterations += icp.iterations;
  winner.converged = icp.converged;
  expectedPrecision(icp, winner.T, level, up, result);
  c.stages.lap("icp");

  result.T_world_base = winner.T;
  result.iterations = winner.iterations;
  result.converged = winner.converged;
  result.ambiguity = winner.score > 0.0 ? second / winner.score : 1.0;
  result.hypotheses = static_cast<int>(candidates.size());
}

/// The metrics both methods report, on the same data: fitness, coverage, RMS, explained.
void evaluate(const Context& c, RegistrationResult& result) {
  const Eigen::Isometry3d& T = result.T_world_base;
  const Model& model = c.model;
  const std::vector<char> mask =
      c.settings.visible_only ? visibleFrom(model, c.head.in(T)) : std::vector<char>{};
  const PointCloud visible = select(model.samples, mask);
  const KdTree visible_tree(visible.points);
  result.fitness = fitnessOf(capped(visible, 4000), c.fine_tree, T, c.inlier);
  result.overlap = fitnessOf(capped(model.samples, 4000), c.fine_tree, T, c.inlier);
  result.rms_mm =
      1000.0 * surfaceRms(sceneNear(c.fine, model, T, 0.05), visible, visible_tree, T, 0.025);
  if (c.settings.method == RegistrationMethod::Ours) result.model_points = visible.size();
  // Explained: of the scan points within 6 cm of the posed robot, the share within 2 cm of its
  // surface (and 3 cm of a sample).
  const Eigen::Matrix3f Rt = T.linear().cast<float>().transpose();
  const Eigen::Vector3f t = T.translation().cast<float>();
  std::size_t near = 0, good = 0;
  for (const auto& q : sceneNear(c.fine, model, T, 0.06)) {
    const Eigen::Vector3f local = Rt * (q - t);
    const KdTree::Neighbor nb = c.model_tree.nearest(local, 0.06f * 0.06f);
    if (nb.index < 0) continue;
    ++near;
    const float r = model.samples.normals[nb.index].dot(local - model.samples.points[nb.index]);
    good += nb.distance2 < 0.03f * 0.03f && std::abs(r) < 0.02f;
  }
  result.explained = near ? static_cast<double>(good) / static_cast<double>(near) : 0.0;
}

}  // namespace

Eigen::Isometry3d seedPose(const Eigen::Vector3d& base_origin, double yaw_rad) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = base_origin;
  return T;
}

const char* methodName(RegistrationMethod method) {
  return method == RegistrationMethod::Paper ? "paper" : "ours";
}

std::string validateRegistration(const Scan& scene, const KinematicModel& kinematics,
                                 const Eigen::VectorXd& q, const Eigen::Isometry3d& guess,
                                 const RegistrationSettings& settings) {
  const std::string name = scene.file.empty() ? "the scan" : scene.file.string();
  if (scene.pointCount() == 0) return name + " is empty: no points to register against";
  if (scene.isMesh()) {
    for (std::size_t i = 0; i < scene.mesh.vertices.size(); ++i)
      if (!scene.mesh.vertices[i].allFinite())
        return name + ": vertex " + std::to_string(i) + " of " +
               std::to_string(scene.mesh.vertices.size()) + " is not finite (NaN or infinite)";
  } else if (const long bad = firstNonFinite(scene.cloud); bad >= 0) {
    return name + ": point " + std::to_string(bad) + " of " + std::to_string(scene.cloud.size()) +
           " is not finite (NaN or infinite)";
  }
  if (q.size() != kinematics.dof())
    return "expected " + std::to_string(kinematics.dof()) + " joint values, got " +
           std::to_string(q.size());
  if (!q.allFinite()) return "the joint values are not all finite";
  if (!guess.matrix().allFinite()) return "the guess is not finite";
  const Eigen::Matrix3d R = guess.linear();
  if (!(R.transpose() * R).isIdentity(1e-3) || R.determinant() < 0.0)
    return "the guess is not a rigid transform (its rotation is not orthonormal)";
  if (settings.head_world && !settings.head_world->allFinite())
    return "the head position is not finite";
  if (settings.crop_radius_m < 0.0 || !std::isfinite(settings.crop_radius_m))
    return "the crop radius must be positive";
  if (!std::isfinite(settings.mls_radius_m)) return "the MLS radius must be finite";
  if (settings.model_points < 100) return "at least 100 model points are needed";
  return {};
}

QualityGate qualityGate(const RegistrationResult& result, const RegistrationSettings& settings) {
  QualityGate gate;
  char text[200];
  if (result.status != RegistrationStatus::Ok) {
    gate.failed = "status";
    gate.reason = result.message;
  } else if (!(result.fitness >= settings.min_fitness)) {
    gate.failed = "fitness";
    std::snprintf(text, sizeof text,
                  "fitness %.2f is below %.2f: the model does not match the scan", result.fitness,
                  settings.min_fitness);
    gate.reason = text;
  } else if (!(result.rms_mm <= settings.max_rms_mm)) {
    gate.failed = "rms";
    std::snprintf(text, sizeof text, "RMS %.1f mm exceeds %.1f mm", result.rms_mm,
                  settings.max_rms_mm);
    gate.reason = text;
  } else if (!(result.explained >= settings.min_explained)) {
    gate.failed = "explained";
    std::snprintf(text, sizeof text,
                  "only %.0f%% of the scan near the robot lies on it (need %.0f%%): misaligned",
                  100.0 * result.explained, 100.0 * settings.min_explained);
    gate.reason = text;
  } else if (std::isfinite(result.ambiguity) && result.ambiguity > settings.max_ambiguity) {
    gate.failed = "ambiguity";
    std::snprintf(text, sizeof text, "ambiguous: another pose fits %.0f%% as well (limit %.0f%%)",
                  100.0 * result.ambiguity, 100.0 * settings.max_ambiguity);
    gate.reason = text;
  } else {
    gate.accepted = true;
  }
  return gate;
}

RegistrationResult registerRobot(const Scan& scene, const RobotModel& robot,
                                 const KinematicModel& kinematics, const Eigen::VectorXd& q,
                                 const Eigen::Isometry3d& guess,
                                 const RegistrationSettings& settings, ProgressSink* progress) {
  RegistrationResult result;
  result.T_world_base = guess;
  result.ambiguity = std::numeric_limits<double>::quiet_NaN();
  Stages stages(result.time_ms, progress);
  auto finish = [&](RegistrationStatus status, const std::string& message) {
    result.status = status;
    result.message = message;
    if (status != RegistrationStatus::Ok) result.T_world_base = guess;
    result.gate = qualityGate(result, settings);
    result.total_ms = stages.totalMs();
    return result;
  };
  if (std::string problem = validateRegistration(scene, kinematics, q, guess, settings);
      !problem.empty())
    return finish(RegistrationStatus::InvalidInput, problem);
  const bool paper = settings.method == RegistrationMethod::Paper;
  try {
    // The model.
    stages.check("model", 0, 1);
    const Model model = buildModel(robot, kinematics, q, settings, settings.model_points);
    if (model.samples.empty())
      return finish(RegistrationStatus::InvalidInput, "the robot model has no surface to register");
    const KdTree model_tree(model.samples.points);
    stages.lap("model");

    // The scan around the seed.
    const double crop = settings.crop_radius_m > 0.0 ? settings.crop_radius_m
                        : paper                      ? 2.5
                                : model.radius + std::sqrt(3.0) * settings.search_extent_m + 0.1;
    const PointCloud cropped = cropScene(scene, guess.translation(), crop, settings, stages);
    if (cropped.size() < 50)
      return finish(RegistrationStatus::InvalidInput,
                    "only " + std::to_string(cropped.size()) + " scan points lie within " +
                        std::to_string(crop).substr(0, 4) + " m of the seed " +
                        describe(guess.translation()) + ": is the seed near the robot?");
    const double thickness = std::sqrt(std::max(0.0, covarianceEigenvalues(cropped)[0]));
    if (thickness < 0.02)
      return finish(RegistrationStatus::InvalidInput,
                    "the scan near the seed is planar (thickness " +
                        std::to_string(static_cast<int>(1000.0 * thickness)) +
                        " mm): no robot to register against");
    stages.check("prepare", 1, 3);
    const PointCloud fine =
        voxelDownsample(cropped, settings.voxel_m > 0.0 ? settings.voxel_m : 0.012);
    stages.check("prepare", 2, 3);
    const KdTree fine_tree(fine.points);
    const double spacing = medianSpacing(fine, fine_tree);
    Context context{settings, stages,     progress, guess, HeadPosition{settings.head_world},
                    model,    model_tree, cropped,  fine,  fine_tree};
    context.inlier = settings.inlier_distance_m > 0.0 ? settings.inlier_distance_m
                                                      : std::clamp(1.5 * spacing, 0.02, 0.05);
    result.inlier_distance_m = context.inlier;
    stages.lap("prepare");

    if (paper)
      alignPaper(context, posedRobotMesh(robot, kinematics, q, settings.geometry), result);
    else
      alignOurs(context, result);
    evaluate(context, result);
    stages.lap("evaluate");
  } catch (const Cancelled&) {
    return finish(RegistrationStatus::Cancelled, "cancelled");
  } catch (const std::runtime_error& e) {
    return finish(RegistrationStatus::InvalidInput, e.what());
  }
  return finish(RegistrationStatus::Ok, "");
}

}  // namespace hg
