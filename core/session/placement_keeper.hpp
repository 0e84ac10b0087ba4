#pragma once
/// The session's placement (T_world_base and how it came about): the part of the Session that
/// keeps it and enforces what each kind unlocks ("registration first", session.hpp). Each
/// change is a PlacementChanged event, so every driver hears of a headset's accepted
/// registration (core/headset calls acceptRegistration) as of its own. It knows only the event
/// queue, whether a real robot is attached and how to stop the robot.
///
/// Threading: the session's owner thread, like the Session.

#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "core/placement/robot_placement.hpp"
#include "core/session/session_types.hpp"

namespace hg {

class SessionEvents;

class PlacementKeeper {
 public:
  /// Says its changes to `events`; `real_robot` tells whether a robot link to a real robot is
  /// attached (world input then waits for a placement); `stop` brings the robot to a smooth
  /// stop (the Session's stop(), counted by its reason).
  PlacementKeeper(SessionEvents& events, std::function<bool()> real_robot,
                  std::function<void(StopReason)> stop);
  PlacementKeeper(const PlacementKeeper&) = delete;
  PlacementKeeper& operator=(const PlacementKeeper&) = delete;

  /// An accepted registration (`registration`'s T_world_base, figures, quality and date; no
  /// date: now, ISO 8601 UTC; its kind and stale state are the keeper's): headset input may now
  /// move the real robot.
  void acceptRegistration(const RobotPlacement& registration);
  /// The operator's manual placement (teleoperation mode); unlocks headset input too.
  void placeManually(const Eigen::Isometry3d& T_world_base);
  /// A registration restored from a cell file (`registration`'s T_world_base, figures, quality
  /// and date as they were): places the hologram, unlocks nothing until it is accepted again
  /// (Placement::Unverified).
  void restoreRegistration(const RobotPlacement& registration);
  /// The headset's world frame was reset (`why`): a smooth stop, and a placement in that frame
  /// (accepted, restored or manual) becomes Stale until a new accept or placement.
  void worldReset(const std::string& why);
  /// A drift check of the accepted registration (core/headset's drift watch): recorded as
  /// lastDrift() with a DriftChecked event (`summary`); when it drifted, a smooth stop
  /// (StopReason::Drift) and the placement becomes Stale (`summary` says by how much). Ignored
  /// unless the placement is Registered.
  void noteDrift(const DriftFigure& figure, const std::string& summary);
  /// Moves the hologram without unlocking anything (e.g. the GUI's display before a decision);
  /// resets the placement to None (no figures, no date) when it changes T_world_base.
  void setT_world_base(const Eigen::Isometry3d& T);

  /// Back to no placement (T_world_base identity, kind None), as in a new session: another
  /// robot was switched in. A PlacementChanged event unless it had none.
  void reset();

  /// The whole placement as it stands: T_world_base, kind, the registration's figures, date and
  /// quality, the stale state and the last drift check.
  const RobotPlacement& current() const { return m_current; }
  const Eigen::Isometry3d& T_world_base() const { return m_current.T_world_base; }
  Placement kind() const { return m_current.kind; }
  const std::string& registrationQuality() const { return m_current.quality; }
  /// The registration's 95 % bound (current().figures in metres and radians), kept with an
  /// accepted or restored registration (zero for any other placement); the collision scene adds
  /// it only while the placement is Registered.
  PlacementBound bound() const { return m_current.bound(); }
  /// The last drift check since the placement was made; nullopt before one.
  const std::optional<DriftFigure>& lastDrift() const { return m_current.last_drift; }
  /// Why a Stale placement went stale: the reset's or the drift's message, and which it was.
  const std::string& staleReason() const { return m_current.stale_reason; }
  StaleCause staleCause() const { return m_current.stale_cause; }
  /// Counts the placement's changes (each one a PlacementChanged event): a driver that remembers
  /// it knows whether anything changed since, whoever changed it and whatever events it missed.
  std::uint64_t generation() const { return m_generation; }
  /// The robot has a valid place in the headset's world (not None, not Stale).
  bool placed() const;
  /// Why headset (world-frame) input may not move the robot now; empty when it may (a
  /// simulated robot, or no link, needs no placement: real_robot false).
  std::string worldInputRefusal() const;

 private:
  /// A new placement of `kind` (`made`'s T_world_base, figures, date and quality): the drift
  /// figure starts afresh.
  void place(const RobotPlacement& made, Placement kind);
  void announce();

  SessionEvents& m_events;
  std::function<bool()> m_real_robot;
  std::function<void(StopReason)> m_stop;
  RobotPlacement m_current;
  std::uint64_t m_generation = 0;
};

}  // namespace hg
