#pragma once
/// The scan check on every controller cycle: each moving link's collision geometry as sample
/// points with a sphere radius each (sampled once), posed by the forward kinematics of the
/// cycle's setpoint and looked up in the scan's distance field (scan_distance_field.hpp).
///
/// Per link: distance = min_k (field(s_k) − ρ_k), where every point of the link's surface lies
/// within ρ_k of some sample s_k, so it is a lower bound of the link's distance to the scan
/// (the field is one itself); its gradient ∂d/∂q is the field's gradient at the closest sample
/// times that point's Jacobian. The samples (5 mm apart) are grouped under spheres (2 cm cells):
/// a group whose sphere's bound, field(centre) − radius, is already no closer than the closest
/// found so far (or beyond the slow-down distance plus 1 cm) keeps that bound, a lower one too,
/// and its samples are not looked at. Links whose bounding sphere lies beyond the field's range
/// are left out (as the snapshot leaves out far pairs).
///
/// Threading: built off the cycle thread; measure() on the cycle thread only (it owns a
/// kinematics workspace), allocation- and lock-free.

#include <atomic>
#include <memory>
#include <optional>
#include <vector>

#include "core/collision/collision_world.hpp"
#include "core/collision/scan_distance_field.hpp"
#include "core/kinematics/kinematic_model.hpp"
#include "core/model/triangle_mesh.hpp"
#include "core/motion/cycle_clearance.hpp"

namespace hg {

/// Points on a mesh's surface, each with the radius of the sphere that covers its share, in
/// groups under coarse spheres.
struct SurfaceSamples {
  std::vector<Eigen::Vector3d> points;  ///< mesh frame, group by group
  std::vector<double> radius_m;         ///< per point: every surface point is this close to one
  std::vector<Eigen::Vector3d> group_centre;  ///< mesh frame
  std::vector<double> group_radius_m;         ///< ≥ |s_k − centre| + ρ_k of its points
  std::vector<int> group_first;  ///< group g's points: [group_first[g], group_first[g + 1])
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< of the bounding sphere, mesh frame
  double bound_m = 0.0;  ///< every surface point lies within this of `centre`
};

/// Samples `mesh` about `spacing_m` apart (one per cell of that edge) with covering radii, in
/// groups of cells `group_m` wide.
SurfaceSamples sampleSurface(const TriangleMesh& mesh, double spacing_m, double group_m);

/// One link as the check measures it.
struct CycleLink {
  int object = -1;  ///< CollisionWorld object index
  int frame = -1;   ///< kinematic frame that carries it
  SurfaceSamples samples;
};

struct ScanCycleCheckSettings {
  ClearanceSettings clearance;
  double group_m = 0.02;  ///< edge of the cells that group the samples
  int scan_object = -1;   ///< the scan's object index (the pairs' object_b)
  double reach_m = 1.0;   ///< CollisionWorld::reach()
  /// The scan's placement bound (CollisionWorldSettings::scan_bound_m, scan_bound_rad): each
  /// pair's stop and slow-down distances grow by scan_bound_m + scan_bound_rad · r, r the
  /// closest point's distance from the base plus the pair's distance, as the FCL pairs' do.
  double scan_bound_m = 0.0;
  double scan_bound_rad = 0.0;
};

class ScanCycleCheck : public CycleClearanceCheck {
 public:
  /// The model must outlive the check.
  ScanCycleCheck(const KinematicModel& kinematics, std::vector<CycleLink> links,
                 std::shared_ptr<const ScanDistanceField> field,
                 const ScanCycleCheckSettings& settings);

  void measure(const JointVector& q, CycleClearance& out) override;

  const ScanDistanceField& field() const { return *m_field; }
  /// The links with their samples (a later check of the same robot can reuse them).
  const std::vector<CycleLink>& links() const { return m_links; }
  std::size_t samples() const;  ///< over all links
  /// Sample points and group spheres the last measure() looked up.
  std::size_t lookups() const { return m_lookups; }

 private:
  const KinematicModel& m_kinematics;
  std::vector<CycleLink> m_links;
  std::shared_ptr<const ScanDistanceField> m_field;
  ScanCycleCheckSettings m_settings;
  KinematicData m_data;
  std::size_t m_lookups = 0;
  std::vector<double> m_group_bound;  ///< per group of the link measured, m (sized once)
};

/// What the check of a world's scan is built from, copied out of the world: the build (the
/// field takes seconds) may then run on its own thread while the world is queried, replaced or
/// gone.
struct ScanCycleCheckPlan {
  std::vector<Eigen::Vector3f> points_base;  ///< the scan points the world kept
  ScanDistanceFieldSettings field;           ///< its region and grid: the links' reach
  ScanCycleCheckSettings check;
  std::vector<CycleLink> links;      ///< the moving links, samples not taken yet
  std::vector<TriangleMesh> meshes;  ///< their collision geometry, link frame
  double sample_spacing_m = 0.005;
};

/// The plan of `world`'s check, with the world's settings (CollisionWorldSettings::scan_field);
/// nullopt when the world holds no scan or the field is off (resolution 0).
std::optional<ScanCycleCheckPlan> planScanCycleCheck(const CollisionWorld& world,
                                                     const KinematicModel& kinematics);
/// Builds the check of `plan` (the field, and the links' samples it lacks): null when `cancel`
/// turned true first. The model must outlive the check.
std::shared_ptr<ScanCycleCheck> buildScanCycleCheck(const ScanCycleCheckPlan& plan,
                                                    const KinematicModel& kinematics,
                                                    const std::atomic<bool>* cancel = nullptr);
/// Both in one, blocking (tests, benchmarks): null without a scan or with the field off.
std::shared_ptr<ScanCycleCheck> buildScanCycleCheck(const CollisionWorld& world,
                                                    const KinematicModel& kinematics);

}  // namespace hg
