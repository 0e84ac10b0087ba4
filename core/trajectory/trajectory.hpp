#pragma once
/// A taught trajectory: timed joint waypoints (commanded, and measured when recorded) plus the
/// metadata that travels with them. Plain data; the algorithms live beside it (interpolation,
/// retime, edit_commands, trajectory_io, krl_export). Units: seconds and radians (metres for
/// prismatic joints), as everywhere in core.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace hg {

/// How positions run between two waypoints (see FORMAT.md for the exact formulas).
enum class Interpolation {
  /// Monotone piecewise-cubic Hermite (PCHIP, Fritsch–Carlson slopes), at rest at the first and
  /// last waypoint: passes every waypoint without stopping and never overshoots it per joint.
  Pchip,
  /// Straight joint-space segments with a quintic rest-to-rest (minimum-jerk) time law: stops at
  /// every waypoint; position, velocity, acceleration and jerk are continuous.
  StopAtWaypoints,
  /// Piecewise quintic Hermite through the waypoints, at rest at both ends: passes every
  /// waypoint without stopping, never overshoots it per joint, and position, velocity and
  /// acceleration are continuous (bounded jerk), so a robot can follow it exactly and any time
  /// scaling of it keeps the same path. What `trajectory retime` writes by default.
  Quintic
};

/// One timed point.
struct Waypoint {
  double t_s = 0.0;          ///< time since the trajectory's clock origin, s
  Eigen::VectorXd q;         ///< commanded joints, rad (the path replay and export follow)
  Eigen::VectorXd measured;  ///< measured joints, rad; empty when not recorded

  bool operator==(const Waypoint& other) const;  ///< bitwise on every value
};

struct TrajectoryMetadata {
  std::string name;                      ///< free text chosen by the user
  std::string robot;                     ///< robot (URDF) name
  std::vector<std::string> joint_names;  ///< movable chain joints, base → tip
  std::string created_utc;               ///< ISO 8601, e.g. "2024-05-01T12:00:00Z"
  std::string source;                    ///< "recording", "csv", "edit", ... (free text)

  bool operator==(const TrajectoryMetadata& other) const = default;
};

struct Trajectory {
  TrajectoryMetadata metadata;
  Interpolation interpolation = Interpolation::Pchip;
  std::vector<Waypoint> waypoints;  ///< strictly increasing t_s

  int dof() const { return static_cast<int>(metadata.joint_names.size()); }
  std::size_t size() const { return waypoints.size(); }
  bool empty() const { return waypoints.empty(); }
  /// t of the last waypoint minus t of the first, s (0 when fewer than two).
  double duration() const;
  bool operator==(const Trajectory& other) const;  ///< bitwise on every value
};

/// One structural problem of a trajectory, located by waypoint and field.
struct TrajectoryProblem {
  int waypoint = -1;   ///< index, -1 for the trajectory as a whole
  std::string field;   ///< e.g. "t", "q[2]", "measured", "joint_names"
  std::string reason;  ///< what is wrong, with the offending value
};

/// Every structural problem: joint vectors of the wrong size, non-finite values, times that are
/// negative, non-finite or not strictly increasing, duplicate or empty joint names. Empty when
/// the trajectory is usable. Joint limits and singularities are checkTrajectory()'s business.
std::vector<TrajectoryProblem> validateTrajectory(const Trajectory& trajectory);

/// "waypoint 3, q[2]: is NaN" (or "joint_names: ..." for trajectory-wide problems).
std::string describe(const TrajectoryProblem& problem);

/// The current time as ISO 8601 UTC with second resolution.
std::string utcTimestamp();

/// "pchip", "stop_at_waypoints" or "quintic" (the names FORMAT.md uses).
const char* interpolationName(Interpolation interpolation);

}  // namespace hg
