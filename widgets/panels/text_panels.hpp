#pragma once
/// The two plain panels: Log (the session's messages) and Trajectories (what exists of
/// recording and replay).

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

class TrajectoriesPanel : public QWidget {
  Q_OBJECT

 public:
  explicit TrajectoriesPanel(QWidget* parent = nullptr);
};

}  // namespace hg
