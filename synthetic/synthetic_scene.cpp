#include "synthetic/synthetic_scene.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <unordered_map>

#include "core/model/primitives.hpp"
#include "core/registration/depth_image.hpp"
#include "core/registration/kd_tree.hpp"
#include "core/registration/random.hpp"
#include "core/registration/robot_surface.hpp"
#include "core/registration/surface_sampling.hpp"
#include "synthetic/scene_realism.hpp"

namespace hg {
namespace {

/// An axis-aligned box in the cell frame (x forward from the robot, z up, origin on the floor
/// under the base).
struct Box {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
  bool overlaps(const Box& o, double margin) const {
    return (lo.array() - margin < o.hi.array()).all() && (o.lo.array() - margin < hi.array()).all();
  }
  Eigen::Vector3d size() const { return hi - lo; }
  Eigen::Vector3d centre() const { return 0.5 * (lo + hi); }
};

TriangleMesh boxMesh(const Box& box) {
  TriangleMesh mesh = makeBox(box.size().x(), box.size().y(), box.size().z());
  const Eigen::Vector3f c = box.centre().cast<float>();
  for (auto& v : mesh.vertices) v += c;
  return mesh;
}

TriangleMesh cylinderMesh(const Eigen::Vector3d& base, double radius, double height) {
  TriangleMesh mesh = makeCylinder(radius, height, 24);
  const Eigen::Vector3f c = (base + Eigen::Vector3d(0, 0, 0.5 * height)).cast<float>();
  for (auto& v : mesh.vertices) v += c;
  return mesh;
}

void transformMesh(TriangleMesh& mesh, const Eigen::Isometry3d& T) {
  const Eigen::Isometry3f Tf = T.cast<float>();
  for (auto& v : mesh.vertices) v = Tf * v;
}

/// A spatial-mesh-like triangulation of the visible surfaces: every triangle subdivided until its
/// pieces have about `piece_area` m², pieces kept when all three corners are visible.
template <typename Visible>
TriangleMesh visibleMesh(const TriangleMesh& scene, double piece_area, const Visible& visible) {
  TriangleMesh out;
  std::vector<std::uint32_t> grid;
  for (const auto& t : scene.triangles) {
    const Eigen::Vector3f a = scene.vertices[t[0]], b = scene.vertices[t[1]],
                          c = scene.vertices[t[2]];
    const double area = 0.5 * static_cast<double>((b - a).cross(c - a).norm());
    if (!(area > 0.0)) continue;
    const int k = std::clamp(static_cast<int>(std::ceil(std::sqrt(area / piece_area))), 1, 2000);
    // Barycentric grid: vertex (i, j) with i + j ≤ k; −1 marks an invisible vertex.
    grid.assign(static_cast<std::size_t>((k + 1) * (k + 2) / 2), UINT32_MAX);
    auto id = [k](int i, int j) {
      return static_cast<std::size_t>(i * (k + 1) - i * (i - 1) / 2 + j);
    };
    for (int i = 0; i <= k; ++i)
      for (int j = 0; i + j <= k; ++j) {
        const Eigen::Vector3f p =
            a + (b - a) * (static_cast<float>(i) / k) + (c - a) * (static_cast<float>(j) / k);
        if (!visible(p)) continue;
        grid[id(i, j)] = static_cast<std::uint32_t>(out.vertices.size());
        out.vertices.push_back(p);
      }
    auto emit = [&](std::size_t x, std::size_t y, std::size_t z) {
      if (grid[x] != UINT32_MAX && grid[y] != UINT32_MAX && grid[z] != UINT32_MAX)
        out.triangles.emplace_back(grid[x], grid[y], grid[z]);
    };
    for (int i = 0; i < k; ++i)
      for (int j = 0; i + j < k; ++j) {
        emit(id(i, j), id(i + 1, j), id(i, j + 1));
        if (i + j + 1 < k) emit(id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
      }
  }
  return out;
}

/// Merges vertices closer than 0.1 mm (shared corners and edges of neighbouring pieces), so the
/// mesh is connected like a spatial mesh and its noise is per vertex.
TriangleMesh weld(const TriangleMesh& mesh) {
  std::unordered_map<std::uint64_t, std::uint32_t> index;
  TriangleMesh out;
  std::vector<std::uint32_t> remap(mesh.vertices.size());
  auto key = [](float x) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::lround(x * 1e4f)) & 0x1fffff);
  };
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3f& v = mesh.vertices[i];
    const std::uint64_t k = (key(v.x()) << 42) | (key(v.y()) << 21) | key(v.z());
    const auto [it, fresh] = index.emplace(k, static_cast<std::uint32_t>(out.vertices.size()));
    if (fresh) out.vertices.push_back(v);
    remap[i] = it->second;
  }
  for (const auto& t : mesh.triangles) {
    const Eigen::Matrix<std::uint32_t, 3, 1> r(remap[t[0]], remap[t[1]], remap[t[2]]);
    if (r[0] != r[1] && r[1] != r[2] && r[0] != r[2]) out.triangles.push_back(r);
  }
  return out;
}

/// The base in the cell frame: tilted about a random horizontal axis and lifted clear of the floor
/// (or onto the plinth). Identity for the ideal variant.
Eigen::Isometry3d baseInCell(const SyntheticSceneSettings& settings, Rng& realism) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (settings.base_tilt_rad > 0.0) {
    const double direction = realism.uniform(0.0, 2.0 * M_PI);
    T.linear() = Eigen::AngleAxisd(settings.base_tilt_rad,
                                   Eigen::Vector3d(std::cos(direction), std::sin(direction), 0))
                     .toRotationMatrix();
  }
  const double lift =
      0.25 * std::sin(settings.base_tilt_rad) + std::max(0.0, settings.plinth_height_m);
  T.translation().z() = lift;
  return T;
}

/// The realistic variant's scan: the headset's fused mesh of what it sees (`all`, the robot's
/// `robot_triangles` first, world frame), warped, noisy, with floating fragments; the cloud is
/// sampled from it.
void headsetScan(const TriangleMesh& all, std::size_t robot_triangles,
                 const std::vector<CubeDepthImage>& cubes,
                 const std::function<bool(const Eigen::Vector3f&)>& visible,
                 const SyntheticSceneSettings& settings, Rng& realism, SyntheticScene& scene) {
  using namespace scene_detail;
  std::vector<Eigen::Vector3f> on_robot;
  std::vector<const CubeDepthImage*> views;
  for (const auto& cube : cubes) views.push_back(&cube);
  TriangleMesh fused = headsetMesh(all, robot_triangles, views, visible, settings.fusion_voxel_m,
                                   settings.grazing_deg * M_PI / 180.0, settings.max_range_m,
                                   realism.next(), &on_robot);
  if (settings.warp_m > 0.0) {
    const Warp warp = Warp::random(realism, settings.warp_m);
    for (auto& v : fused.vertices) v = warp.apply(v);
    scene.T_world_base_warped = rigidFitOfWarp(on_robot, warp) * scene.T_world_base;
    for (auto& p : on_robot) p = warp.apply(p);
    scene.warp_m = settings.warp_m;
  }
  const float sigma = static_cast<float>(settings.noise_m);
  for (auto& v : fused.vertices)
    v += sigma * Eigen::Vector3f(static_cast<float>(realism.normal()),
                                 static_cast<float>(realism.normal()),
                                 static_cast<float>(realism.normal()));
  if (fused.vertices.empty()) return;
  Eigen::Vector3f lo = fused.vertices.front(), hi = lo;
  for (const auto& v : fused.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const double f = scene.outlier_fraction;
  const double clean_area = fused.area();
  scene.mesh = fused;
  if (f > 0.0)
    scene.mesh.append(
        outlierFragments(lo, hi, fused.vertices, f / (1.0 - f) * clean_area, realism));
  SurfaceSamplingSettings sampling;
  sampling.samples = settings.points;
  sampling.normals = false;
  sampling.seed = realism.next();
  scene.cloud = sampleSurface(scene.mesh, sampling);
  const KdTree robot_tree(on_robot);
  for (const auto& p : scene.cloud.points)
    scene.robot_points += robot_tree.nearest(p, 0.03f * 0.03f).index >= 0;
}

}  // namespace

SyntheticSceneSettings realisticSceneSettings(std::uint64_t seed) {
  SyntheticSceneSettings settings;
  settings.seed = seed;
  Rng rng(seed * 7349 + 3);
  settings.mesh = true;
  settings.cables = seed % 2 == 1;
  settings.fusion_voxel_m = rng.uniform(0.02, 0.05);
  settings.grazing_deg = 75.0;
  settings.warp_m = rng.uniform(0.0, 0.02);
  settings.outlier_fraction = rng.uniform(0.02, 0.15);
  settings.base_tilt_rad = rng.uniform(0.0, 2.0) * M_PI / 180.0;
  if (seed % 2 == 0) settings.plinth_height_m = rng.uniform(0.1, 0.4);
  return settings;
}

SyntheticScene makeSyntheticScene(const RobotModel& model, const KinematicModel& kinematics,
                                  const Eigen::VectorXd& q,
                                  const SyntheticSceneSettings& settings) {
  if (q.size() != kinematics.dof())
    throw std::invalid_argument("makeSyntheticScene: " + std::to_string(q.size()) +
                                " joint values for a robot with " +
                                std::to_string(kinematics.dof()) + " joints");
  Rng rng(settings.seed);
  Rng realism(settings.seed * 0x2545f4914f6cdd1dull + 99);  // the ideal variant never draws it
  SyntheticScene scene;
  scene.outlier_fraction = std::clamp(settings.outlier_fraction, 0.0, 0.9);

  // The robot (with its dress pack) in the cell frame; its foot and its overall box.
  TriangleMesh robot = posedRobotMesh(model, kinematics, q, settings.scan_geometry);
  if (robot.empty())
    throw std::invalid_argument(
        "makeSyntheticScene: the robot has no " +
        std::string(settings.scan_geometry == RobotGeometry::Visual ? "visual" : "collision") +
        " mesh");
  if (settings.cables) {
    scene.dress_pack = scene_detail::dressPack(kinematics, q, realism);
    robot.append(scene.dress_pack);
  }
  const Eigen::Isometry3d T_cell_base = baseInCell(settings, realism);
  const float foot_top = static_cast<float>(T_cell_base.translation().z()) + 0.05f;
  if (!T_cell_base.isApprox(Eigen::Isometry3d::Identity())) transformMesh(robot, T_cell_base);
  Box robot_box{robot.vertices.front().cast<double>(), robot.vertices.front().cast<double>()};
  Box foot = robot_box;
  bool have_foot = false;
  for (const auto& v : robot.vertices) {
    robot_box.lo = robot_box.lo.cwiseMin(v.cast<double>());
    robot_box.hi = robot_box.hi.cwiseMax(v.cast<double>());
    if (v.z() < foot_top) {
      if (!have_foot) foot = {v.cast<double>(), v.cast<double>()};
      have_foot = true;
      foot.lo = foot.lo.cwiseMin(v.cast<double>());
      foot.hi = foot.hi.cwiseMax(v.cast<double>());
    }
  }
  if (!have_foot) foot = {Eigen::Vector3d(-0.15, -0.15, 0), Eigen::Vector3d(0.15, 0.15, 0.05)};

  // Ground truth: anywhere near the world origin, any yaw, on a floor 1.4–1.8 m below the headset's
  // start. The whole cell is tilted by at most max_tilt: the headset's gravity error, so the floor
  // stays the base's mounting plane.
  const double yaw = rng.uniform(-M_PI, M_PI);
  const double floor_z = rng.uniform(-1.8, -1.4);
  const Eigen::Vector3d base_xy(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), floor_z);
  const double tilt_dir = rng.uniform(0.0, 2.0 * M_PI);
  const double tilt = rng.uniform(0.0, settings.max_tilt_rad);
  Eigen::Isometry3d T_world_cell = Eigen::Isometry3d::Identity();
  T_world_cell.translation() = base_xy;
  T_world_cell.linear() =
      (Eigen::AngleAxisd(tilt, Eigen::Vector3d(std::cos(tilt_dir), std::sin(tilt_dir), 0)) *
       Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()))
          .toRotationMatrix();
  scene.T_world_base = T_world_cell * T_cell_base;
  scene.T_world_base_warped = scene.T_world_base;
  scene.floor_z_m = floor_z;

  // Headset viewpoints, in front of or beside the robot (the wall is behind it).
  const int views = settings.viewpoints > 0 ? std::min(settings.viewpoints, 2)
                                            : 1 + static_cast<int>(rng.below(2));
  double azimuth = rng.uniform(-100.0, 100.0) * M_PI / 180.0;
  std::vector<Eigen::Vector3d> eyes_cell;
  for (int v = 0; v < views; ++v) {
    if (v > 0) {
      const double step = rng.uniform(30.0, 90.0) * M_PI / 180.0;
      azimuth = azimuth + step <= 100.0 * M_PI / 180.0 ? azimuth + step : azimuth - step;
    }
    const double r = rng.uniform(1.5, 2.5);
    eyes_cell.emplace_back(r * std::cos(azimuth), r * std::sin(azimuth), rng.uniform(1.5, 1.8));
  }
  // Chosen azimuths replace the random ones (the draws above stay, so the rest of the scene
  // is the one the seed makes anyway), at the same distance and height.
  if (!settings.view_azimuths_deg.empty()) {
    const std::size_t chosen = std::min<std::size_t>(settings.view_azimuths_deg.size(), 2);
    eyes_cell.resize(chosen, eyes_cell.front());
    for (std::size_t v = 0; v < chosen; ++v) {
      const double r = eyes_cell[v].head<2>().norm();
      const double a = settings.view_azimuths_deg[v] * M_PI / 180.0;
      eyes_cell[v].head<2>() = r * Eigen::Vector2d(std::cos(a), std::sin(a));
    }
  }

  // The cell, in the cell frame.
  std::vector<Box> obstacles;
  obstacles.push_back({robot_box.lo - Eigen::Vector3d(0.05, 0.05, 0),
                       robot_box.hi + Eigen::Vector3d(0.05, 0.05, 0)});
  TriangleMesh environment;
  const Box floor_box{Eigen::Vector3d(-1.5, -2.6, -0.05), Eigen::Vector3d(3.2, 2.6, 0.0)};
  environment.append(boxMesh(floor_box));
  if (settings.plinth_height_m > 0.0)
    environment.append(
        boxMesh({{foot.lo.x() - 0.05, foot.lo.y() - 0.05, 0.0},
                 {foot.hi.x() + 0.05, foot.hi.y() + 0.05, settings.plinth_height_m}}));
  if (settings.wall) {
    const double gap = std::max(rng.uniform(0.5, 0.9), -robot_box.lo.x() + 0.15);
    const Box wall{Eigen::Vector3d(-gap - 0.1, -2.4, 0.0), Eigen::Vector3d(-gap, 2.4, 2.5)};
    environment.append(boxMesh(wall));
    obstacles.push_back(wall);
  }
  if (settings.table) {
    const double gap = rng.uniform(settings.table_gap_min_m, settings.table_gap_max_m);
    const double width = rng.uniform(1.0, 1.4), depth = rng.uniform(0.6, 0.8);
    const double height = rng.uniform(0.72, 0.8);
    const int first_side = static_cast<int>(rng.below(3));
    const double along = rng.uniform(-0.3, 0.3);
    for (int attempt = 0; attempt < 3; ++attempt) {
      const int side = (first_side + attempt) % 3;  // 0: left (+y), 1: right (−y), 2: front (+x)
      Box top;
      if (side == 0)
        top = {{along - 0.5 * width + 0.2, foot.hi.y() + gap, height - 0.03},
               {along + 0.5 * width + 0.2, foot.hi.y() + gap + depth, height}};
      if (side == 1)
        top = {{along - 0.5 * width + 0.2, foot.lo.y() - gap - depth, height - 0.03},
               {along + 0.5 * width + 0.2, foot.lo.y() - gap, height}};
      if (side == 2)
        top = {{foot.hi.x() + gap, along - 0.5 * width, height - 0.03},
               {foot.hi.x() + gap + depth, along + 0.5 * width, height}};
      Box volume{{top.lo.x(), top.lo.y(), 0.0}, top.hi};
      bool hits = false;
      for (const auto& v : robot.vertices)
        if ((v.cast<double>().array() > volume.lo.array() - 0.02).all() &&
            (v.cast<double>().array() < volume.hi.array() + 0.02).all()) {
          hits = true;
          break;
        }
      if (hits) continue;
      environment.append(boxMesh(top));
      const double leg = 0.05;
      for (int cx = 0; cx < 2; ++cx)
        for (int cy = 0; cy < 2; ++cy) {
          const double x = cx ? top.hi.x() - leg - 0.02 : top.lo.x() + 0.02;
          const double y = cy ? top.hi.y() - leg - 0.02 : top.lo.y() + 0.02;
          environment.append(boxMesh({{x, y, 0.0}, {x + leg, y + leg, height - 0.03}}));
        }
      // Something on the table.
      const double s = rng.uniform(0.08, 0.2);
      const Eigen::Vector3d at(rng.uniform(top.lo.x() + s, top.hi.x() - 2 * s),
                               rng.uniform(top.lo.y() + s, top.hi.y() - 2 * s), height);
      environment.append(
          boxMesh({at, at + Eigen::Vector3d(s, rng.uniform(0.08, 0.25), rng.uniform(0.05, 0.3))}));
      obstacles.push_back(volume);
      scene.table_gap_m = gap;
      break;
    }
  }
  if (settings.clutter) {
    const int count = 3 + static_cast<int>(rng.below(4));
    for (int i = 0, tries = 0; i < count && tries < 200; ++tries) {
      const double r = rng.uniform(0.8, 2.2), a = rng.uniform(-M_PI, M_PI);
      const Eigen::Vector3d c(r * std::cos(a), r * std::sin(a), 0.0);
      const double sx = rng.uniform(0.1, 0.5), sy = rng.uniform(0.1, 0.5),
                   sz = rng.uniform(0.1, 0.6);
      const Box box{c - Eigen::Vector3d(0.5 * sx, 0.5 * sy, 0),
                    c + Eigen::Vector3d(0.5 * sx, 0.5 * sy, sz)};
      if ((box.lo.array() < floor_box.lo.array()).head<2>().any() ||
          (box.hi.array() > floor_box.hi.array()).head<2>().any())
        continue;
      bool clear = true;
      for (const auto& o : obstacles) clear = clear && !box.overlaps(o, 0.05);
      // Nothing stands between a viewpoint and the robot: whoever scans steps around it.
      for (const auto& e : eyes_cell) {
        const Eigen::Vector2d eye = e.head<2>(), p = c.head<2>();
        const double along = std::clamp(p.dot(eye) / eye.squaredNorm(), 0.0, 1.0);
        clear = clear && (p - along * eye).norm() > 0.4 + 0.5 * std::max(sx, sy);
      }
      if (!clear) continue;
      if (rng.uniform() < 0.5)
        environment.append(boxMesh(box));
      else
        environment.append(cylinderMesh(c, 0.25 * (sx + sy), sz));
      obstacles.push_back(box);
      ++i;
    }
  }

  // Everything into the world frame.
  transformMesh(robot, T_world_cell);
  transformMesh(environment, T_world_cell);
  for (const auto& e : eyes_cell) scene.viewpoints.push_back(T_world_cell * e);

  // What the headset sees: line of sight from any viewpoint, within range.
  TriangleMesh all = robot;
  all.append(environment);
  std::vector<CubeDepthImage> cubes;
  for (const auto& eye : scene.viewpoints) {
    cubes.emplace_back(eye, 768);
    cubes.back().render(all);
  }
  const float range2 = static_cast<float>(settings.max_range_m * settings.max_range_m);
  auto visible = [&](const Eigen::Vector3f& p) {
    for (std::size_t v = 0; v < cubes.size(); ++v)
      if ((p - scene.viewpoints[v].cast<float>()).squaredNorm() <= range2 &&
          cubes[v].visible(p, 0.01f))
        return true;
    return false;
  };

  if (settings.fusion_voxel_m > 0.0) {
    headsetScan(all, robot.triangles.size(), cubes, visible, settings, realism, scene);
    return scene;
  }

  const auto outliers = static_cast<std::size_t>(std::round(
      static_cast<double>(settings.points) * std::clamp(settings.outlier_fraction, 0.0, 0.9)));
  const std::size_t wanted = settings.points - outliers;
  const double robot_area = robot.area(), env_area = environment.area();
  std::vector<Eigen::Vector3f> seen;
  std::vector<char> seen_robot;
  double candidates = 4.0 * static_cast<double>(wanted);
  double seen_ratio = 0.0;  ///< visible share of the surface, from the last round
  for (int round = 0; round < 6 && seen.size() < wanted; ++round) {
    seen.clear();
    seen_robot.clear();
    SurfaceSamplingSettings sampling;
    sampling.normals = false;
    sampling.seed = rng.next();
    sampling.samples =
        static_cast<std::size_t>(candidates * robot_area / (robot_area + env_area)) + 1;
    const PointCloud on_robot = sampleSurface(robot, sampling);
    sampling.seed = rng.next();
    sampling.samples =
        static_cast<std::size_t>(candidates * env_area / (robot_area + env_area)) + 1;
    const PointCloud on_env = sampleSurface(environment, sampling);
    for (const auto& p : on_robot.points)
      if (visible(p)) {
        seen.push_back(p);
        seen_robot.push_back(1);
      }
    for (const auto& p : on_env.points)
      if (visible(p)) {
        seen.push_back(p);
        seen_robot.push_back(0);
      }
    seen_ratio = static_cast<double>(seen.size()) / candidates;
    candidates = 1.2 * static_cast<double>(wanted) / std::max(seen_ratio, 1e-3);
  }
  // A uniform subset of what was seen.
  for (std::size_t i = seen.size(); i > 1; --i) {
    const std::size_t j = rng.below(i);
    std::swap(seen[i - 1], seen[j]);
    std::swap(seen_robot[i - 1], seen_robot[j]);
  }
  seen.resize(std::min(seen.size(), wanted));
  seen_robot.resize(seen.size());
  scene.robot_points =
      static_cast<std::size_t>(std::count(seen_robot.begin(), seen_robot.end(), 1));

  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
  for (const auto& p : seen) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const float sigma = static_cast<float>(settings.noise_m);
  auto noisy = [&](const Eigen::Vector3f& p) {
    return Eigen::Vector3f(p.x() + sigma * static_cast<float>(rng.normal()),
                           p.y() + sigma * static_cast<float>(rng.normal()),
                           p.z() + sigma * static_cast<float>(rng.normal()));
  };
  auto outlier = [&]() {
    return Eigen::Vector3f(static_cast<float>(rng.uniform(lo.x(), hi.x())),
                           static_cast<float>(rng.uniform(lo.y(), hi.y())),
                           static_cast<float>(rng.uniform(lo.z(), hi.z())));
  };
  scene.cloud.points.reserve(seen.size() + outliers);
  for (const auto& p : seen) scene.cloud.points.push_back(noisy(p));
  for (std::size_t i = 0; i < outliers && !seen.empty(); ++i)
    scene.cloud.points.push_back(outlier());
  for (std::size_t i = scene.cloud.points.size(); i > 1; --i)
    std::swap(scene.cloud.points[i - 1], scene.cloud.points[rng.below(i)]);

  if (settings.mesh && !seen.empty()) {
    // Visible area from the sampling ratio; pieces sized for about `points` vertices.
    const double visible_area = (robot_area + env_area) * seen_ratio;
    const double piece = std::max(1e-6, 0.5 * visible_area / static_cast<double>(wanted));
    scene.mesh = weld(visibleMesh(all, piece, visible));
    for (auto& v : scene.mesh.vertices) v = noisy(v);
    for (std::size_t i = 0; i < outliers / 3; ++i) {
      const Eigen::Vector3f c = outlier();
      const auto base = static_cast<std::uint32_t>(scene.mesh.vertices.size());
      scene.mesh.vertices.push_back(c);
      scene.mesh.vertices.push_back(c + Eigen::Vector3f(0.03f, 0, 0));
      scene.mesh.vertices.push_back(c + Eigen::Vector3f(0, 0.03f, 0));
      scene.mesh.triangles.emplace_back(base, base + 1, base + 2);
    }
  }
  return scene;
}

}  // namespace hg
