#pragma once
/// Replays a trajectory on the session's robot link through the core's TrajectoryReplay
/// (core/trajectory/replay.hpp): a slow approach to the first waypoint, the operator's
/// confirmation, then play, pause, single steps, scrubbing and the speed override. Stop All
/// Motion (SessionController::stopped) ends the replay.
///
/// Threading: GUI thread only. A 10 ms timer ticks the replay with the session's clock; tests
/// with the stepped simulator call tick() themselves after stepping.

#include <QObject>
#include <QString>
#include <QTimer>
#include <memory>

#include "core/trajectory/replay.hpp"

namespace hg {

class SessionController;

class ReplayController : public QObject {
  Q_OBJECT

 public:
  explicit ReplayController(SessionController& controller, QObject* parent = nullptr);
  ~ReplayController() override;

  /// Starts the approach to the first waypoint of `trajectory`; false with the reason in
  /// message() (no robot, a fault at start).
  bool start(const Trajectory& trajectory, double speed_override);
  bool confirmStart();
  bool pause();
  bool resume();
  bool step(int direction);
  bool scrub(double t_s);
  bool setSpeedOverride(double fraction);
  /// Ends the replay (the robot stops).
  void stop();
  /// Advances the replay to the session's clock.
  void tick();

  bool active() const;
  ReplayState state() const;
  /// Trajectory time of the setpoint, s (0 when idle).
  double time() const;
  /// Why the replay faulted or could not start.
  QString message() const { return m_message; }
  /// "Moving to the first waypoint", "Playing", ... (translated).
  QString stateText() const;

 signals:
  void stateChanged(hg::ReplayState state);
  void timeChanged(double t_s);

 private:
  void finish();
  /// Takes the replay's state after a control call; returns `accepted`.
  bool sync(bool accepted);

  SessionController& m_controller;
  std::unique_ptr<TrajectoryReplay> m_replay;
  ReplayState m_state = ReplayState::Idle;
  QString m_message;
  QTimer m_timer;
};

}  // namespace hg
