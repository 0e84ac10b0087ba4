#include "core/collision/scan_cycle_check.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace hg {
namespace {

/// Dense points at most this share of the spacing apart along a triangle's longest edge.
constexpr double kDenseShare = 0.25;
/// Beyond the slow-down distance plus this, a group's bound is close enough, m (below the
/// bound of a group whose centre lies beyond the field's range).
constexpr double kLookAhead = 0.01;

/// A sphere every moving link point stays in: about the first joint's origin (fixed in the base
/// when that joint turns), the frames' offsets from there to the link plus the mesh's radius.
/// Without a turning first joint: the world's bound about the base origin.
std::pair<Eigen::Vector3d, double> linkRegion(const CollisionWorld& world,
                                              const KinematicModel& kinematics) {
  const std::pair<Eigen::Vector3d, double> fallback{Eigen::Vector3d::Zero(), 0.5 * world.reach()};
  if (kinematics.dof() == 0 || (kinematics.joint_types[0] != JointType::Revolute &&
                                kinematics.joint_types[0] != JointType::Continuous))
    return fallback;
  const int first = kinematics.joint_frames[0];
  KinematicData data(kinematics);
  forwardKinematics(kinematics, data, Eigen::VectorXd::Zero(kinematics.dof()));
  double radius = 0.0;
  for (int object = 0; object < world.linkObjects(); ++object) {
    const int frame = world.linkFrame(object);
    double path = 0.0;
    int f = frame;
    while (f >= 0 && f != first) {
      path += kinematics.frames[f].p_parent_joint.norm();
      f = kinematics.frames[f].parent;
    }
    if (f != first) continue;  // not moved by the first joint: fixed, never checked
    double mesh = 0.0;
    for (const Eigen::Vector3f& v : world.linkMesh(object).vertices)
      mesh = std::max(mesh, double(v.norm()));
    radius = std::max(radius, path + mesh);
  }
  return {data.T_base_link[first].translation(), radius};
}

}  // namespace

SurfaceSamples sampleSurface(const TriangleMesh& mesh, double spacing_m, double group_m) {
  // Dense points: each triangle cut into n² similar ones (edges ≤ dense), their vertices. A point
  // of a triangle with longest edge L lies within L/√3 of one of its vertices.
  const double dense = kDenseShare * spacing_m;
  std::vector<Eigen::Vector3d> points;
  double cover = 0.0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[t[1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[t[2]].cast<double>();
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int n = std::max(1, static_cast<int>(std::ceil(longest / dense)));
    cover = std::max(cover, longest / n / std::sqrt(3.0));
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j)
        points.push_back(a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n));
  }
  // One sample per cell of edge spacing_m: the dense point nearest the cell's mean.
  const auto key = [](const Eigen::Vector3d& p, double edge) {
    const Eigen::Vector3d c = (p / edge).array().floor();
    return (static_cast<std::int64_t>(c.x()) + (1 << 20)) * (std::int64_t(1) << 42) +
           (static_cast<std::int64_t>(c.y()) + (1 << 20)) * (std::int64_t(1) << 21) +
           (static_cast<std::int64_t>(c.z()) + (1 << 20));
  };
  const auto representative = [](const std::vector<Eigen::Vector3d>& pts,
                                 const std::vector<int>& members) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int i : members) mean += pts[i];
    mean /= static_cast<double>(members.size());
    int best = members.front();
    for (int i : members)
      if ((pts[i] - mean).squaredNorm() < (pts[best] - mean).squaredNorm()) best = i;
    return best;
  };
  std::map<std::int64_t, std::vector<int>> cells;
  for (int i = 0; i < static_cast<int>(points.size()); ++i)
    cells[key(points[i], spacing_m)].push_back(i);
  std::vector<Eigen::Vector3d> samples;
  std::vector<double> radii;
  for (const auto& [cell, members] : cells) {
    const int best = representative(points, members);
    double radius = 0.0;
    for (int i : members) radius = std::max(radius, (points[i] - points[best]).norm());
    samples.push_back(points[best]);
    radii.push_back(radius + cover);
  }
  // Groups: the samples in each cell of edge group_m, under a sphere that covers their spheres.
  std::map<std::int64_t, std::vector<int>> groups;
  for (int k = 0; k < static_cast<int>(samples.size()); ++k)
    groups[key(samples[k], group_m)].push_back(k);
  SurfaceSamples out;
  for (const auto& [cell, members] : groups) {
    const Eigen::Vector3d centre = samples[representative(samples, members)];
    double radius = 0.0;
    out.group_first.push_back(static_cast<int>(out.points.size()));
    for (int k : members) {
      out.points.push_back(samples[k]);
      out.radius_m.push_back(radii[k]);
      radius = std::max(radius, (samples[k] - centre).norm() + radii[k]);
    }
    out.group_centre.push_back(centre);
    out.group_radius_m.push_back(radius);
  }
  out.group_first.push_back(static_cast<int>(out.points.size()));
  if (out.points.empty()) return out;
  for (const Eigen::Vector3d& p : out.points) out.centre += p;
  out.centre /= static_cast<double>(out.points.size());
  for (std::size_t k = 0; k < out.points.size(); ++k)
    out.bound_m = std::max(out.bound_m, (out.points[k] - out.centre).norm() + out.radius_m[k]);
  return out;
}

ScanCycleCheck::ScanCycleCheck(const KinematicModel& kinematics, std::vector<CycleLink> links,
                               std::shared_ptr<const ScanDistanceField> field,
                               const ScanCycleCheckSettings& settings)
    : m_kinematics(kinematics),
      m_links(std::move(links)),
      m_field(std::move(field)),
      m_settings(settings),
      m_data(kinematics) {
  if (static_cast<int>(m_links.size()) > CycleClearance::kMaxPairs)
    m_links.resize(CycleClearance::kMaxPairs);  // the KR 5 has 6 moving links
  std::size_t groups = 0;
  for (const CycleLink& l : m_links) groups = std::max(groups, l.samples.group_centre.size());
  m_group_bound.resize(groups);
}

void ScanCycleCheck::measure(const JointVector& q, CycleClearance& out) {
  out.count = 0;
  out.reach_m = m_settings.reach_m;
  m_lookups = 0;
  const int dof = m_kinematics.dof();
  if (q.size() != dof || !q.allFinite()) return;
  forwardKinematics(m_kinematics, m_data, q);
  const ScanDistanceField& field = *m_field;
  const double beyond = field.settings().range_m - field.halfDiagonal();
  for (const CycleLink& link : m_links) {
    const Eigen::Isometry3d& T_base_link = m_data.T_base_link[link.frame];
    const SurfaceSamples& s = link.samples;
    if (field.distance(T_base_link * s.centre) - s.bound_m >= beyond) continue;  // out of range
    // Every group's patch lies within its sphere: d ≥ field(centre) − R, a lower bound. The
    // groups below the closest bound found so far (and below the slow-down distance plus the
    // look-ahead) are searched sample by sample, which can only raise their bound.
    const std::size_t group_count = s.group_centre.size();
    m_lookups += group_count;
    std::size_t lowest = 0;
    for (std::size_t g = 0; g < group_count; ++g) {
      m_group_bound[g] = field.distance(T_base_link * s.group_centre[g]) - s.group_radius_m[g];
      if (m_group_bound[g] < m_group_bound[lowest]) lowest = g;
    }
    double closest = INFINITY;
    Eigen::Vector3d closest_point = Eigen::Vector3d::Zero();
    const auto search = [&](std::size_t g) {
      double fine = INFINITY;
      Eigen::Vector3d fine_point = Eigen::Vector3d::Zero();
      m_lookups += static_cast<std::size_t>(s.group_first[g + 1] - s.group_first[g]);
      for (int k = s.group_first[g]; k < s.group_first[g + 1]; ++k) {
        const Eigen::Vector3d p = T_base_link * s.points[k];
        const double d = field.distance(p) - s.radius_m[k];
        if (d < fine) {
          fine = d;
          fine_point = p;
        }
      }
      m_group_bound[g] = std::max(m_group_bound[g], fine);
      if (m_group_bound[g] < closest) {
        closest = m_group_bound[g];
        closest_point = fine <= m_group_bound[g] ? fine_point : T_base_link * s.group_centre[g];
      }
    };
    search(lowest);
    const double wanted = m_settings.clearance.slow_down_m + kLookAhead;
    for (std::size_t g = 0; g < group_count; ++g) {
      if (g == lowest) continue;
      if (m_group_bound[g] < std::min(closest, wanted)) {
        search(g);
      } else if (m_group_bound[g] < closest) {
        closest = m_group_bound[g];
        closest_point = T_base_link * s.group_centre[g];
      }
    }
    Eigen::Vector3d normal;
    field.distance(closest_point, &normal);
    ClearancePair& pair = out.pairs[out.count++];
    pair.distance_m = closest;
    const double bound_m =
        m_settings.scan_bound_m +
        m_settings.scan_bound_rad * (closest_point.norm() + std::max(closest, 0.0));
    pair.stop_m = m_settings.clearance.scene_stop_m + bound_m;
    pair.slow_down_m = m_settings.clearance.slow_down_m + bound_m;
    pair.object_a = link.object;
    pair.object_b = m_settings.scan_object;
    pair.gradient.setZero(dof);
    for (int i = 0; i < dof; ++i) {  // ∂d/∂q_i = ∇d · ∂p/∂q_i
      if (!m_kinematics.moves[i][link.frame]) continue;
      const Eigen::Vector3d axis = m_data.joint_axes.col(i);
      const Eigen::Vector3d dp =
          m_kinematics.joint_types[i] == JointType::Prismatic
              ? axis
              : Eigen::Vector3d(axis.cross(closest_point - m_data.joint_origins.col(i)));
      pair.gradient[i] = normal.dot(dp);
    }
  }
}

std::size_t ScanCycleCheck::samples() const {
  std::size_t n = 0;
  for (const CycleLink& l : m_links) n += l.samples.points.size();
  return n;
}

std::optional<ScanCycleCheckPlan> planScanCycleCheck(const CollisionWorld& world,
                                                     const KinematicModel& kinematics) {
  const CollisionWorldSettings& settings = world.settings();
  if (world.scanPoints() == 0 || settings.scan_field.resolution_m <= 0.0) return std::nullopt;
  ScanCycleCheckPlan plan;
  plan.points_base = world.scanPointsBase();
  plan.field = settings.scan_field;
  const auto [centre, radius] = linkRegion(world, kinematics);
  plan.field.region_centre = centre;
  plan.field.region_radius_m = radius + plan.field.range_m;  // points within range of a link
  plan.field.grid_radius_m = radius;                         // cells where a link can be
  for (int object = 0; object < world.linkObjects(); ++object) {
    const int frame = world.linkFrame(object);
    bool moves = false;
    for (int i = 0; i < kinematics.dof(); ++i) moves = moves || kinematics.moves[i][frame];
    if (!moves) continue;  // fixed to the base: never nears the scan
    plan.links.push_back({object, frame, {}});
    plan.meshes.push_back(world.linkMesh(object));
  }
  plan.sample_spacing_m = settings.cycle_sample_spacing_m;
  plan.check.clearance = settings.clearance;
  plan.check.scan_object = world.scanObject();
  plan.check.reach_m = world.reach();
  plan.check.scan_bound_m = settings.scan_bound_m;
  plan.check.scan_bound_rad = settings.scan_bound_rad;
  return plan;
}

std::shared_ptr<ScanCycleCheck> buildScanCycleCheck(const ScanCycleCheckPlan& plan,
                                                    const KinematicModel& kinematics,
                                                    const std::atomic<bool>* cancel) {
  auto field = std::make_shared<const ScanDistanceField>(plan.points_base, plan.field, cancel);
  if (!field->complete()) return nullptr;
  std::vector<CycleLink> links = plan.links;
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (cancel && cancel->load(std::memory_order_relaxed)) return nullptr;
    if (links[i].samples.points.empty())
      links[i].samples = sampleSurface(plan.meshes[i], plan.sample_spacing_m, plan.check.group_m);
  }
  return std::make_shared<ScanCycleCheck>(kinematics, std::move(links), std::move(field),
                                          plan.check);
}

std::shared_ptr<ScanCycleCheck> buildScanCycleCheck(const CollisionWorld& world,
                                                    const KinematicModel& kinematics) {
  const std::optional<ScanCycleCheckPlan> plan = planScanCycleCheck(world, kinematics);
  return plan ? buildScanCycleCheck(*plan, kinematics) : nullptr;
}

}  // namespace hg
