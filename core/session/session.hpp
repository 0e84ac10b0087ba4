#pragma once
/// A HandGuide session ties the pieces together: the robot model, its kinematics, the guidance
/// engine, the robot link and the registration result T_world_base. The GUI, `handguide-cli
/// serve` and (later) the headset server all drive one Session.
///
/// Data flow: hand frames (world or base frame) → guidance engine → joint targets → the link's
/// motion generator → robot. Safety: release of the hold lets the generator settle on the last
/// target; lost hand tracking, a lost headset or stop() bring the robot to a smooth stop.
///
/// Threading: not thread-safe. One owner thread (the GUI thread or the CLI main thread) calls
/// every method; the link runs its own cycle thread behind the RobotLink contract.

#include <Eigen/Geometry>
#include <filesystem>
#include <memory>

#include "core/guidance/guidance_engine.hpp"
#include "core/kinematics/kinematic_model.hpp"
#include "core/link/robot_link.hpp"
#include "core/model/chain.hpp"
#include "core/model/model_loader.hpp"
#include "core/model/robot_model.hpp"
#include "core/motion/motion_controller.hpp"

namespace hg {

struct SessionSettings {
  std::filesystem::path model_file;  ///< .urdf or .xacro
  ModelLoadSettings model;
  std::string base_link, tip_link;  ///< empty: root and deepest leaf
  GuidanceSettings guidance;
  MotionSettings motion;  ///< generator cycle, limit fractions, TCP cap
};

class Session {
 public:
  /// Loads the model and builds kinematics and guidance. Throws LoadError.
  explicit Session(const SessionSettings& settings);
  ~Session();

  /// Takes ownership of a robot link (simulated, RSI, ...) and connects it. Returns false and
  /// fills `error` when it cannot start; the session keeps running without a robot.
  bool attachLink(std::unique_ptr<RobotLink> link, std::string& error);
  /// Disconnects and drops the link.
  void detachLink();
  bool hasLink() const { return m_link != nullptr; }
  RobotLink* link() { return m_link.get(); }

  /// Link push/pull for one hand frame in the robot base frame; forwards moved targets.
  GuidanceOutput handFrameInBase(const HandFrame& frame);
  /// The same for a hand frame in the headset world frame (uses T_world_base).
  GuidanceOutput handFrameInWorld(const HandFrame& frame);
  /// End-effector drag towards a tool pose in the base frame; forwards the new targets.
  EndEffectorDragResult dragEndEffector(const Eigen::Isometry3d& T_base_target);
  /// Sets joint targets directly (robot panel, trajectory replay); false when rejected.
  bool commandJoints(const JointVector& q);
  /// Ends a hold: no new targets; the generator settles on the last one.
  void release();
  /// Hand tracking or the headset was lost: release and bring the robot to a smooth stop.
  void inputLost();
  /// Stop everything now (the Stop action): smooth jerk-limited stop, guidance released.
  void stop();
  /// Re-aligns the guidance targets with the robot's measured joints (e.g. after a stop or at
  /// connect), so the next hand frame starts from where the robot really is.
  void syncGuidanceToRobot();

  const RobotModel& model() const { return m_model; }
  const Chain& chain() const { return m_chain; }
  const KinematicModel& kinematics() const { return m_kinematics; }
  GuidanceEngine& guidance() { return *m_guidance; }
  const GuidanceEngine& guidance() const { return *m_guidance; }
  const SessionSettings& settings() const { return m_settings; }

  const Eigen::Isometry3d& T_world_base() const { return m_T_world_base; }
  void setT_world_base(const Eigen::Isometry3d& T) { m_T_world_base = T; }

 private:
  void forwardTargets();

  SessionSettings m_settings;
  RobotModel m_model;
  Chain m_chain;
  KinematicModel m_kinematics;
  std::unique_ptr<GuidanceEngine> m_guidance;
  std::unique_ptr<RobotLink> m_link;
  Eigen::Isometry3d m_T_world_base = Eigen::Isometry3d::Identity();
  bool m_resync_on_next_hold = false;
};

}  // namespace hg
