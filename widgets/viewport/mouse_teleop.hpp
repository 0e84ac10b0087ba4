#pragma once
/// Mouse teleoperation through the same guidance engine as the headset. Press on a link and
/// drag: the pointer is carried onto a drag plane that faces the camera at the grab point's
/// depth and becomes a virtual hand point for link push/pull. The end-effector sphere translates
/// the tool; its rings rotate it about the world axes (end-effector drag). The seed cube's gizmo
/// moves the registration seed. Hold-to-run: motion only while the button is held; releasing
/// calls Session::release().

#include <Eigen/Geometry>

#include "bridge/session_controller.hpp"
#include "widgets/viewport/camera.hpp"

namespace hg {

enum class Grab {
  None,
  Link,         ///< link push/pull
  EeTranslate,  ///< the end-effector sphere
  EeRotateX,    ///< rings about the world axes
  EeRotateY,
  EeRotateZ,
  SeedTranslateX,  ///< seed gizmo arrows (seed frame axes)
  SeedTranslateY,
  SeedTranslateZ,
  SeedRotate  ///< seed gizmo ring about world z
};

/// Where the grabbable handles are (world frame), shared by drawing and picking.
struct HandleLayout {
  Eigen::Isometry3d T_world_tool = Eigen::Isometry3d::Identity();  ///< the sphere's pose
  double sphere_radius_m = 0.05;
  double ring_radius_m = 0.09;
  Eigen::Isometry3d T_world_seed = Eigen::Isometry3d::Identity();
  double seed_cube_m = 0.2;
  double seed_arrow_m = 0.5;
  double seed_ring_m = 0.3;
};

class MouseTeleop {
 public:
  explicit MouseTeleop(SessionController& controller);

  /// The handles at the current state (the sphere follows the drag target while dragging).
  HandleLayout layout() const;
  /// What a press on `ray` would grab (no side effects); the robot link in `frame`.
  Grab hitTest(const Ray& ray, int& frame, Eigen::Vector3d& point) const;
  /// Grabs what is under the ray; false when nothing is (the camera may then orbit).
  bool press(const Ray& ray, const Eigen::Vector3d& camera_forward, double time_s);
  /// Carries the grab to the pointer's new ray.
  void move(const Ray& ray, double time_s);
  /// Hold-to-run tick while the button stays down: end-effector drag keeps converging.
  void tick(double time_s);
  /// Ends the grab (Session::release()).
  void release();

  Grab active() const { return m_grab; }
  int heldFrame() const { return m_grab == Grab::Link ? m_frame : -1; }
  /// The virtual hand point (world), valid while a link is held.
  const Eigen::Vector3d& handPoint() const { return m_hand_world; }
  /// The end-effector drag target (world), valid during an end-effector grab.
  const Eigen::Isometry3d& eeTarget() const { return m_ee_target; }

 private:
  bool grabbed(Grab grab, const Ray& ray, const Eigen::Vector3d& point, int frame,
               const Eigen::Vector3d& camera_forward, double time_s);
  void sendHand(const Eigen::Vector3d& world, double time_s);
  Eigen::Vector3d toBase(const Eigen::Vector3d& world) const;
  void sendEeTarget();
  double nextTime(double time_s);

  SessionController& m_controller;
  Grab m_grab = Grab::None;
  int m_frame = -1;
  Eigen::Vector3d m_plane_point = Eigen::Vector3d::Zero(),
                  m_plane_normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d m_grab_point = Eigen::Vector3d::Zero();
  Eigen::Vector3d m_hand_world = Eigen::Vector3d::Zero();
  Eigen::Isometry3d m_ee_start = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d m_ee_target = Eigen::Isometry3d::Identity();
  CellSeed m_seed_start;
  double m_last_time = -1.0;
  bool m_ee_reached = false;
};

}  // namespace hg
