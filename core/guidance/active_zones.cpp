#include "core/guidance/active_zones.hpp"

#include <pcl/point_types.h>
#include <pcl/surface/convex_hull.h>

#include <limits>

#include "core/common/error.hpp"

namespace hg {
namespace {

/// Largest signed plane distance: 0 on the surface, negative inside. Outside, it is the exact
/// distance in face regions and a lower bound near edges and corners: enough to rank links.
double signedDistance(const ConvexZone& zone, const Eigen::Vector3d& p_link) {
  double distance = -std::numeric_limits<double>::infinity();
  for (const auto& plane : zone.planes)
    distance = std::max(distance, plane.head<3>().dot(p_link) + plane[3]);
  return distance;
}

ConvexZone buildZone(const std::string& link_name, int frame,
                     const std::vector<LinkGeometry>& geometry) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& g : geometry)
    for (const auto& v : g.mesh.vertices) {
      const Eigen::Vector3d p = g.T_link_geometry * v.cast<double>();
      cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                     static_cast<float>(p.z())));
    }
  pcl::ConvexHull<pcl::PointXYZ> qhull;
  qhull.setInputCloud(cloud);
  qhull.setDimension(3);
  pcl::PointCloud<pcl::PointXYZ> hull_points;
  std::vector<pcl::Vertices> polygons;
  qhull.reconstruct(hull_points, polygons);
  if (hull_points.empty() || polygons.empty())
    throw LoadError("", 0, "link '" + link_name + "'",
                    "qhull could not build a convex hull of its geometry (flat or degenerate?)");

  ConvexZone zone;
  zone.frame = frame;
  for (const auto& p : hull_points) zone.hull.vertices.emplace_back(p.x, p.y, p.z);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& v : zone.hull.vertices) centroid += v.cast<double>();
  zone.centroid = centroid / static_cast<double>(zone.hull.vertices.size());
  for (const auto& polygon : polygons) {
    if (polygon.vertices.size() < 3) continue;
    const auto& idx = polygon.vertices;
    for (std::size_t k = 1; k + 1 < idx.size(); ++k)
      zone.hull.triangles.emplace_back(idx[0], idx[k], idx[k + 1]);
    const Eigen::Vector3d a = zone.hull.vertices[idx[0]].cast<double>();
    const Eigen::Vector3d b = zone.hull.vertices[idx[1]].cast<double>();
    const Eigen::Vector3d c = zone.hull.vertices[idx[2]].cast<double>();
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() < 1e-15) continue;
    n.normalize();
    if (n.dot(zone.centroid - a) > 0) n = -n;  // outward
    zone.planes.emplace_back(n.x(), n.y(), n.z(), -n.dot(a));
  }
  return zone;
}

}  // namespace

ActiveZones::ActiveZones(const RobotModel& robot, const KinematicModel& kinematics,
                         double zone_factor)
    : m_factor(zone_factor > 0 ? zone_factor : 1.0) {
  for (std::size_t link = 0; link < robot.links.size(); ++link) {
    const Link& l = robot.links[link];
    const auto& geometry = l.collisions.empty() ? l.visuals : l.collisions;
    if (geometry.empty()) continue;
    const int frame = kinematics.frameIndex(l.name);
    if (frame < 0) continue;
    try {
      m_zones.push_back(buildZone(l.name, frame, geometry));
    } catch (const LoadError& e) {
      throw LoadError(robot.source_file.string(), 0, e.element(), e.what());
    }
  }
}

void ActiveZones::setZoneFactor(double factor) {
  if (factor > 0 && std::isfinite(factor)) m_factor = factor;
}

const ConvexZone* ActiveZones::zoneOf(int frame) const {
  for (const auto& zone : m_zones)
    if (zone.frame == frame) return &zone;
  return nullptr;
}

double ActiveZones::hullDistance(const KinematicData& data, int frame,
                                 const Eigen::Vector3d& hand) const {
  const ConvexZone* zone = zoneOf(frame);
  if (!zone) return std::numeric_limits<double>::infinity();
  return signedDistance(*zone, data.T_base_link[frame].inverse() * hand);
}

ZoneHit ActiveZones::hitTest(const KinematicData& data, const Eigen::Vector3d& hand) const {
  ZoneHit best;
  best.hull_distance_m = std::numeric_limits<double>::infinity();
  for (const auto& zone : m_zones) {
    const Eigen::Isometry3d& T = data.T_base_link[zone.frame];
    const Eigen::Vector3d p = T.linear().transpose() * (hand - T.translation());
    // Inflation about the centroid c by f: x is inside the inflated hull exactly when
    // c + (x − c)/f is inside the hull itself.
    const Eigen::Vector3d shrunk = zone.centroid + (p - zone.centroid) / m_factor;
    const double inflated_distance = signedDistance(zone, shrunk);
    if (inflated_distance > 0) continue;
    const double distance = signedDistance(zone, p);
    if (distance < best.hull_distance_m) {
      best.frame = zone.frame;
      best.hull_distance_m = distance;
    }
  }
  if (best.frame < 0) best.hull_distance_m = 0.0;
  return best;
}

}  // namespace hg
