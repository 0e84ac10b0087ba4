#pragma once
/// The replay controls under the waypoint table: play, pause, single steps, stop, the speed
/// override, the approach-to-start confirmation, and the timeline scrubber. While nothing plays
/// the scrubber only moves the preview (scrubbed()); while paused it scrubs the robot.

#include <QWidget>

#include "core/trajectory/replay.hpp"

class QLabel;
class QPushButton;
class QSlider;
class QSpinBox;

namespace hg {

class ReplayController;
class TrajectoryDocument;

class TrajectoryReplayBar : public QWidget {
  Q_OBJECT

 public:
  TrajectoryReplayBar(ReplayController& replay, QWidget* parent = nullptr);
  /// The trajectory Play starts (null: none).
  void setDocument(TrajectoryDocument* document);
  /// Play: starts the approach (idle), resumes (paused). False with the reason logged.
  bool play();
  QPushButton* confirmButton() const { return m_confirm; }
  QSlider* scrubber() const { return m_scrubber; }
  QSpinBox* speedBox() const { return m_speed; }
  QString stateText() const;
  /// The scrubber's time, s from the first waypoint.
  double scrubTime() const;
  /// Moves the scrubber to t_s (s from the first waypoint); scrubs the robot when paused.
  void setScrubTime(double t_s);

  static constexpr int kScrubSteps = 1000;

 signals:
  /// The scrubber or the replay moved: t_s from the first waypoint.
  void timeChanged(double t_s);
  /// The user moved the scrubber (not the replay): t_s from the first waypoint.
  void scrubbed(double t_s);
  void message(const QString& text);

 private:
  void showState();
  double duration() const;

  ReplayController& m_replay;
  TrajectoryDocument* m_document = nullptr;
  QPushButton* m_play = nullptr;
  QPushButton* m_confirm = nullptr;
  QPushButton* m_pause = nullptr;
  QPushButton* m_back = nullptr;
  QPushButton* m_forward = nullptr;
  QPushButton* m_stop = nullptr;
  QSpinBox* m_speed = nullptr;
  QSlider* m_scrubber = nullptr;
  QLabel* m_state = nullptr;
  bool m_following = false;  ///< the scrubber is being moved by the replay
};

}  // namespace hg
