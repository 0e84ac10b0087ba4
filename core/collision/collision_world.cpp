#include "core/collision/collision_world.hpp"

#include <fcl/fcl.h>

#include <algorithm>
#include <array>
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
  double radius = 0.0, length = 0.0;  ///< an operator part's shape, to know when it changes
  Eigen::Vector3d core_a = Eigen::Vector3d::Zero(), core_b = Eigen::Vector3d::Zero();  ///< its
  ///< core, base frame: the centre (a = b) or the capsule's axis; the surface lies radius out
};

/// The point of segment a–b nearest to p.
Eigen::Vector3d nearestOnSegment(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                 const Eigen::Vector3d& p) {
  const Eigen::Vector3d ab = b - a;
  const double l2 = ab.squaredNorm();
  if (l2 < 1e-18) return a;
  return a + std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) * ab;
}

constexpr int kOperatorParts = 4;  ///< head, body, left hand, right hand
const char* const kOperatorNames[kOperatorParts] = {
    "operator's head", "operator's body", "operator's left hand", "operator's right hand"};

/// Moves a sphere of `radius` to `centre` (a new shape only when the radius changes); none:
/// the part leaves the world.
void placeSphere(SceneObject& part, const std::optional<Eigen::Vector3d>& centre, double radius) {
  if (!centre || !(radius > 0.0)) {
    part.object.reset();
    return;
  }
  if (!part.object || part.radius != radius) {
    part.geometry = std::make_shared<fcl::Sphered>(radius);
    part.object = std::make_unique<fcl::CollisionObjectd>(part.geometry);
    part.radius = radius;
  }
  part.object->setTransform(Eigen::Isometry3d(Eigen::Translation3d(*centre)));
  part.object->computeAABB();
  part.core_a = part.core_b = *centre;
}

/// Moves a capsule of `radius` onto the axis top–bottom (FCL's capsule lies along its z axis,
/// centred).
void placeCapsule(SceneObject& part, const std::optional<Eigen::Vector3d>& top,
                  const std::optional<Eigen::Vector3d>& bottom, double radius) {
  if (!top || !bottom || !(radius > 0.0)) {
    part.object.reset();
    return;
  }
  const Eigen::Vector3d axis = *top - *bottom;
  const double length = axis.norm();
  if (!part.object || part.radius != radius || std::abs(part.length - length) > 1e-4) {
    part.geometry = std::make_shared<fcl::Capsuled>(radius, length);
    part.object = std::make_unique<fcl::CollisionObjectd>(part.geometry);
    part.radius = radius;
    part.length = length;
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (length > 1e-9)
    T.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis / length)
                     .toRotationMatrix();
  T.translation() = 0.5 * (*top + *bottom);
  part.object->setTransform(T);
  part.object->computeAABB();
  part.core_a = *top;
  part.core_b = *bottom;
}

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
    for (const char* part : kOperatorNames) names.push_back(part);
    for (const SceneObject& b : boxes) names.push_back(b.name);
  }

  int scanIndex() const { return static_cast<int>(links.size()); }
  bool isOperator(int i) const { return i > scanIndex() && i <= scanIndex() + kOperatorParts; }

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
    if (i <= n + kOperatorParts) return operator_parts[i - n - 1].object.get();
    return boxes[i - n - 1 - kOperatorParts].object.get();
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

  /// The closest points of link `a` and operator part `b`. FCL's mesh–primitive distance
  /// returns the mesh's point in the mesh's own frame for some primitives and in the world for
  /// others: of the candidates, the link point is the one that lies distance + radius from the
  /// part's core; the part's point lies radius out from the core towards it.
  void operatorPoints(int a, int b, PairClearance& pair) const {
    const SceneObject& part = operator_parts[static_cast<std::size_t>(b - scanIndex() - 1)];
    const Eigen::Isometry3d T_base_link = links[a].object->getTransform();
    const Eigen::Vector3d candidates[] = {pair.point_a, T_base_link * pair.point_a, pair.point_b,
                                          T_base_link * pair.point_b};
    double best = INFINITY;
    for (const Eigen::Vector3d& p : candidates) {
      const Eigen::Vector3d core = nearestOnSegment(part.core_a, part.core_b, p);
      const double error = std::abs((p - core).norm() - part.radius - pair.distance_m);
      if (error >= best) continue;
      best = error;
      pair.point_a = p;
      const Eigen::Vector3d out = p - core;
      pair.point_b =
          out.norm() > 1e-12 ? Eigen::Vector3d(core + part.radius * out.normalized()) : core;
    }
  }

  /// The scan's placement bound at this pair: a rigid error (t, θ) of the scan's pose moves a
  /// point r from the base origin by at most t + θ·r; the true obstacle lies within r ≤ |a| + d.
  void addScanBound(PairClearance& pair) const {
    const double r = pair.point_a.norm() + pair.distance_m;
    pair.bound_m = settings.scan_bound_m + settings.scan_bound_rad * r;
    pair.stop_m += pair.bound_m;
    pair.slow_down_m += pair.bound_m;
  }

  PairClearance measure(int a, int b) {
    PairClearance pair;
    pair.object_a = a;
    pair.object_b = b;
    pair.self = b < static_cast<int>(links.size());
    pair.stop_m = pair.self ? settings.clearance.self_stop_m : settings.clearance.scene_stop_m;
    pair.slow_down_m = settings.clearance.slow_down_m;
    if (isOperator(b)) {
      pair.stop_m = operator_band.stop_m;
      pair.slow_down_m = operator_band.slow_down_m;
    }
    pair.gradient.setZero(kinematics.dof());
    fcl::DistanceRequestd request(true);
    fcl::DistanceResultd result;
    fcl::distance(object(a), object(b), request, result);
    pair.distance_m = std::max(result.min_distance, 0.0);
    if (result.min_distance <= 0.0) {  // in contact: no direction (the pair blocks)
      if (b == scanIndex()) addScanBound(pair);
      return pair;
    }
    pair.point_a = result.nearest_points[0];
    pair.point_b = result.nearest_points[1];
    if (isOperator(b)) operatorPoints(a, b, pair);
    if (b == scanIndex()) addScanBound(pair);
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
  std::array<SceneObject, kOperatorParts> operator_parts;
  ClearanceBand operator_band;
  int operator_exempt_frame = -1;
  std::vector<std::string> names;
  std::vector<std::pair<int, int>> self_pairs;
  std::string pair_source;
  double reach = 1.0;
  std::vector<Eigen::Vector3f> scan_kept;  ///< the scan points setScan() kept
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
  impl.scan_kept.clear();
  impl.scan_kept.reserve(cloud.triangles.size());
  for (const auto& t : cloud.triangles) impl.scan_kept.push_back(cloud.vertices[t[0]]);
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

void CollisionWorld::setOperator(const OperatorObstacles& obstacles) {
  Impl& impl = *m_impl;
  placeSphere(impl.operator_parts[0], obstacles.head, obstacles.head_radius_m);
  placeCapsule(impl.operator_parts[1], obstacles.body_top, obstacles.body_bottom,
               obstacles.body_radius_m);
  placeSphere(impl.operator_parts[2], obstacles.left_hand, obstacles.hand_radius_m);
  placeSphere(impl.operator_parts[3], obstacles.right_hand, obstacles.hand_radius_m);
  impl.operator_band = obstacles.band;
  impl.operator_exempt_frame = obstacles.exempt_frame;
}

void CollisionWorld::clearScene() {
  m_impl->scan_kept.clear();
  m_impl->scan = {};
  m_impl->scan_points = 0;
  m_impl->boxes.clear();
  m_impl->rebuildNames();
}

std::size_t CollisionWorld::scanPoints() const { return m_impl->scan_points; }
const std::vector<Eigen::Vector3f>& CollisionWorld::scanPointsBase() const {
  return m_impl->scan_kept;
}

ClearanceReport CollisionWorld::query(const Eigen::VectorXd& q) {
  Impl& impl = *m_impl;
  impl.pose(q);
  ClearanceReport report;
  const int n = static_cast<int>(impl.links.size());
  for (int a = 0; a < n; ++a)
    for (int b = n; b < objectCount(); ++b) {
      if (impl.object(b) == nullptr || !impl.links[a].moves) continue;
      const bool operator_part = impl.isOperator(b);
      if (operator_part && impl.links[a].frame == impl.operator_exempt_frame) continue;
      report.pairs.push_back(impl.measure(a, b));
      double& closest = operator_part ? report.operator_m : report.scene_m;
      closest = std::min(closest, report.pairs.back().distance_m);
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
  // The report is ordered by margin to stop. The operator's closest pairs take their reserved
  // slots first, then every pair in order fills what is left.
  std::vector<bool> taken(report.pairs.size(), false);
  auto take = [&](std::size_t i) {
    const PairClearance& p = report.pairs[i];
    taken[i] = true;
    s.pairs[s.count++] = {p.distance_m,
                          p.stop_m,
                          p.slow_down_m,
                          p.gradient,
                          p.object_a,
                          p.object_b,
                          m_impl->isOperator(p.object_b)};
  };
  auto within = [lookahead_m](const PairClearance& p) {
    return p.distance_m <= p.slow_down_m + lookahead_m;
  };
  for (std::size_t i = 0; i < report.pairs.size() && s.count < kOperatorSlots; ++i)
    if (m_impl->isOperator(report.pairs[i].object_b) && within(report.pairs[i])) take(i);
  for (std::size_t i = 0; i < report.pairs.size() && s.count < ClearanceSnapshot::kMaxPairs; ++i)
    if (!taken[i] && within(report.pairs[i])) take(i);
  std::sort(s.pairs.begin(), s.pairs.begin() + s.count,
            [](const ClearancePair& x, const ClearancePair& y) {
              return x.distance_m - x.stop_m < y.distance_m - y.stop_m;
            });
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
bool CollisionWorld::isOperatorObject(int object) const { return m_impl->isOperator(object); }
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

std::string describeStop(const CollisionWorld& world, int object_a, int object_b,
                         double distance_m) {
  if (!world.isOperatorObject(object_b))
    return "blocked by collision: " + describePair(world, object_a, object_b, distance_m);
  std::ostringstream out;
  out << "stopped: " << world.objectName(object_a) << ' ' << std::fixed << std::setprecision(2)
      << distance_m << " m from the " << world.objectName(object_b);
  return out.str();
}

}  // namespace hg
