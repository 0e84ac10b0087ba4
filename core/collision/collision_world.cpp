#include "core/collision/collision_world.hpp"

#include <fcl/fcl.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <random>
#include <sstream>
#include <unordered_map>

#include "core/collision/allowed_pairs.hpp"
#include "core/common/error.hpp"

namespace hg {
namespace {

using Bvh = fcl::BVHModel<fcl::OBBRSSd>;

std::shared_ptr<Bvh> buildBvh(const TriangleMesh& mesh) {
  auto bvh = std::make_shared<Bvh>();
  bvh->beginModel(static_cast<int>(mesh.triangles.size()), static_cast<int>(mesh.vertices.size()));
  for (const auto& t : mesh.triangles)
    bvh->addTriangle(mesh.vertices[t[0]].cast<double>(), mesh.vertices[t[1]].cast<double>(),
                     mesh.vertices[t[2]].cast<double>());
  bvh->endModel();
  return bvh;
}

struct LinkObject {
  std::string name;
  int link = -1;       ///< RobotModel::links index
  int frame = -1;      ///< KinematicModel frame
  bool moves = false;  ///< some joint moves it (a link fixed to the base never nears the scene)
  TriangleMesh mesh;
  std::shared_ptr<Bvh> bvh;
  std::unique_ptr<fcl::CollisionObjectd> object;
};

struct SceneObject {
  std::string name;
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  std::unique_ptr<fcl::CollisionObjectd> object;
};

/// Merged collision geometry (visual where a link has none) in the link frame.
TriangleMesh linkGeometry(const Link& link) {
  const auto& parts = link.collisions.empty() ? link.visuals : link.collisions;
  TriangleMesh out;
  for (const LinkGeometry& part : parts) {
    TriangleMesh posed = part.mesh;
    const Eigen::Isometry3f T = part.T_link_geometry.cast<float>();
    for (auto& v : posed.vertices) v = T * v;
    out.append(posed);
  }
  return out;
}

/// Keeps the points with at least `min_neighbours` others within `radius` (a voxel hash).
std::vector<Eigen::Vector3f> dropIsolated(const std::vector<Eigen::Vector3f>& points, double radius,
                                          int min_neighbours) {
  if (min_neighbours <= 0 || !(radius > 0)) return points;
  auto key = [radius](const Eigen::Vector3f& p, int dx, int dy, int dz) {
    const auto cell = [radius](float v) {
      return static_cast<std::int64_t>(std::floor(v / radius));
    };
    return ((cell(p.x()) + dx) * 73856093) ^ ((cell(p.y()) + dy) * 19349663) ^
           ((cell(p.z()) + dz) * 83492791);
  };
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> grid;
  for (std::size_t i = 0; i < points.size(); ++i)
    grid[key(points[i], 0, 0, 0)].push_back(static_cast<std::uint32_t>(i));
  const float r2 = static_cast<float>(radius * radius);
  std::vector<Eigen::Vector3f> kept;
  for (std::size_t i = 0; i < points.size(); ++i) {
    int neighbours = 0;
    for (int dx = -1; dx <= 1 && neighbours < min_neighbours; ++dx)
      for (int dy = -1; dy <= 1 && neighbours < min_neighbours; ++dy)
        for (int dz = -1; dz <= 1 && neighbours < min_neighbours; ++dz) {
          const auto it = grid.find(key(points[i], dx, dy, dz));
          if (it == grid.end()) continue;
          for (const std::uint32_t j : it->second)
            if (j != i && (points[j] - points[i]).squaredNorm() <= r2 &&
                ++neighbours >= min_neighbours)
              break;
        }
    if (neighbours >= min_neighbours) kept.push_back(points[i]);
  }
  return kept;
}

}  // namespace

struct CollisionWorld::Impl {
  Impl(const RobotModel& robot_model, const KinematicModel& kinematic_model,
       const CollisionWorldSettings& world_settings)
      : robot(robot_model),
        kinematics(kinematic_model),
        settings(world_settings),
        data(kinematic_model) {
    for (std::size_t l = 0; l < robot.links.size(); ++l) {
      const int frame = kinematics.frameIndex(robot.links[l].name);
      if (frame < 0) continue;
      TriangleMesh mesh = linkGeometry(robot.links[l]);
      if (mesh.empty()) continue;
      LinkObject object;
      object.name = robot.links[l].name;
      object.link = static_cast<int>(l);
      object.frame = frame;
      for (int i = 0; i < kinematics.dof(); ++i)
        object.moves = object.moves || kinematics.moves[i][frame];
      object.bvh = buildBvh(mesh);
      object.mesh = std::move(mesh);
      object.object = std::make_unique<fcl::CollisionObjectd>(object.bvh);
      links.push_back(std::move(object));
    }
    if (links.empty())
      throw LoadError(robot.source_file.string(), 0, "collision world",
                      "no link of robot '" + robot.name + "' has visual or collision geometry");
    computeReach();
    rebuildNames();
    buildSelfPairs();
  }

  void computeReach() {
    double chain = 0.0;
    for (const auto& frame : kinematics.frames) chain += frame.p_parent_joint.norm();
    double radius = 0.0;
    for (const LinkObject& l : links)
      for (const auto& v : l.mesh.vertices) radius = std::max(radius, double(v.norm()));
    reach = 2.0 * (chain + radius);
  }

  void rebuildNames() {
    names.clear();
    for (const LinkObject& l : links) names.push_back(l.name);
    names.push_back("scan");
    for (const SceneObject& b : boxes) names.push_back(b.name);
  }

  int scanIndex() const { return static_cast<int>(links.size()); }

  void pose(const Eigen::VectorXd& q) {
    forwardKinematics(kinematics, data, q);
    for (LinkObject& l : links) {
      l.object->setTransform(data.T_base_link[l.frame]);
      l.object->computeAABB();
    }
  }

  /// Object of index i (link, scan or box); nullptr for an empty scan.
  fcl::CollisionObjectd* object(int i) {
    const int n = static_cast<int>(links.size());
    if (i < n) return links[i].object.get();
    if (i == n) return scan.object.get();
    return boxes[i - n - 1].object.get();
  }

  void buildSelfPairs() {
    PairSampling sampling;
    sampling.objects = static_cast<int>(links.size());
    sampling.samples = settings.pair_samples;
    for (int a = 0; a < sampling.objects; ++a) {
      // Adjacent: the nearest link with geometry up the tree.
      int link = links[a].link;
      while (true) {
        const int joint = robot.parentJoint(link);
        if (joint < 0) break;
        link = robot.joints[joint].parent_link;
        const auto it = std::find_if(links.begin(), links.end(),
                                     [link](const LinkObject& o) { return o.link == link; });
        if (it != links.end()) {
          sampling.adjacent.emplace_back(static_cast<int>(it - links.begin()), a);
          break;
        }
      }
    }
    std::mt19937 rng(20261217);
    sampling.pose = [this, &rng](int sample) {
      if (sample == 0) rng.seed(20261217);
      Eigen::VectorXd q(kinematics.dof());
      for (int i = 0; i < q.size(); ++i) {
        const double lo = std::isfinite(kinematics.lower[i]) ? kinematics.lower[i] : -M_PI;
        const double hi = std::isfinite(kinematics.upper[i]) ? kinematics.upper[i] : M_PI;
        q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
      }
      pose(q);
    };
    sampling.touching = [this](int a, int b) {
      fcl::CollisionRequestd request;
      fcl::CollisionResultd result;
      fcl::collide(links[a].object.get(), links[b].object.get(), request, result);
      return result.isCollision();
    };
    std::vector<std::filesystem::path> files{robot.source_file};
    for (const LinkObject& l : links) {
      const Link& link = robot.links[l.link];
      for (const auto& g : link.collisions.empty() ? link.visuals : link.collisions)
        if (!g.resolved_file.empty()) files.push_back(g.resolved_file);
    }
    std::ostringstream extra;
    extra << "samples=" << settings.pair_samples << " objects=" << links.size();
    for (const LinkObject& l : links) extra << ' ' << l.name;
    const std::filesystem::path dir =
        settings.cache_dir.empty() ? defaultCacheDir() : settings.cache_dir;
    AllowedPairs allowed = cachedAllowedPairs(sampling, dir, pairCacheKey(files, extra.str()));
    self_pairs = std::move(allowed.checked);
    pair_source = std::move(allowed.source);
  }

  /// ∂p/∂q for a point p carried by `frame`, projected on `normal`, added into `gradient`.
  void addPointGradient(int frame, const Eigen::Vector3d& p, const Eigen::Vector3d& normal,
                        double sign, JointVector& gradient) const {
    for (int i = 0; i < kinematics.dof(); ++i) {
      if (!kinematics.moves[i][frame]) continue;
      const Eigen::Vector3d axis = data.joint_axes.col(i);
      const Eigen::Vector3d dp = kinematics.joint_types[i] == JointType::Prismatic
                                     ? axis
                                     : Eigen::Vector3d(axis.cross(p - data.joint_origins.col(i)));
      gradient[i] += sign * normal.dot(dp);
    }
  }

  PairClearance measure(int a, int b) {
    PairClearance pair;
    pair.object_a = a;
    pair.object_b = b;
    pair.self = b < static_cast<int>(links.size());
    pair.stop_m = pair.self ? settings.clearance.self_stop_m : settings.clearance.scene_stop_m;
    pair.gradient.setZero(kinematics.dof());
    fcl::DistanceRequestd request(true);
    fcl::DistanceResultd result;
    fcl::distance(object(a), object(b), request, result);
    pair.distance_m = std::max(result.min_distance, 0.0);
    if (result.min_distance <= 0.0) return pair;  // in contact: no direction (the pair blocks)
    pair.point_a = result.nearest_points[0];
    pair.point_b = result.nearest_points[1];
    const Eigen::Vector3d offset = pair.point_a - pair.point_b;
    if (offset.norm() < 1e-12) return pair;
    const Eigen::Vector3d normal = offset.normalized();
    addPointGradient(links[a].frame, pair.point_a, normal, 1.0, pair.gradient);
    if (pair.self) addPointGradient(links[b].frame, pair.point_b, normal, -1.0, pair.gradient);
    return pair;
  }

  const RobotModel& robot;
  const KinematicModel& kinematics;
  CollisionWorldSettings settings;
  KinematicData data;
  std::vector<LinkObject> links;
  SceneObject scan;
  std::size_t scan_points = 0;
  std::vector<SceneObject> boxes;
  std::vector<std::string> names;
  std::vector<std::pair<int, int>> self_pairs;
  std::string pair_source;
  double reach = 1.0;
};

CollisionWorld::CollisionWorld(const RobotModel& robot, const KinematicModel& kinematics,
                               const CollisionWorldSettings& settings)
    : m_impl(std::make_unique<Impl>(robot, kinematics, settings)) {}

CollisionWorld::~CollisionWorld() = default;

std::size_t CollisionWorld::setScan(const std::vector<Eigen::Vector3f>& points_base,
                                    const Eigen::VectorXd& q_robot) {
  Impl& impl = *m_impl;
  impl.pose(q_robot);
  const double margin = impl.settings.own_points_margin_m;
  auto probe = std::make_shared<fcl::Sphered>(margin);
  fcl::CollisionObjectd sphere(probe);
  TriangleMesh cloud;
  std::size_t own = 0;
  const float e = static_cast<float>(impl.settings.scan_point_size_m);
  std::vector<Eigen::Vector3f> finite;
  finite.reserve(points_base.size());
  for (const Eigen::Vector3f& p : points_base)
    if (p.allFinite()) finite.push_back(p);
  for (const Eigen::Vector3f& p :
       dropIsolated(finite, impl.settings.outlier_radius_m, impl.settings.outlier_min_neighbours)) {
    bool robots = false;
    for (const LinkObject& l : impl.links) {
      const fcl::AABBd& box = l.object->getAABB();
      const Eigen::Vector3d pd = p.cast<double>();
      if ((pd.array() < box.min_.array() - margin).any() ||
          (pd.array() > box.max_.array() + margin).any())
        continue;
      sphere.setTranslation(pd);
      sphere.computeAABB();
      fcl::CollisionRequestd request;
      fcl::CollisionResultd result;
      fcl::collide(&sphere, l.object.get(), request, result);
      if (result.isCollision()) {
        robots = true;
        break;
      }
    }
    if (robots) {
      ++own;
      continue;
    }
    const auto first = static_cast<std::uint32_t>(cloud.vertices.size());
    cloud.vertices.push_back(p);
    cloud.vertices.push_back(p + Eigen::Vector3f(e, 0, 0));
    cloud.vertices.push_back(p + Eigen::Vector3f(0, e, 0));
    cloud.triangles.push_back({first, first + 1, first + 2});
  }
  impl.scan_points = cloud.triangles.size();
  impl.scan = {};
  impl.scan.name = "scan";
  if (!cloud.empty()) {
    impl.scan.geometry = buildBvh(cloud);
    impl.scan.object = std::make_unique<fcl::CollisionObjectd>(impl.scan.geometry);
  }
  return own;
}

int CollisionWorld::addBox(const CollisionBox& box) {
  Impl& impl = *m_impl;
  SceneObject object;
  object.name = box.name.empty() ? "box " + std::to_string(impl.boxes.size() + 1) : box.name;
  object.geometry = std::make_shared<fcl::Boxd>(box.size_m);
  object.object = std::make_unique<fcl::CollisionObjectd>(object.geometry, box.T_base_box);
  impl.boxes.push_back(std::move(object));
  impl.rebuildNames();
  return objectCount() - 1;
}

void CollisionWorld::clearScene() {
  m_impl->scan = {};
  m_impl->scan_points = 0;
  m_impl->boxes.clear();
  m_impl->rebuildNames();
}

std::size_t CollisionWorld::scanPoints() const { return m_impl->scan_points; }
bool CollisionWorld::hasScene() const { return m_impl->scan.object || !m_impl->boxes.empty(); }

ClearanceReport CollisionWorld::query(const Eigen::VectorXd& q) {
  Impl& impl = *m_impl;
  impl.pose(q);
  ClearanceReport report;
  const int n = static_cast<int>(impl.links.size());
  for (int a = 0; a < n; ++a)
    for (int b = n; b < objectCount(); ++b) {
      if (impl.object(b) == nullptr || !impl.links[a].moves) continue;
      report.pairs.push_back(impl.measure(a, b));
      report.scene_m = std::min(report.scene_m, report.pairs.back().distance_m);
    }
  for (const auto& [a, b] : impl.self_pairs) {
    report.pairs.push_back(impl.measure(a, b));
    report.self_m = std::min(report.self_m, report.pairs.back().distance_m);
  }
  std::sort(report.pairs.begin(), report.pairs.end(),
            [](const PairClearance& x, const PairClearance& y) {
              return x.distance_m - x.stop_m < y.distance_m - y.stop_m;
            });
  return report;
}

ClearanceSnapshot CollisionWorld::snapshot(const ClearanceReport& report, const Eigen::VectorXd& q,
                                           double lookahead_m) const {
  ClearanceSnapshot s;
  s.valid = true;
  s.q = q;
  s.slow_down_m = m_impl->settings.clearance.slow_down_m;
  s.reach_m = m_impl->reach;
  for (const PairClearance& p : report.pairs) {
    if (s.count == ClearanceSnapshot::kMaxPairs) break;
    if (p.distance_m > s.slow_down_m + lookahead_m) continue;
    s.pairs[s.count++] = {p.distance_m, p.stop_m, p.gradient, p.object_a, p.object_b};
  }
  return s;
}

double CollisionWorld::distance(const Eigen::VectorXd& q, int object_a, int object_b) {
  Impl& impl = *m_impl;
  impl.pose(q);
  if (impl.object(object_a) == nullptr || impl.object(object_b) == nullptr)
    return std::numeric_limits<double>::infinity();
  fcl::DistanceRequestd request;
  fcl::DistanceResultd result;
  fcl::distance(impl.object(object_a), impl.object(object_b), request, result);
  return std::max(result.min_distance, 0.0);
}

const std::string& CollisionWorld::objectName(int object) const {
  static const std::string none = "nothing";
  if (object < 0 || object >= objectCount()) return none;
  return m_impl->names[static_cast<std::size_t>(object)];
}
int CollisionWorld::objectCount() const { return static_cast<int>(m_impl->names.size()); }
int CollisionWorld::linkObjects() const { return static_cast<int>(m_impl->links.size()); }
int CollisionWorld::scanObject() const { return m_impl->scanIndex(); }
const std::vector<std::pair<int, int>>& CollisionWorld::selfPairs() const {
  return m_impl->self_pairs;
}
const std::string& CollisionWorld::selfPairSource() const { return m_impl->pair_source; }
const TriangleMesh& CollisionWorld::linkMesh(int object) const {
  return m_impl->links.at(static_cast<std::size_t>(object)).mesh;
}
int CollisionWorld::linkFrame(int object) const {
  return m_impl->links.at(static_cast<std::size_t>(object)).frame;
}
const CollisionWorldSettings& CollisionWorld::settings() const { return m_impl->settings; }
double CollisionWorld::reach() const { return m_impl->reach; }

std::string describePair(const CollisionWorld& world, int object_a, int object_b,
                         double distance_m) {
  std::ostringstream out;
  out << world.objectName(object_a) << " \u2194 " << world.objectName(object_b) << ", "
      << std::fixed << std::setprecision(1) << 100.0 * distance_m << " cm";
  return out.str();
}

}  // namespace hg
