#include "core/session/session_types.hpp"

namespace hg {

std::string InputId::name() const {
  switch (kind) {
    case InputKind::Mouse:
      return "mouse";
    case InputKind::Headset:
      return "headset " + std::to_string(id);
    case InputKind::Track:
      return "track";
    case InputKind::Ros:
      return "ros";
    case InputKind::Replay:
      return "replay";
  }
  return "input";
}

const char* stopReasonName(StopReason reason) {
  switch (reason) {
    case StopReason::Released:
      return "released";
    case StopReason::TrackingLost:
      return "tracking_lost";
    case StopReason::ConnectionLost:
      return "connection_lost";
    case StopReason::RobotLinkLost:
      return "robot_link_lost";
    case StopReason::WorldReset:
      return "world_reset";
    case StopReason::Drift:
      return "drift";
    case StopReason::StopCommand:
      return "stop";
  }
  return "stop";
}

const char* motionStateName(MotionState state) {
  switch (state) {
    case MotionState::Idle:
      return "idle";
    case MotionState::Moving:
      return "moving";
    case MotionState::Stopping:
      return "stopping";
    case MotionState::Fault:
      return "fault";
  }
  return "fault";
}

}  // namespace hg
