#pragma once
/// The operator as moving obstacles of the collision world (core/collision/README.md, "The
/// operator"): the head (a sphere), the body (a vertical capsule from below the head to the
/// floor) and the hands that do not guide (small spheres), from the headset's own tracking.
/// The session poses them in the robot base frame (SessionGuard::trackOperator); the collision
/// world measures every moving link against them with its own stop and slow-down distances.

#include <Eigen/Core>
#include <optional>

namespace hg {

/// A distance band: the speed falls from 1 at slow_down_m to 0 at stop_m.
struct ClearanceBand {
  double slow_down_m = 1.0;  ///< the override falls from 1 below this distance, m
  double stop_m = 0.5;       ///< and is 0 at this distance, m
};

/// The operator's protection (SessionSettings::operator_protection).
struct OperatorProtectionSettings {
  double head_radius_m = 0.15;  ///< the head sphere about the headset's position
  double body_radius_m = 0.20;  ///< the body capsule (shoulders), below the head sphere
  double hand_radius_m = 0.06;  ///< a hand that does not guide
  /// The floor in the headset's world frame, z, m: the web page tracks in WebXR's
  /// `local-floor` space, whose floor is y = 0 (world z = 0).
  double floor_z_world_m = 0.0;
  double stale_s = 0.2;  ///< a head or hand not heard from for this long is dropped, s
  /// Replays, joint commands, mouse guidance, tracks: the robot slows from 1 m and stops 0.5 m
  /// from the operator (head, body and hands).
  ClearanceBand remote{1.0, 0.5};
  /// A headset guides: the guided link and the guiding hand are exempt, the rest of the arm
  /// slows from 0.3 m and stops 0.1 m from the head, the body and the other hand.
  ClearanceBand guidance{0.3, 0.1};
};

/// Where the operator is now, robot base frame (what CollisionWorld::setOperator() takes).
struct OperatorObstacles {
  std::optional<Eigen::Vector3d> head;  ///< the head sphere's centre
  /// The body capsule's axis: from just below the head sphere down to the floor (none when the
  /// head is too low for one).
  std::optional<Eigen::Vector3d> body_top, body_bottom;
  std::optional<Eigen::Vector3d> left_hand, right_hand;  ///< centres of hands that do not guide
  double head_radius_m = 0.15, body_radius_m = 0.20, hand_radius_m = 0.06;
  ClearanceBand band;     ///< the mode's distances
  int exempt_frame = -1;  ///< the guided link's kinematic frame, not checked (−1: none)
  bool any() const { return head || body_top || left_hand || right_hand; }
};

}  // namespace hg
