#pragma once
/// The Connections panel: the robot link — simulated, or KUKA RSI with address, port and cycle —
/// with its state (connected, moving, fault), statistics and a live meter of the RSI answer
/// latency and late packets against the controller's cycle; and the headset server: bind
/// address, port, the pairing token (copy, regenerate), start and stop, its URL, the pairing
/// link with the token as a QR code (copy), the TLS fingerprint on a LAN address, the protocol
/// version, the connected devices and the controlling one. For the controller side: its files
/// (ControllerFilesDialog) and a connection test (RsiDoctorBox).

#include <QPointer>
#include <QWidget>

class QComboBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;
class QTreeWidget;

namespace hg {

class HeadsetServerAdapter;
class LatencyMeter;
class ControllerFilesDialog;
class QrCodeView;
class RsiDoctorBox;
class SessionController;

class ConnectionsPanel : public QWidget {
  Q_OBJECT

 public:
  ConnectionsPanel(SessionController& controller, HeadsetServerAdapter& headset,
                   QWidget* parent = nullptr);

  /// The last connection as a --robot value: "sim", "rsi:HOST:PORT" or "none".
  QString robotSpec() const;

  // The headset server's controls, for tests and settings.
  QLineEdit* headsetAddressEdit() const { return m_address; }
  QSpinBox* headsetPortBox() const { return m_port; }
  QLineEdit* tokenEdit() const { return m_token; }
  QPushButton* serveButton() const { return m_serve; }
  QPushButton* copyTokenButton() const { return m_copy_token; }
  QPushButton* newTokenButton() const { return m_new_token; }
  /// The device list: one row per connection (address, device, role).
  QTreeWidget* deviceList() const { return m_devices; }
  /// "ws://…" while serving, else what the server is doing.
  QString headsetUrlText() const;
  /// The page URL with the token, as the QR code holds it; empty when not serving.
  QString pairingUrlText() const;
  QrCodeView* pairingCode() const { return m_qr; }
  QPushButton* copyLinkButton() const { return m_copy_link; }
  // The robot link's controls.
  QLineEdit* rsiHostEdit() const { return m_rsi_host; }
  QSpinBox* rsiPortBox() const { return m_rsi_port; }
  QComboBox* rsiCycleBox() const { return m_rsi_cycle; }
  QPushButton* serveRsiButton() const { return m_serve_rsi; }
  LatencyMeter* latencyMeter() const { return m_meter; }
  /// "Controller Files…": opens the dialog (non-modal) with the RSI fields' values.
  QPushButton* controllerFilesButton() const { return m_controller_files; }
  /// The dialog the button opened last; null before (or after it was closed).
  ControllerFilesDialog* controllerFilesDialog() const;
  /// "Test Connection": the RSI doctor on the RSI address and port.
  RsiDoctorBox* doctorBox() const { return m_doctor; }
  /// "<b>Simulated robot</b> — connected, moving" as shown.
  QString linkText() const;
  QString controllerText() const;
  QString fingerprintText() const;

 private:
  void showLink();
  void showStatistics();
  void showServer();
  void showDevices();

  SessionController& m_controller;
  HeadsetServerAdapter& m_headset;
  QLabel* m_link = nullptr;
  QLabel* m_statistics = nullptr;
  QPushButton* m_connect_sim = nullptr;
  QPushButton* m_disconnect = nullptr;
  QLineEdit* m_rsi_host = nullptr;
  QSpinBox* m_rsi_port = nullptr;
  QComboBox* m_rsi_cycle = nullptr;
  QSpinBox* m_rsi_late_limit = nullptr;
  QPushButton* m_serve_rsi = nullptr;
  QPushButton* m_controller_files = nullptr;
  QPointer<ControllerFilesDialog> m_files_dialog;
  RsiDoctorBox* m_doctor = nullptr;
  LatencyMeter* m_meter = nullptr;
  QLabel* m_meter_label = nullptr;
  QrCodeView* m_qr = nullptr;
  QLabel* m_pairing = nullptr;
  QPushButton* m_copy_link = nullptr;

  QLineEdit* m_address = nullptr;
  QSpinBox* m_port = nullptr;
  QLineEdit* m_token = nullptr;
  QPushButton* m_copy_token = nullptr;
  QPushButton* m_new_token = nullptr;
  QPushButton* m_serve = nullptr;
  QLabel* m_url = nullptr;
  QLabel* m_fingerprint = nullptr;
  QLabel* m_protocol = nullptr;
  QLabel* m_controller_label = nullptr;
  QTreeWidget* m_devices = nullptr;
};

}  // namespace hg
