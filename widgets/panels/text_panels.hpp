#pragma once
/// Two small panels: Log (the session's messages) and Trajectories (record the robot's motion,
/// list what was recorded or opened, save and open trajectory files).

#include <QWidget>
#include <memory>
#include <vector>

#include "core/trajectory/trajectory.hpp"

class QListWidget;
class QPlainTextEdit;
class QPushButton;

namespace hg {

class SessionController;

class LogPanel : public QWidget {
  Q_OBJECT

 public:
  explicit LogPanel(SessionController& controller, QWidget* parent = nullptr);
  /// The whole log as shown.
  QString text() const;

 private:
  QPlainTextEdit* m_text = nullptr;
};

class TrajectoriesPanel : public QWidget {
  Q_OBJECT

 public:
  explicit TrajectoriesPanel(SessionController& controller, QWidget* parent = nullptr);
  ~TrajectoriesPanel() override;

  /// Starts recording the robot's state (commanded and measured joints, every 50 ms) through
  /// the Session's recorder tap.
  bool startRecording();
  /// Ends the recording and adds it to the list.
  void stopRecording();
  bool recording() const;
  const std::vector<Trajectory>& trajectories() const { return m_trajectories; }
  /// Opens a trajectory file (JSON or a recorder journal) into the list.
  bool openFile(const QString& file);
  /// Saves the selected trajectory as JSON.
  bool saveSelected(const QString& file);

 private:
  void add(Trajectory trajectory);
  void updateButtons();

  SessionController& m_controller;
  std::vector<Trajectory> m_trajectories;
  QListWidget* m_list = nullptr;
  QPushButton* m_record = nullptr;
  QPushButton* m_save = nullptr;
};

}  // namespace hg
