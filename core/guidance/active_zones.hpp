#pragma once
/// Active zones (the paper's "resized convex collision mesh"): one convex hull per link, built
/// once from its collision geometry (visual where collision is absent) and inflated about its
/// centroid by a zone factor that may change online. A hand inside a zone may hold that link.

#include <Eigen/Geometry>
#include <vector>

#include "core/kinematics/kinematic_model.hpp"
#include "core/model/robot_model.hpp"
#include "core/model/triangle_mesh.hpp"

namespace hg {

/// One link's convex hull in its link frame, as vertices, triangles and outward face planes.
struct ConvexZone {
  int frame = -1;                                      ///< kinematic frame (link) index
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< link frame
  TriangleMesh hull;                    ///< un-inflated hull, link frame (for drawing)
  std::vector<Eigen::Vector4d> planes;  ///< n·x + d ≤ 0 inside; n unit, link frame
};

struct ZoneHit {
  int frame = -1;                ///< the link whose zone holds the hand, or -1
  double hull_distance_m = 0.0;  ///< signed distance to the un-inflated hull (<0 inside)
};

class ActiveZones {
 public:
  /// Builds the hulls through qhull (PCL ConvexHull). Links without geometry get no zone.
  /// Throws LoadError when qhull fails on a link's geometry.
  ActiveZones(const RobotModel& robot, const KinematicModel& kinematics, double zone_factor = 1.2);

  /// Inflation about each hull's centroid; 1 = the hull itself. Values ≤ 0 are ignored.
  void setZoneFactor(double factor);
  double zoneFactor() const { return m_factor; }

  /// The zone that holds `hand` (base frame) for the link poses in `data`. Where zones overlap,
  /// the link whose un-inflated hull is nearest the hand wins. Never allocates.
  ZoneHit hitTest(const KinematicData& data, const Eigen::Vector3d& hand) const;
  /// Signed distance from `hand` to the un-inflated hull of `frame` (+inf when it has none).
  double hullDistance(const KinematicData& data, int frame, const Eigen::Vector3d& hand) const;

  const std::vector<ConvexZone>& zones() const { return m_zones; }
  /// The zone of a frame, or nullptr.
  const ConvexZone* zoneOf(int frame) const;

 private:
  std::vector<ConvexZone> m_zones;
  double m_factor;
};

}  // namespace hg
