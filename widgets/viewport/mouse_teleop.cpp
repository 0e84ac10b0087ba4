#include "widgets/viewport/mouse_teleop.hpp"

#include <cmath>
#include <limits>

#include "widgets/viewport/picking.hpp"

namespace hg {
namespace {

/// Parameter along the line o + s·u of its closest approach to the ray.
double closestOnLine(const Ray& ray, const Eigen::Vector3d& o, const Eigen::Vector3d& u) {
  const Eigen::Vector3d w = o - ray.origin;
  const double b = u.dot(ray.direction), d = u.dot(w), e = ray.direction.dot(w);
  const double denom = 1.0 - b * b;
  return denom > 1e-9 ? (b * e - d) / denom : 0.0;
}

Grab rotateGrab(int axis) {
  return axis == 0 ? Grab::EeRotateX : axis == 1 ? Grab::EeRotateY : Grab::EeRotateZ;
}

Grab seedGrab(int axis) {
  return axis == 0 ? Grab::SeedTranslateX : axis == 1 ? Grab::SeedTranslateY : Grab::SeedTranslateZ;
}

int axisOf(Grab grab) {
  switch (grab) {
    case Grab::EeRotateX:
    case Grab::SeedTranslateX:
      return 0;
    case Grab::EeRotateY:
    case Grab::SeedTranslateY:
      return 1;
    default:
      return 2;
  }
}

}  // namespace

MouseTeleop::MouseTeleop(SessionController& controller) : m_controller(controller) {}

HandleLayout MouseTeleop::layout() const {
  HandleLayout layout;
  layout.T_world_seed = T_world_seed(m_controller.placement().seed());
  const Session* session = m_controller.session();
  if (!session) return layout;
  const double scale = m_controller.placement().displayScale();
  layout.sphere_radius_m *= scale;
  layout.ring_radius_m *= scale;
  const bool ee_grab = m_grab == Grab::EeTranslate || m_grab == Grab::EeRotateX ||
                       m_grab == Grab::EeRotateY || m_grab == Grab::EeRotateZ;
  if (ee_grab) {
    layout.T_world_tool = m_ee_target;
    return layout;
  }
  const auto& poses = m_controller.measuredPoses();
  const int tip = session->robot().kinematics().tip_frame;
  if (tip < static_cast<int>(poses.size())) {
    layout.T_world_tool.translation() =
        m_controller.placement().T_world_display() * poses[tip].translation();
    layout.T_world_tool.linear() =
        m_controller.placement().T_world_base().linear() * poses[tip].linear();
  }
  return layout;
}

Grab MouseTeleop::hitTest(const Ray& ray, int& frame, Eigen::Vector3d& point) const {
  frame = -1;
  const HandleLayout handles = layout();
  double best = std::numeric_limits<double>::infinity();
  Grab grab = Grab::None;
  auto consider = [&](std::optional<double> t, Grab candidate) {
    if (t && *t < best) {
      best = *t;
      grab = candidate;
    }
  };
  const Eigen::Vector3d seed_origin = handles.T_world_seed.translation();
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d tip =
        seed_origin + handles.T_world_seed.linear().col(k) * handles.seed_arrow_m;
    consider(intersectSegment(ray, seed_origin + (tip - seed_origin) * 0.5, tip, 0.025),
             seedGrab(k));
  }
  consider(intersectRing(ray, seed_origin, Eigen::Vector3d::UnitZ(), handles.seed_ring_m, 0.02),
           Grab::SeedRotate);
  if (m_controller.hasSession() && m_controller.mode() == GuidanceMode::EndEffectorDrag) {
    const Eigen::Vector3d c = handles.T_world_tool.translation();
    const double tolerance = std::max(0.012, handles.ring_radius_m * 0.12);
    for (int k = 0; k < 3; ++k)
      consider(intersectRing(ray, c, Eigen::Vector3d::Unit(k), handles.ring_radius_m, tolerance),
               rotateGrab(k));
    consider(intersectSphere(ray, c, handles.sphere_radius_m), Grab::EeTranslate);
  }
  if (grab != Grab::None) {
    point = ray.at(best);
    return grab;
  }
  const Session* session = m_controller.session();
  if (!session || m_controller.mode() != GuidanceMode::LinkPushPull) return Grab::None;
  const RobotPick pick =
      pickRobot(session->robot().model(), session->robot().kinematics(),
                m_controller.measuredPoses(), m_controller.placement().T_world_display(), ray);
  if (pick.frame < 0) return Grab::None;
  frame = pick.frame;
  point = pick.point;
  return Grab::Link;
}

bool MouseTeleop::press(const Ray& ray, const Eigen::Vector3d& camera_forward, double time_s) {
  release();
  int frame = -1;
  Eigen::Vector3d point;
  const Grab grab = hitTest(ray, frame, point);
  if (grab == Grab::None) return false;
  return grabbed(grab, ray, point, frame, camera_forward, time_s);
}

bool MouseTeleop::grabbed(Grab grab, const Ray& ray, const Eigen::Vector3d& point, int frame,
                          const Eigen::Vector3d& camera_forward, double time_s) {
  const HandleLayout handles = layout();
  m_grab = grab;
  m_frame = frame;
  m_plane_normal = camera_forward;
  m_plane_point = point;
  switch (grab) {
    case Grab::Link:
      m_controller.clearHandTrace();
      m_hand_world = point;
      sendHand(point, time_s);  // the first held frame only anchors the hold
      return true;
    case Grab::EeTranslate:
    case Grab::EeRotateX:
    case Grab::EeRotateY:
    case Grab::EeRotateZ: {
      // Start from the commanded tool pose so the first target does not jump.
      const Session* session = m_controller.session();
      const int tip = session->robot().kinematics().tip_frame;
      const Eigen::Isometry3d& T_base_tip = session->guidance().kinematics().T_base_link[tip];
      m_ee_start.translation() =
          m_controller.placement().T_world_display() * T_base_tip.translation();
      m_ee_start.linear() = m_controller.placement().T_world_base().linear() * T_base_tip.linear();
      m_ee_target = m_ee_start;
      m_plane_point = handles.T_world_tool.translation();
      if (grab != Grab::EeTranslate) m_plane_normal = Eigen::Vector3d::Unit(axisOf(grab));
      const auto t = intersectPlane(ray, m_plane_point, m_plane_normal);
      m_grab_point = t ? ray.at(*t) : point;
      m_ee_reached = true;
      return true;
    }
    case Grab::SeedRotate: {
      m_seed_start = m_controller.placement().seed();
      m_plane_point = m_seed_start.position_m;
      m_plane_normal = Eigen::Vector3d::UnitZ();
      const auto t = intersectPlane(ray, m_plane_point, m_plane_normal);
      m_grab_point = t ? ray.at(*t) : point;
      return true;
    }
    default: {  // seed translation along one of its axes
      m_seed_start = m_controller.placement().seed();
      m_plane_point = m_seed_start.position_m;
      m_plane_normal = handles.T_world_seed.linear().col(axisOf(grab));
      m_grab_point.x() = closestOnLine(ray, m_plane_point, m_plane_normal);
      return true;
    }
  }
}

void MouseTeleop::move(const Ray& ray, double time_s) {
  switch (m_grab) {
    case Grab::None:
      return;
    case Grab::Link: {
      const auto t = intersectPlane(ray, m_plane_point, m_plane_normal);
      if (t) sendHand(ray.at(*t), time_s);
      return;
    }
    case Grab::EeTranslate: {
      const auto t = intersectPlane(ray, m_plane_point, m_plane_normal);
      if (!t) return;
      m_ee_target.translation() = m_ee_start.translation() + (ray.at(*t) - m_grab_point);
      sendEeTarget();
      return;
    }
    case Grab::EeRotateX:
    case Grab::EeRotateY:
    case Grab::EeRotateZ: {
      const auto t = intersectPlane(ray, m_plane_point, m_plane_normal);
      if (!t) return;
      const Eigen::Vector3d v0 = m_grab_point - m_plane_point, v1 = ray.at(*t) - m_plane_point;
      const double angle = std::atan2(m_plane_normal.dot(v0.cross(v1)), v0.dot(v1));
      m_ee_target.linear() =
          Eigen::AngleAxisd(angle, m_plane_normal).toRotationMatrix() * m_ee_start.linear();
      sendEeTarget();
      return;
    }
    case Grab::SeedRotate: {
      const auto t = intersectPlane(ray, m_plane_point, m_plane_normal);
      if (!t) return;
      const Eigen::Vector3d v0 = m_grab_point - m_plane_point, v1 = ray.at(*t) - m_plane_point;
      CellSeed seed = m_seed_start;
      seed.yaw_rad += std::atan2(m_plane_normal.dot(v0.cross(v1)), v0.dot(v1));
      m_controller.placement().setSeed(seed);
      return;
    }
    default: {
      CellSeed seed = m_seed_start;
      const double s = closestOnLine(ray, m_plane_point, m_plane_normal);
      seed.position_m += (s - m_grab_point.x()) * m_plane_normal;
      m_controller.placement().setSeed(seed);
      return;
    }
  }
}

void MouseTeleop::tick(double /*time_s*/) {
  const bool ee_grab = m_grab == Grab::EeTranslate || m_grab == Grab::EeRotateX ||
                       m_grab == Grab::EeRotateY || m_grab == Grab::EeRotateZ;
  if (ee_grab && !m_ee_reached) sendEeTarget();
}

void MouseTeleop::release() {
  const bool moved_robot = m_grab != Grab::None && m_grab != Grab::SeedRotate &&
                           m_grab != Grab::SeedTranslateX && m_grab != Grab::SeedTranslateY &&
                           m_grab != Grab::SeedTranslateZ;
  m_grab = Grab::None;
  m_frame = -1;
  if (moved_robot) m_controller.release();
}

void MouseTeleop::sendHand(const Eigen::Vector3d& world, double time_s) {
  const Session* session = m_controller.session();
  if (!session) return;
  const Eigen::Vector3d target = toBase(world);
  // The engine rejects jumps above max_jump_m as tracking glitches: a fast mouse sweep is
  // carried over in steps of half that, so every step is a valid hand motion.
  const double max_jump = session->guidance().settings().filter.max_jump_m;
  const double step = std::isfinite(max_jump) && max_jump > 0 ? 0.5 * max_jump : 1e9;
  const auto& trace = m_controller.handTrace();
  const bool continuing = !trace.empty() && m_last_time >= 0 && m_hand_world != world;
  const Eigen::Vector3d from = continuing ? trace.back().position_base : target;
  const int steps = std::max(1, static_cast<int>(std::ceil((target - from).norm() / step)));
  for (int i = 1; i <= steps; ++i) {
    const Eigen::Vector3d p = from + (target - from) * (static_cast<double>(i) / steps);
    m_controller.handFrame(nextTime(time_s), p, true, m_frame);
  }
  m_hand_world = world;
}

Eigen::Vector3d MouseTeleop::toBase(const Eigen::Vector3d& world) const {
  return m_controller.placement().T_world_display().inverse() * world;
}

void MouseTeleop::sendEeTarget() {
  Eigen::Isometry3d T_base_target = Eigen::Isometry3d::Identity();
  T_base_target.translation() = toBase(m_ee_target.translation());
  T_base_target.linear() =
      m_controller.placement().T_world_base().linear().transpose() * m_ee_target.linear();
  const EndEffectorDragResult result = m_controller.dragEndEffector(T_base_target);
  m_ee_reached = result.reached || result.out_of_reach;
}

double MouseTeleop::nextTime(double time_s) {
  m_last_time = std::max(time_s, m_last_time + 1e-3);
  return m_last_time;
}

}  // namespace hg
