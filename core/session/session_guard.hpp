#pragma once
/// What guards a Session's motion, as the session's part: the collision world the worker
/// queries (core/collision), the motion hold while that world is not there yet, and the
/// operator a headset tracks ("The operator is an obstacle", session.hpp). It reads who
/// controls, the placement and the held frame; it says what it finds through the event queue.
///
/// Threading: the session's owner thread, like the Session; the collision worker runs its own
/// thread behind CollisionMonitor.

#include <Eigen/Core>
#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "core/collision/operator_obstacles.hpp"
#include "core/session/session_types.hpp"

namespace hg {

class ClearanceFeed;
class CollisionMonitor;
class CollisionWorld;
class CycleClearanceCheck;
class PlacementKeeper;
class SessionEvents;

/// What the guard reads and tells: the event queue, the placement, who guides, its settings.
struct SessionGuardContext {
  SessionEvents& events;                               ///< OperatorUnprotected, and the clock
  const PlacementKeeper& placement;                    ///< poses the operator in the base frame
  std::function<std::optional<InputId>()> controller;  ///< who controls now (the mode's band)
  std::function<int()> held_frame;  ///< the frame a hold in progress pushes (exempt); -1: none
  std::function<void()> end_hold;   ///< a smooth stop of the hold in progress, if any
  OperatorProtectionSettings operator_protection;
  std::shared_ptr<ClearanceFeed> clearance;  ///< what the collision worker publishes to
};

class SessionGuard {
 public:
  explicit SessionGuard(SessionGuardContext context);
  ~SessionGuard();
  SessionGuard(const SessionGuard&) = delete;
  SessionGuard& operator=(const SessionGuard&) = delete;

  /// Puts `world` (the links and a scene in the base frame) in charge: the first one starts the
  /// collision worker, a later one replaces the world the worker queries between two queries,
  /// so the old world guards the motion until the new one is in (CollisionMonitor::
  /// replaceWorld). The scene policy (which scan, posed where, without which points) is the
  /// runner's: CollisionScene (collision_scene.hpp).
  void setCollisionWorld(std::unique_ptr<CollisionWorld> world);
  /// The scan's check on every controller cycle for the world in charge (CollisionScene builds
  /// it beside the world); null withdraws it at once. A new world drops it.
  void setCycleCheck(std::shared_ptr<CycleClearanceCheck> check);
  /// Collision scaling on or off (on once a world is given); off withdraws every scaling.
  void setCollisionEnabled(bool on);
  bool collisionEnabled() const;
  /// The worker (null before any scene): its world, latest report and statistics.
  const CollisionMonitor* collision() const { return m_collision.get(); }

  /// Holds every motion command (holds, joint commands, replays) with `why` as the refusal,
  /// while what should guard the motion is not there yet (the first collision world with the
  /// scan being built: CollisionScene); releaseMotionHold() lifts it.
  void holdMotion(const std::string& why);
  void releaseMotionHold() { m_motion_hold.clear(); }
  /// Why motion is held now (empty: it is not).
  const std::string& motionHold() const { return m_motion_hold; }

  /// Where a headset sees the operator's `part` now, in its world frame (z up); nullopt: not
  /// tracked (or the hand that guides), it leaves the collision world at once. Without a valid
  /// placement (None, Stale) nothing can be posed: an OperatorUnprotected event says so once.
  void trackOperator(OperatorPart part, const std::optional<Eigen::Vector3d>& p_world);
  /// A headset has tracked the operator in this session (the collision scene then builds a
  /// world even without a scan).
  bool operatorSeen() const { return m_operator_seen; }
  /// The operator's obstacles as last handed to the collision worker (base frame).
  const OperatorObstacles& operatorObstacles() const { return m_operator; }

  /// Poses the fresh operator parts in the base frame with the mode's band and hands them to the
  /// collision worker; drops the stale ones. The Session calls it on every tick and frame.
  void updateOperator();
  /// Stops the collision worker and drops its world (the Session's robot is switched out).
  void dropCollisionWorld();

 private:
  struct TrackedPart {
    std::optional<Eigen::Vector3d> p_world;
    double time_s = 0.0;  ///< when it was heard of
  };

  SessionGuardContext m_context;
  std::unique_ptr<CollisionMonitor> m_collision;
  bool m_collision_enabled = true;
  std::string m_motion_hold;                    ///< holdMotion()'s reason; empty: not held
  std::array<TrackedPart, 3> m_operator_parts;  ///< by OperatorPart
  OperatorObstacles m_operator;
  bool m_operator_seen = false;
  bool m_operator_unprotected_said = false;
};

}  // namespace hg
