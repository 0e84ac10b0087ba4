#pragma once
/// The Log panel: the session's messages (the Trajectories panel is trajectory_panel.hpp).

#include <QWidget>

class QPlainTextEdit;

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

}  // namespace hg
