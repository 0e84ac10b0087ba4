#pragma once
/// The Connections panel: the robot link (kind, state, statistics) with connect and disconnect,
/// and what exists of the headset server.

#include <QWidget>

class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;

namespace hg {

class SessionController;

class ConnectionsPanel : public QWidget {
  Q_OBJECT

 public:
  explicit ConnectionsPanel(SessionController& controller, QWidget* parent = nullptr);

  /// The last connection as a --robot value: "sim", "rsi:HOST:PORT" or "none".
  QString robotSpec() const;

 private:
  void showLink();
  void showStatistics();

  SessionController& m_controller;
  QLabel* m_link = nullptr;
  QLabel* m_statistics = nullptr;
  QPushButton* m_connect_sim = nullptr;
  QPushButton* m_disconnect = nullptr;
  QLineEdit* m_rsi_host = nullptr;
  QSpinBox* m_rsi_port = nullptr;
  QString m_spec = "none";
};

}  // namespace hg
