#pragma once
/// The robot a session drives, built once from its files: the model, the chain from base to
/// tip, its kinematics and the generator's limits (the leash's, a replay's path rates).
/// loadSessionRobot() builds one at the loader's edge; a Session takes it at construction and
/// Session::switchRobot() swaps it for another. Nothing in it changes after it is built.
///
/// Shared and const: the collision scene's build threads keep the robot they build for alive
/// (shared_from_this()) while the session may already drive another.

#include <filesystem>
#include <memory>
#include <string>

#include "core/common/result.hpp"
#include "core/kinematics/kinematic_model.hpp"
#include "core/model/chain.hpp"
#include "core/model/model_loader.hpp"
#include "core/model/robot_model.hpp"
#include "core/motion/motion_controller.hpp"

namespace hg {

struct SessionSettings;

class SessionRobot : public std::enable_shared_from_this<SessionRobot> {
 public:
  /// Loads settings.model_file and finds the chain from settings.base_link to tip_link, with
  /// settings.motion's limit fractions. Throws LoadError.
  explicit SessionRobot(const SessionSettings& settings);
  SessionRobot(const SessionRobot&) = delete;
  SessionRobot& operator=(const SessionRobot&) = delete;

  const RobotModel& model() const { return m_model; }
  const Chain& chain() const { return m_chain; }
  const KinematicModel& kinematics() const { return m_kinematics; }
  /// The generator's limits with the settings' fractions (MotionLimits::fromModel).
  const MotionLimits& limits() const { return m_limits; }
  /// The file it was loaded from and how (package paths, xacro arguments).
  const std::filesystem::path& modelFile() const { return m_model_file; }
  const ModelLoadSettings& loadSettings() const { return m_load; }
  /// "kr5_arc (6 joints)": how events and logs name it.
  std::string describe() const;

 private:
  std::filesystem::path m_model_file;
  ModelLoadSettings m_load;
  RobotModel m_model;
  Chain m_chain;
  KinematicModel m_kinematics;  ///< refers to m_model: the robot does not move in memory
  MotionLimits m_limits;
};

/// The robot settings.model_file describes (model_file, model, base_link, tip_link and the
/// limit fractions of settings.motion), or the loader's error (kind Parse, the file named).
Result<std::shared_ptr<const SessionRobot>> loadSessionRobot(const SessionSettings& settings);

}  // namespace hg
