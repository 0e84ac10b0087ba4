#include "core/session/session_robot.hpp"

#include "core/common/error.hpp"
#include "core/session/session.hpp"

namespace hg {

SessionRobot::SessionRobot(const SessionSettings& settings)
    : m_model_file(settings.model_file),
      m_load(settings.model),
      m_model(loadRobotModel(settings.model_file, settings.model)),
      m_chain(findChain(m_model, settings.base_link, settings.tip_link)),
      m_kinematics(KinematicModel::build(m_model, m_chain)),
      m_limits(MotionLimits::fromModel(m_kinematics, settings.motion)) {}

std::string SessionRobot::describe() const {
  return m_model.name + " (" + std::to_string(m_kinematics.dof()) + " joints)";
}

Result<std::shared_ptr<const SessionRobot>> loadSessionRobot(const SessionSettings& settings) {
  try {
    return std::shared_ptr<const SessionRobot>(std::make_shared<SessionRobot>(settings));
  } catch (const LoadError& e) {
    return Error::fromLoadError(e);
  }
}

}  // namespace hg
