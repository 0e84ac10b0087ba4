#include "core/session/session_guard.hpp"

#include "core/collision/collision_monitor.hpp"
#include "core/session/placement_keeper.hpp"
#include "core/session/session_events.hpp"

namespace hg {

SessionGuard::SessionGuard(SessionGuardContext context) : m_context(std::move(context)) {}

SessionGuard::~SessionGuard() = default;

void SessionGuard::dropCollisionWorld() { m_collision.reset(); }

void SessionGuard::setCollisionWorld(std::unique_ptr<CollisionWorld> world) {
  if (!m_collision) {
    m_collision = std::make_unique<CollisionMonitor>(std::move(world), m_context.clearance);
  } else {
    m_collision->replaceWorld(std::move(world));
  }
  m_collision->setOperator(m_operator);
  if (m_collision_enabled) m_collision->start();
}

void SessionGuard::setCycleCheck(std::shared_ptr<CycleClearanceCheck> check) {
  if (m_collision) m_collision->setCycleCheck(std::move(check));
}

void SessionGuard::setCollisionEnabled(bool on) {
  m_collision_enabled = on;
  if (!m_collision) return;
  if (on)
    m_collision->start();
  else
    m_collision->stop();
}

bool SessionGuard::collisionEnabled() const {
  return m_collision_enabled && m_collision != nullptr;
}

void SessionGuard::holdMotion(const std::string& why) {
  if (m_motion_hold.empty()) m_context.end_hold();
  m_motion_hold = why;
}

void SessionGuard::trackOperator(OperatorPart part, const std::optional<Eigen::Vector3d>& p_world) {
  TrackedPart& tracked = m_operator_parts[static_cast<std::size_t>(part)];
  tracked.p_world = p_world && p_world->allFinite() ? p_world : std::nullopt;
  tracked.time_s = m_context.events.now_s();
  m_operator_seen = m_operator_seen || tracked.p_world.has_value();
  updateOperator();
}

void SessionGuard::updateOperator() {
  const OperatorProtectionSettings& settings = m_context.operator_protection;
  const double now = m_context.events.now_s();
  std::array<std::optional<Eigen::Vector3d>, 3> fresh;
  bool any = false;
  for (std::size_t i = 0; i < fresh.size(); ++i) {
    const TrackedPart& part = m_operator_parts[i];
    if (part.p_world && now - part.time_s <= settings.stale_s) fresh[i] = part.p_world;
    any = any || fresh[i].has_value();
  }
  OperatorObstacles obstacles;
  obstacles.head_radius_m = settings.head_radius_m;
  obstacles.body_radius_m = settings.body_radius_m;
  obstacles.hand_radius_m = settings.hand_radius_m;
  const std::optional<InputId> controller = m_context.controller();
  const bool headset_guides = controller && controller->kind == InputKind::Headset;
  obstacles.band = headset_guides ? settings.guidance : settings.remote;
  obstacles.exempt_frame = headset_guides ? m_context.held_frame() : -1;
  const PlacementKeeper& placement = m_context.placement;
  const bool placed = placement.placed();
  if (any && !placed && !m_operator_unprotected_said) {
    m_operator_unprotected_said = true;
    m_context.events.post(
        SessionEvent::Kind::OperatorUnprotected, StopReason::StopCommand,
        placement.kind() == Placement::Stale
            ? "the operator is not protected: the headset's world frame was reset, so "
              "their head and hands cannot be placed around the robot until it is "
              "registered or placed again"
            : "the operator is not protected: the robot has no place in the headset's "
              "world yet, so their head and hands cannot be placed around it (accept a "
              "registration or place the robot)");
  }
  if (placed) {
    m_operator_unprotected_said = false;
    const Eigen::Isometry3d T_base_world = placement.T_world_base().inverse();
    const auto toBase = [&T_base_world](const std::optional<Eigen::Vector3d>& p) {
      return p ? std::optional<Eigen::Vector3d>(T_base_world * *p) : std::nullopt;
    };
    const auto& head = fresh[static_cast<std::size_t>(OperatorPart::Head)];
    obstacles.head = toBase(head);
    if (head) {
      // The body: a vertical capsule from just below the head sphere down to the floor.
      const double r = settings.body_radius_m;
      const double top_z = head->z() - settings.head_radius_m - r;
      const double bottom_z = settings.floor_z_world_m + r;
      if (r > 0.0 && top_z >= bottom_z) {
        obstacles.body_top = T_base_world * Eigen::Vector3d(head->x(), head->y(), top_z);
        obstacles.body_bottom = T_base_world * Eigen::Vector3d(head->x(), head->y(), bottom_z);
      }
    }
    obstacles.left_hand = toBase(fresh[static_cast<std::size_t>(OperatorPart::LeftHand)]);
    obstacles.right_hand = toBase(fresh[static_cast<std::size_t>(OperatorPart::RightHand)]);
  }
  m_operator = obstacles;
  if (m_collision) m_collision->setOperator(m_operator);
}

}  // namespace hg
