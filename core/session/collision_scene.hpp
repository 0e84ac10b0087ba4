#pragma once
/// The collision scene every driver runs (a SessionRunner owns one): the scan the collision
/// world holds, and where, follow the robot's place and the robot's reported joints.
/// - The scan is kept in the headset's world frame. It joins the collision world once the
///   robot has a place in that world (any Placement but None) and the robot link has reported
///   its joints, is re-posed on every placement change (an accept, a manual placement, a
///   restored registration, from any driver or a headset) and leaves when the place is
///   withdrawn.
/// - While the placement is Registered, the registration's 95 % bound (PlacementKeeper::bound)
///   widens the scan pairs' stop and slow-down distances (CollisionWorldSettings::scan_bound_m,
///   scan_bound_rad): a registration error within it cannot eat the stop distance. A manual,
///   restored (unverified) or stale placement adds nothing.
/// - The robot's own points (CollisionWorldSettings::own_points_margin_m around the robot) are
///   cut out at the joints the link *reported*, and again whenever the robot starts reporting
///   afresh (SessionLink::robotEpoch(): a link attached or replaced, an RSI controller restarted).
/// - Without a scan, a world of the links alone is built once a headset has tracked the
///   operator (SessionGuard::operatorSeen()), so the operator's head and hands have a world.
/// - Every new world is built on a worker thread and handed over whole
///   (SessionGuard::setCollisionWorld): until it is in, the previous world keeps guarding the
///   motion. Before the scan is in a world for the first time, motion is held
///   (SessionGuard::holdMotion): nothing runs unguarded while the scene is built.
/// - The scan's check on every controller cycle (CollisionWorldSettings::scan_field, 1 cm) is
///   built beside the world, on a thread of its own, from the points the world kept, once that
///   world is in: motion never waits for it (the world's 100 Hz snapshot guards meanwhile). It
///   joins (SessionGuard::setCycleCheck) when it is ready and the world it was built for is
///   still the one the session should hold; the moment the scan or the place changes it is
///   withdrawn and its build, if still running, cancelled: an old placement's field never
///   guards, nor delays, the new one.
///
/// Threading: owner thread only (the runner's). The build threads touch only what they build
/// and the session's const model and kinematics; the destructor cancels and waits for them.

#include <Eigen/Geometry>
#include <atomic>
#include <cstdint>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/collision/collision_world.hpp"
#include "core/collision/scan_cycle_check.hpp"
#include "core/session/session_types.hpp"

namespace hg {

class Session;
class SessionRobot;

/// What a finished build did, for the driver to say (once per build).
struct CollisionSceneReport {
  bool ok = false;
  bool with_scan = false;       ///< the world holds the scan (false: links only, place withdrawn)
  std::size_t scan_points = 0;  ///< points given
  std::size_t own_points = 0;   ///< of them the robot's own, cut out
  std::string error;            ///< why the build failed (the previous world stays in charge)
};

/// What a finished build of the per-cycle check did, for the driver to say (once per build).
struct CycleCheckReport {
  bool ok = false;
  double resolution_m = 0.0;  ///< of the field
  double build_s = 0.0;       ///< wall time of the field's build
  std::string error;          ///< why it failed (the snapshot alone guards the scan)
};
/// "per-cycle scan check on (1 cm field)", or "per-cycle scan check not built: …".
std::string describeCycleCheck(const CycleCheckReport& report);

class CollisionScene {
 public:
  explicit CollisionScene(Session& session, const CollisionWorldSettings& settings = {});
  ~CollisionScene();
  CollisionScene(const CollisionScene&) = delete;
  CollisionScene& operator=(const CollisionScene&) = delete;

  /// The scan, in the headset's world frame (replaces any other).
  void setScan(std::vector<Eigen::Vector3f> points_world);
  /// No scan: the world keeps the links' own pairs.
  void clearScan();
  bool hasScan() const { return !m_points_world.empty(); }

  /// Follows the session (call on every runner step): installs a finished build and starts one
  /// when what the world should hold has changed.
  void update();
  /// Blocks until no build is under way and installs its world (a driver that must not move
  /// before the scene is in; tests).
  void finishBuild();

  enum class Status {
    NoScan,            ///< nothing to put in
    WaitingForPlace,   ///< a scan, but the robot has no place in its world
    WaitingForJoints,  ///< placed, but the robot has not reported its joints yet
    Building,          ///< a world is being built (the previous one guards)
    InPlace,           ///< the world holds the scan as the session stands
    Failed             ///< the last build failed (report().error); retried on the next change
  };
  Status status() const { return m_status; }
  /// The last finished build's report, once: nullopt when none finished since the last call.
  std::optional<CollisionSceneReport> takeReport();

  /// The scan's check on every controller cycle.
  enum class CycleCheckStatus {
    Off,       ///< none: no scan in the world in charge, or the field is off (resolution 0)
    Building,  ///< being built for the world in charge, which guards meanwhile
    Active,    ///< in the session: the scan is checked at every cycle's setpoint
    Failed     ///< its last build failed (takeCycleCheckReport()); retried on the next change
  };
  CycleCheckStatus cycleCheckStatus() const;
  /// The last per-cycle check that joined or failed, once: nullopt when none since the last call.
  std::optional<CycleCheckReport> takeCycleCheckReport();

 private:
  /// What the collision world should hold: the robot, the scan's version, the place, the
  /// robot's epoch.
  struct Key {
    std::shared_ptr<const SessionRobot> robot;  ///< held: a build for it may outlive a switch
    std::uint64_t scan = 0;
    bool placed = false;
    Eigen::Matrix4d T_world_base = Eigen::Matrix4d::Zero();
    std::uint64_t robot_epoch = 0;
    PlacementBound bound;  ///< the registration's, while the placement is Registered
    bool operator==(const Key&) const = default;
  };
  struct Built {
    std::unique_ptr<CollisionWorld> world;
    CollisionSceneReport report;
    std::optional<ScanCycleCheckPlan> cycle_plan;  ///< of the world's scan, when the field is on
  };
  struct CycleBuilt {
    std::shared_ptr<ScanCycleCheck> check;  ///< null: cancelled or failed
    CycleCheckReport report;
  };
  struct CycleJob {
    Key key;
    std::shared_ptr<std::atomic<bool>> cancel;
    std::future<CycleBuilt> result;
  };
  Key wantedKey() const;
  /// Forgets the world and the per-cycle check built for a robot the session no longer drives
  /// (Session::switchRobot dropped them from the guard).
  void forgetOtherRobot();
  void followSession();
  void startBuild(const Key& key);
  void install(Built built);
  /// Installs a finished per-cycle check, or discards it; starts the one waiting.
  void followCycleCheck();
  /// Withdraws the per-cycle check, and cancels its build, when it is not of `wanted`.
  void dropStaleCycleCheck(const Key& wanted);
  void startCycleCheck(const Key& key, ScanCycleCheckPlan plan);

  Session& m_session;
  CollisionWorldSettings m_settings;
  std::vector<Eigen::Vector3f> m_points_world;
  std::uint64_t m_scan_version = 0;
  std::optional<Key> m_installed;  ///< what the session's world holds
  std::optional<Key> m_building, m_failed;
  std::future<Built> m_build;
  Status m_status = Status::NoScan;
  std::optional<CollisionSceneReport> m_report;
  std::optional<CycleJob> m_cycle_job;  ///< running, or cancelled and running out
  std::optional<std::pair<Key, ScanCycleCheckPlan>> m_cycle_next;  ///< after m_cycle_job
  std::optional<Key> m_cycle_active;  ///< what the check in the session was built for
  std::optional<Key> m_cycle_failed;
  std::optional<CycleCheckReport> m_cycle_report;
  std::vector<CycleLink> m_cycle_links;  ///< sampled by the first check, reused by the next
};

}  // namespace hg
