#include "core/session/session_robot.hpp"

#include "core/model/model_loader.hpp"
#include "core/session/session.hpp"

namespace hg {

SessionRobot::SessionRobot(const SessionSettings& settings)
    : m_model(loadRobotModel(settings.model_file, settings.model)),
      m_chain(findChain(m_model, settings.base_link, settings.tip_link)),
      m_kinematics(KinematicModel::build(m_model, m_chain)),
      m_limits(MotionLimits::fromModel(m_kinematics, settings.motion)) {}

}  // namespace hg
