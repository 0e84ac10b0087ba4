#pragma once
/// What the panels ask of the guidance engine: joint targets (the robot panel's sliders, Home),
/// the guidance gain, zone factor and hand filter, and control taken for a trajectory replay.
/// The rules (limits, who controls) stay the Session's; this only asks and announces.
///
/// Threading: GUI thread only.

#include <QObject>
#include <QString>
#include <string>

#include "core/common/result.hpp"
#include "core/guidance/hand_filter.hpp"
#include "core/motion/joint_vector.hpp"

namespace hg {

class RobotLink;
struct SessionSlot;

class GuidanceAdapter : public QObject {
  Q_OBJECT

 public:
  /// `slot` holds the Session and outlives this adapter.
  explicit GuidanceAdapter(SessionSlot& slot, QObject* parent = nullptr);

  /// The guidance engine's commanded joint targets (empty without a session).
  JointVector commandedJoints() const;
  /// Sets joint targets; false when outside the limits or while an input or a replay has
  /// control (logged once until a command goes through).
  bool commandJoints(const JointVector& q);
  /// The model's home pose (the SRDF's group state "home"; without one, zeros clamped into the
  /// limits: core/kinematics/home_pose.hpp).
  JointVector homeJoints() const;
  /// Commands the home pose; false as commandJoints().
  bool home();
  void setGain(double gain);
  void setZoneFactor(double factor);
  void setFilterSettings(const HandFilterSettings& filter);
  /// The link a trajectory replay streams through, with control taken for the replay
  /// (SessionControl::beginReplay); refused without a model or a link, or while another input
  /// controls.
  Result<RobotLink*> beginReplay();
  /// After a replay: control is given back and the guidance targets take the robot's setpoint.
  void endReplay();

 signals:
  /// The joint targets changed through this adapter.
  void targetsChanged();
  /// The gain, the zone factor or the hand filter changed.
  void settingsChanged();
  /// A line for the session log (SessionController::Level).
  void message(int level, const QString& text);

 private:
  SessionSlot& m_slot;
  std::string m_last_refusal;  ///< the last refused joint command logged, said once
};

}  // namespace hg
