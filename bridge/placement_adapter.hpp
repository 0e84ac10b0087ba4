#pragma once
/// Where the robot is drawn and guided: the registration seed, the Session's T_world_base, an
/// accepted registration or the operator's manual placement (the Session decides what each
/// unlocks: core/session "registration first"), and the display scale for teleoperation.
///
/// Threading: GUI thread only.

#include <Eigen/Geometry>
#include <QObject>
#include <cstdint>
#include <string>

#include "core/cell/cell_file.hpp"
#include "core/session/session_types.hpp"

namespace hg {

struct SessionSlot;

/// The registration seed (the paper's cube the user places on the robot base, as cell files
/// keep it) as a pose: its base origin in the world frame, turned by its yaw about world z.
Eigen::Isometry3d T_world_seed(const CellSeed& seed);

class PlacementAdapter : public QObject {
  Q_OBJECT

 public:
  /// `slot` holds the Session and outlives this adapter.
  explicit PlacementAdapter(SessionSlot& slot, QObject* parent = nullptr);

  /// T_world_base: base coordinates → world (identity without a session).
  const Eigen::Isometry3d& T_world_base() const;
  /// Moves the hologram without unlocking anything (PlacementKeeper::setT_world_base).
  void setT_world_base(const Eigen::Isometry3d& T_world_base);
  /// An accepted registration (unlocks headset input to a real robot) with its figures, date
  /// (empty: now) and quality, as the Session keeps it (PlacementKeeper::acceptRegistration).
  void acceptRegistration(const RobotPlacement& registration);
  /// A registration restored from a cell file, with its figures, date and quality: it places
  /// the robot but unlocks nothing until accepted again (PlacementKeeper::restoreRegistration).
  void restoreRegistration(const RobotPlacement& registration);
  /// The Session's placement with the registration's figures, date and quality (none without a
  /// session).
  const RobotPlacement& current() const;
  /// The operator's manual placement (teleoperation mode; unlocks headset input too).
  void placeManually(const Eigen::Isometry3d& T_world_base);
  /// How T_world_base came about, as the Session keeps it.
  Placement placement() const;
  double displayScale() const { return m_display_scale; }
  void setDisplayScale(double scale);
  /// T_world_base with the display scale: base coordinates → world.
  Eigen::Affine3d T_world_display() const;
  const CellSeed& seed() const { return m_seed; }
  void setSeed(const CellSeed& seed);
  /// The Session's PlacementChanged event (SessionController::poll()): announces a change made
  /// elsewhere since the last one announced (a headset's accepted registration); a change made
  /// through this adapter was announced when it was made. True when it announced.
  bool sessionPlacementChanged();

 signals:
  void placementChanged();
  void seedChanged();

 private:
  SessionSlot& m_slot;
  /// PlacementKeeper::generation() as last announced (by this adapter's own changes or
  /// sessionPlacementChanged()).
  std::uint64_t m_announced_generation = 0;
  double m_display_scale = 1.0;
  CellSeed m_seed;
};

}  // namespace hg
