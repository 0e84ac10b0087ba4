#pragma once
/// The collision world: the robot's links (collision geometry where the URDF has it, visual
/// otherwise), the scene in the robot base frame (a scan's points without the robot's own, and
/// boxes the user adds), and the self-collision pairs worth checking (allowed_pairs.hpp).
/// Distances come from FCL (linked privately; no FCL type appears here).
///
/// The operator (operator_obstacles.hpp) is a set of primitive shapes (head and hands: spheres,
/// the body: a capsule) that setOperator() moves between two queries; nothing else is rebuilt.
///
/// The scan is held as a BVH of tiny triangles, one per point (edge scan_point_size_m), so the
/// distance to it is the distance to the raw points within that size; an octree would blur it
/// by half a voxel diagonal.
///
/// Threading: not thread-safe. One thread (the collision worker) queries at a time; setScan(),
/// addBox() and clearScene() must not run during a query (CollisionMonitor swaps whole worlds).

#include <Eigen/Geometry>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/collision/operator_obstacles.hpp"
#include "core/collision/scan_distance_field.hpp"
#include "core/kinematics/kinematic_model.hpp"
#include "core/model/robot_model.hpp"
#include "core/motion/clearance_feed.hpp"
#include "core/motion/joint_vector.hpp"

namespace hg {

struct CollisionWorldSettings {
  ClearanceSettings clearance;
  double own_points_margin_m = 0.04;  ///< scan points this close to the posed robot are its own
  double scan_point_size_m = 1e-4;    ///< edge of the triangle that stands for one scan point
  /// Radius outlier removal (a headset scan's floating specks): a point with fewer than
  /// outlier_min_neighbours others within outlier_radius_m is dropped (0: off, every raw point
  /// counts and the arm also stops short of specks in free space).
  double outlier_radius_m = 0.05;
  int outlier_min_neighbours = 3;
  /// The scan's placement bound (a registration's 95 % bound, PlacementKeeper::bound()): a
  /// scan point r from the base origin may lie up to scan_bound_m + scan_bound_rad · r from
  /// where the placement puts it, so each scan pair's stop and slow-down distances grow by that
  /// (r: the link's closest point's distance from the base plus the pair's distance, which
  /// bounds the true obstacle's). 0: none (a manual placement, no registration).
  double scan_bound_m = 0.0;
  double scan_bound_rad = 0.0;
  int pair_samples = 5000;  ///< random configurations for the self-pair matrix
  /// The scan's distance field for the check on every controller cycle (scan_cycle_check.hpp:
  /// planScanCycleCheck(), built beside the world by CollisionScene); resolution 0: none. Its
  /// region and grid are set from the robot's reach.
  ScanDistanceFieldSettings scan_field;
  double cycle_sample_spacing_m = 0.005;  ///< spacing of the links' sample points for it
  std::filesystem::path cache_dir;        ///< self-pair cache; empty: $XDG_CACHE_HOME/handguide
};

/// A box obstacle the user adds, in the base frame.
struct CollisionBox {
  std::string name;                       ///< shown in reports ("box 1" when empty)
  Eigen::Vector3d size_m{0.1, 0.1, 0.1};  ///< full edge lengths
  Eigen::Isometry3d T_base_box = Eigen::Isometry3d::Identity();  ///< its centre
};

/// One link against the scene or another link, at one configuration.
struct PairClearance {
  int object_a = -1, object_b = -1;  ///< CollisionWorld::objectName() indices
  double distance_m = std::numeric_limits<double>::infinity();  ///< ≤ 0: in contact
  double stop_m = 0.0;                                          ///< the pair's stop distance
  double slow_down_m = 0.0;  ///< the pair's slow-down distance (the settings', or the operator's)
  double bound_m = 0.0;      ///< of stop_m and slow_down_m, what the scan's placement bound added
  Eigen::Vector3d point_a = Eigen::Vector3d::Zero();  ///< closest points, base frame
  Eigen::Vector3d point_b = Eigen::Vector3d::Zero();
  JointVector gradient;  ///< ∂distance/∂q, m/rad
  bool self = false;     ///< between two links
};

/// Every checked pair at one configuration.
struct ClearanceReport {
  double scene_m = std::numeric_limits<double>::infinity();     ///< closest link to the scene
  double self_m = std::numeric_limits<double>::infinity();      ///< closest checked link pair
  double operator_m = std::numeric_limits<double>::infinity();  ///< closest link to the operator
  std::vector<PairClearance> pairs;                             ///< closest first
  /// The closest pair (nullptr when nothing is checked).
  const PairClearance* closest() const { return pairs.empty() ? nullptr : &pairs.front(); }
};

class CollisionWorld {
 public:
  /// Builds the link geometry and the self-pair matrix (from the cache when it matches the
  /// model files). The models must outlive the world. Throws LoadError when no link has
  /// geometry.
  CollisionWorld(const RobotModel& robot, const KinematicModel& kinematics,
                 const CollisionWorldSettings& settings = {});
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  /// Replaces the scan by `points_base` (robot base frame) less the points within the margin
  /// of the robot posed at `q_robot` and the isolated ones (outliers). Returns how many points
  /// were the robot's own.
  std::size_t setScan(const std::vector<Eigen::Vector3f>& points_base,
                      const Eigen::VectorXd& q_robot);
  /// Adds a box; returns its object index.
  int addBox(const CollisionBox& box);
  /// Places the operator's head, body and free hands (those absent leave the world), with the
  /// mode's distances and the exempt guided link. Moves primitive shapes only.
  void setOperator(const OperatorObstacles& obstacles);
  /// Removes the scan and every box.
  void clearScene();
  std::size_t scanPoints() const;
  /// The scan points setScan() kept (base frame), for the scan's distance field.
  const std::vector<Eigen::Vector3f>& scanPointsBase() const;

  /// Distances of every link to the scene and of every checked self pair at `q`.
  ClearanceReport query(const Eigen::VectorXd& q);
  /// The report as the motion layer takes it: the pairs within their slow-down distance +
  /// `lookahead_m`, closest to their stop first; kOperatorSlots of the kMaxPairs are kept for
  /// the operator's pairs, so scan pairs cannot crowd them out.
  ClearanceSnapshot snapshot(const ClearanceReport& report, const Eigen::VectorXd& q,
                             double lookahead_m = 0.05) const;

  /// Distance between two objects at `q` (links, the scan or boxes), m.
  double distance(const Eigen::VectorXd& q, int object_a, int object_b);

  /// Snapshot slots reserved for the operator's pairs (when it has that many within reach).
  static constexpr int kOperatorSlots = 3;

  /// "link_4", "scan", "operator's head", "table box": links first (linkObjects() of them), then
  /// the scan, the operator's head, body, left and right hand, then the boxes.
  const std::string& objectName(int object) const;
  int objectCount() const;
  int linkObjects() const;
  int scanObject() const;  ///< the scan's index (also when no scan is loaded)
  /// The operator's head, body, left and right hand are objects scanObject() + 1 … + 4.
  bool isOperatorObject(int object) const;
  /// The self pairs that are checked (object indices, a < b).
  const std::vector<std::pair<int, int>>& selfPairs() const;
  /// How the self pairs came about: "computed" or "cache".
  const std::string& selfPairSource() const;
  /// The geometry of link object `object` in its link frame.
  const TriangleMesh& linkMesh(int object) const;
  /// The kinematic frame that carries link object `object`.
  int linkFrame(int object) const;
  const CollisionWorldSettings& settings() const;
  /// Bound of any link point's distance from any joint axis, m (the robot's reach, doubled).
  double reach() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

/// "link_4 ↔ scan, 1.8 cm" for a pair and its distance.
std::string describePair(const CollisionWorld& world, int object_a, int object_b,
                         double distance_m);
/// A stop for a pair, as the session reports it: "stopped: link_4 0.48 m from the operator's
/// head" for the operator, "blocked by collision: link_4 ↔ scan, 2.0 cm" otherwise.
std::string describeStop(const CollisionWorld& world, int object_a, int object_b,
                         double distance_m);

}  // namespace hg
