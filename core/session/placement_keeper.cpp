#include "core/session/placement_keeper.hpp"

#include "core/session/session_events.hpp"
#include "core/trajectory/trajectory.hpp"

namespace hg {

PlacementKeeper::PlacementKeeper(SessionEvents& events, std::function<bool()> real_robot,
                                 std::function<void(StopReason)> stop)
    : m_events(events), m_real_robot(std::move(real_robot)), m_stop(std::move(stop)) {}

void PlacementKeeper::acceptRegistration(const RobotPlacement& registration) {
  RobotPlacement accepted = registration;
  if (accepted.date_utc.empty()) accepted.date_utc = utcTimestamp();
  place(accepted, Placement::Registered);
}

void PlacementKeeper::placeManually(const Eigen::Isometry3d& T_world_base) {
  RobotPlacement manual;
  manual.T_world_base = T_world_base;
  place(manual, Placement::Manual);
}

void PlacementKeeper::restoreRegistration(const RobotPlacement& registration) {
  place(registration, Placement::Unverified);
}

void PlacementKeeper::place(const RobotPlacement& made, Placement kind) {
  m_current.T_world_base = made.T_world_base;
  m_current.kind = kind;
  m_current.figures = made.figures;
  m_current.date_utc = made.date_utc;
  m_current.quality = made.quality;
  m_current.last_drift.reset();
  announce();
}

void PlacementKeeper::worldReset(const std::string& why) {
  m_stop(StopReason::WorldReset);
  if (m_current.kind == Placement::None || m_current.kind == Placement::Stale) return;
  m_current.kind = Placement::Stale;
  m_current.stale_reason = why;
  m_current.stale_cause = StaleCause::WorldReset;
  announce();
}

void PlacementKeeper::noteDrift(const DriftFigure& figure, const std::string& summary) {
  if (m_current.kind != Placement::Registered) return;
  m_current.last_drift = figure;
  m_events.post(SessionEvent::Kind::DriftChecked, StopReason::Drift, summary);
  if (!figure.drifted) return;
  m_stop(StopReason::Drift);
  m_current.kind = Placement::Stale;
  m_current.stale_reason = summary;
  m_current.stale_cause = StaleCause::Drift;
  announce();
}

void PlacementKeeper::setT_world_base(const Eigen::Isometry3d& T) {
  if (T.isApprox(m_current.T_world_base, 1e-12)) return;
  m_current.kind = Placement::None;
  m_current.figures = {};
  m_current.date_utc.clear();
  m_current.quality.clear();
  m_current.last_drift.reset();
  m_current.T_world_base = T;
  announce();
}

void PlacementKeeper::reset() {
  const bool had_none = m_current.kind == Placement::None &&
                        m_current.T_world_base.isApprox(Eigen::Isometry3d::Identity(), 1e-12);
  m_current = RobotPlacement{};
  if (!had_none) announce();
}

void PlacementKeeper::announce() {
  ++m_generation;
  m_events.post(SessionEvent::Kind::PlacementChanged, StopReason::StopCommand,
                placementName(m_current.kind));
}

bool PlacementKeeper::placed() const {
  return m_current.kind != Placement::None && m_current.kind != Placement::Stale;
}

std::string PlacementKeeper::worldInputRefusal() const {
  if (!m_real_robot()) return {};
  switch (m_current.kind) {
    case Placement::Registered:
    case Placement::Manual:
      return {};
    case Placement::Stale:
      if (m_current.stale_cause == StaleCause::Drift)
        return "the registration is stale (" + m_current.stale_reason +
               "): accept a new registration, or place the robot by hand, before headset input "
               "moves the real robot";
      return "the headset's world frame was reset (" + m_current.stale_reason +
             "): register and accept again, or place the robot by hand, before headset input "
             "moves the real robot";
    case Placement::Unverified:
      return "the registration restored from the cell file is unverified (the headset's world "
             "frame is new every session): register and accept again, or place the robot by "
             "hand, before headset input moves the real robot";
    case Placement::None:
      break;
  }
  return "the robot is not referenced yet: accept a registration, or place the robot by hand "
         "(--world-base or manual placement), before headset input moves the real robot";
}

}  // namespace hg
