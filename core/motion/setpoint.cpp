#include "core/motion/setpoint.hpp"

namespace hg {

const char* followResultName(FollowResult result) {
  switch (result) {
    case FollowResult::Followed:
      return "followed";
    case FollowResult::WrongSize:
      return "wrong_size";
    case FollowResult::OutsideLimits:
      return "outside_limits";
    case FollowResult::NoStopInLimits:
      return "no_stop_within_limits";
    case FollowResult::TooFast:
      return "too_fast";
    case FollowResult::TooMuchAcceleration:
      return "too_much_acceleration";
    case FollowResult::Discontinuous:
      return "discontinuous";
    case FollowResult::TcpTooFast:
      return "tcp_too_fast";
    case FollowResult::StopRequested:
      return "stop_requested";
    case FollowResult::LinkRestarted:
      return "link_restarted";
    case FollowResult::Collision:
      return "collision";
  }
  return "followed";
}

}  // namespace hg
