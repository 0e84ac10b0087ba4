#pragma once
/// The vocabulary of the session's rules: who gives input, why the robot stopped, what the
/// motion is doing, and the events drivers report (session.hpp); the placement's own
/// vocabulary is core/placement's.

#include <cstdint>
#include <optional>
#include <string>

#include "core/guidance/end_effector_drag.hpp"
#include "core/guidance/guidance_engine.hpp"
#include "core/placement/robot_placement.hpp"

namespace hg {

/// Where input comes from. Streaming inputs (a headset, a ROS bridge) send frames at a steady
/// rate, so silence while holding means lost tracking; the mouse sends only on change, and a
/// track's player judges the gaps in its own timestamps (serve --hand-timeout).
enum class InputKind { Mouse, Headset, Track, Ros, Replay };

struct InputId {
  InputKind kind = InputKind::Mouse;
  std::uint64_t id = 0;  ///< distinguishes several headsets

  bool operator==(const InputId&) const = default;
  bool streaming() const { return kind == InputKind::Headset || kind == InputKind::Ros; }
  /// "mouse", "headset 3", "track", "ros", "replay".
  std::string name() const;
};

/// The input a trajectory replay controls the robot as (SessionControl::beginReplay).
inline constexpr InputId kReplayInput{InputKind::Replay, 0};

enum class StopReason {
  Released,        ///< the controller let go
  TrackingLost,    ///< no hand frame within the timeout while holding
  ConnectionLost,  ///< the controlling input's connection closed
  RobotLinkLost,   ///< the robot link went Lost or Fault
  StopCommand,     ///< the Stop action or a headset's `stop`
  WorldReset,      ///< the headset's world frame was reset (`world_reset`, or a head jump)
  Drift            ///< the spatial map moved under the accepted registration (drift check)
};
/// "released", "tracking_lost", "connection_lost", "robot_link_lost", "stop", "world_reset",
/// "drift".
const char* stopReasonName(StopReason reason);

/// What the robot's motion is doing, as the headset protocol reports it.
enum class MotionState { Idle, Moving, Stopping, Fault };
/// "idle", "moving", "stopping", "fault".
const char* motionStateName(MotionState state);

/// A part of the operator the headset tracks (SessionGuard::trackOperator).
enum class OperatorPart { Head, LeftHand, RightHand };

struct SessionEvent {
  enum class Kind {
    Stopped,          ///< a smooth stop began (`reason`)
    ControlAcquired,  ///< `message` names the input
    ControlReleased,
    RobotLinkChanged,  ///< the robot link's state changed (`message` names the new state)
    /// Motion braked for a collision (`message`: "blocked by collision: link_4 ↔ scan, 2.0 cm")
    /// or for the operator ("stopped: link_4 0.48 m from the operator's head").
    CollisionBlocked,
    /// Motion that stopped for the operator goes on again ("resumed: link_4 0.62 m from the
    /// operator's head"): once per stop.
    OperatorCleared,
    PlacementChanged,  ///< T_world_base or how it came about changed (`message`: placementName)
    /// The headset tracks the operator, but the robot has no valid place in its world: the
    /// operator is not protected (`message` says why); said once until the robot is placed.
    OperatorUnprotected,
    DriftChecked,  ///< a drift check of the accepted registration (`message`: its summary)
    RobotChanged   ///< Session::switchRobot() (`message`: SessionRobot::describe())
  };
  double time_s = 0.0;
  Kind kind = Kind::Stopped;
  StopReason reason = StopReason::StopCommand;
  std::string message;
  /// The input that caused it (taking or giving back control, letting go, its tracking or its
  /// connection lost); nullopt when none did (the link, collision, a stop, reset or placement).
  std::optional<InputId> origin;
};

/// One hand frame's outcome.
struct SessionInput {
  GuidanceOutput guidance;
  bool refused = false;  ///< the frame moved nothing because of a rule
  std::string why;       ///< the rule, for the user
};

/// One drag frame's outcome.
struct SessionDrag {
  EndEffectorDragResult drag;
  bool refused = false;
  std::string why;
};

struct SessionCounters {
  std::uint64_t refused_frames = 0;       ///< held frames refused by a rule
  std::uint64_t releases = 0;             ///< holds ended by release
  std::uint64_t input_losses = 0;         ///< holds ended by lost tracking or connection
  std::uint64_t link_losses = 0;          ///< stops for a lost robot link
  std::uint64_t stops = 0;                ///< stop() calls (Stop action, headset `stop`)
  std::uint64_t collision_slowdowns = 0;  ///< the collision override fell below 1
  std::uint64_t collision_stops = 0;      ///< a pair came within its stop distance (brake)
  std::uint64_t world_resets = 0;         ///< the headset's world frame was reset
  std::uint64_t drift_stops = 0;          ///< drift checks that found the map moved too far
};

}  // namespace hg
