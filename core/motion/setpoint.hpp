#pragma once
/// One exact setpoint of a time-parameterised path (setpoint-stream mode, see
/// core/link/setpoint_source.hpp) and the safety filter's verdict on it.

#include "core/motion/clearance_feed.hpp"
#include "core/motion/joint_vector.hpp"

namespace hg {

/// Joint state a link should command in one cycle.
struct Setpoint {
  JointVector position;      ///< rad
  JointVector velocity;      ///< rad/s
  JointVector acceleration;  ///< rad/s²
  /// What the source did for the operator's clearance pairs this cycle, when it slows and stops
  /// for them itself (a path stream, along its path): its speed scale and the pair it slowed or
  /// stopped for. Published as the cycle's clearance verdict when the filter follows the
  /// setpoint (object_a < 0: the source did nothing of the kind).
  ClearanceVerdict clearance;
};

/// What the safety filter (MotionController::follow()) found. Anything but Followed means the
/// setpoint was refused and the generator brakes to its shortest stop instead.
enum class FollowResult {
  Followed,             ///< within every limit: commanded exactly
  WrongSize,            ///< not the robot's number of joints, or not finite
  OutsideLimits,        ///< a position outside the joint limits
  NoStopInLimits,       ///< its shortest stop would leave the joint limits
  TooFast,              ///< |q̇| above the (scaled) velocity limit
  TooMuchAcceleration,  ///< |q̈| above the acceleration limit
  Discontinuous,        ///< not reachable from the previous setpoint within the jerk limit
  TcpTooFast,           ///< TCP speed above the cap
  StopRequested,        ///< a stop was requested while streaming
  LinkRestarted,        ///< the link lost its robot and started a new session (RSI re-armed)
  Collision             ///< its shortest stop would come within a collision stop distance
};

/// A refusal: which check, and the joint (−1 when none applies).
struct FollowVerdict {
  FollowResult result = FollowResult::Followed;
  int joint = -1;
};

/// "followed", "wrong_size", "outside_limits", "no_stop_within_limits", "too_fast",
/// "too_much_acceleration", "discontinuous", "tcp_too_fast", "stop_requested",
/// "link_restarted" or "collision".
const char* followResultName(FollowResult result);

}  // namespace hg
