#pragma once
/// The robot a session drives, built once from its files: the model, the chain from base to
/// tip, its kinematics and the generator's limits (the leash's, a replay's path rates).
/// Built where it is loaded (the constructor throws LoadError); nothing in it changes after.

#include "core/kinematics/kinematic_model.hpp"
#include "core/model/chain.hpp"
#include "core/model/robot_model.hpp"
#include "core/motion/motion_controller.hpp"

namespace hg {

struct SessionSettings;

class SessionRobot {
 public:
  /// Loads settings.model_file and finds the chain. Throws LoadError.
  explicit SessionRobot(const SessionSettings& settings);
  SessionRobot(const SessionRobot&) = delete;
  SessionRobot& operator=(const SessionRobot&) = delete;

  const RobotModel& model() const { return m_model; }
  const Chain& chain() const { return m_chain; }
  const KinematicModel& kinematics() const { return m_kinematics; }
  /// The generator's limits with the settings' fractions (MotionLimits::fromModel).
  const MotionLimits& limits() const { return m_limits; }

 private:
  RobotModel m_model;
  Chain m_chain;
  KinematicModel m_kinematics;  ///< refers to m_model: the robot does not move in memory
  MotionLimits m_limits;
};

}  // namespace hg
