#include "widgets/panels/connections_panel.hpp"

#include <QApplication>
#include <QClipboard>
#include <QComboBox>
#include <QElapsedTimer>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QTreeWidget>
#include <QVBoxLayout>

#include "bridge/headset_server_adapter.hpp"
#include "bridge/number_format.hpp"
#include "bridge/session_controller.hpp"
#include "core/headset/headset_messages.hpp"
#include "widgets/panels/controller_files_dialog.hpp"
#include "widgets/panels/latency_meter.hpp"
#include "widgets/panels/qr_code_view.hpp"
#include "widgets/panels/rsi_doctor_box.hpp"

namespace hg {
namespace {

QString stateText(LinkState state) {
  switch (state) {
    case LinkState::Disconnected:
      return ConnectionsPanel::tr("disconnected");
    case LinkState::Waiting:
      return ConnectionsPanel::tr("waiting for the robot");
    case LinkState::Connected:
      return ConnectionsPanel::tr("connected");
    case LinkState::Lost:
      return ConnectionsPanel::tr("connection lost");
    case LinkState::Fault:
      return ConnectionsPanel::tr("fault");
  }
  return {};
}

}  // namespace

ConnectionsPanel::ConnectionsPanel(SessionController& controller, HeadsetServerAdapter& headset,
                                   QWidget* parent)
    : QWidget(parent), m_controller(controller), m_headset(headset) {
  auto* layout = new QVBoxLayout(this);
  auto* robot_box = new QGroupBox(tr("Robot"), this);
  auto* robot = new QVBoxLayout(robot_box);
  m_link = new QLabel(robot_box);
  m_link->setWordWrap(true);
  m_statistics = new QLabel(robot_box);
  m_statistics->setWordWrap(true);
  // One above the other: side by side they need more than a 1366 × 768 screen's dock.
  auto* buttons = new QVBoxLayout;
  m_connect_sim = new QPushButton(tr("Connect Simulated Robot"), robot_box);
  m_disconnect = new QPushButton(tr("Disconnect"), robot_box);
  buttons->addWidget(m_connect_sim);
  buttons->addWidget(m_disconnect);
  m_meter = new LatencyMeter(robot_box);
  m_meter_label = new QLabel(robot_box);
  m_meter_label->setWordWrap(true);
  robot->addWidget(m_link);
  robot->addWidget(m_statistics);
  robot->addWidget(m_meter);
  robot->addWidget(m_meter_label);
  robot->addLayout(buttons);
  auto* rsi = new QFormLayout;
  rsi->setRowWrapPolicy(QFormLayout::WrapLongRows);  // a narrow dock puts fields below labels
  m_rsi_host = new QLineEdit("0.0.0.0", robot_box);
  m_rsi_host->setToolTip(tr("The address of this machine's interface the controller sends to"));
  m_rsi_port = new QSpinBox(robot_box);
  m_rsi_port->setRange(1, 65535);
  m_rsi_port->setValue(49152);
  m_rsi_cycle = new QComboBox(robot_box);
  m_rsi_cycle->addItem(tr("4 ms (KR C4)"), 0.004);
  m_rsi_cycle->addItem(tr("12 ms (KR C2)"), 0.012);
  m_rsi_cycle->setToolTip(
      tr("The controller's RSI cycle; an answer later than that is a late "
         "packet"));
  m_rsi_late_limit = new QSpinBox(robot_box);
  m_rsi_late_limit->setRange(1, 100000);
  m_rsi_late_limit->setValue(100);
  m_rsi_late_limit->setToolTip(
      tr("The late answers the controller tolerates before it stops "
         "RSI (its configuration's limit)"));
  connect(m_rsi_late_limit, &QSpinBox::valueChanged, this,
          [this](int limit) { m_meter->setLateLimit(limit); });
  m_serve_rsi = new QPushButton(tr("Serve KUKA RSI"), robot_box);
  rsi->addRow(tr("RSI address:"), m_rsi_host);
  rsi->addRow(tr("RSI port:"), m_rsi_port);
  rsi->addRow(tr("RSI cycle:"), m_rsi_cycle);
  rsi->addRow(tr("Late packets tolerated:"), m_rsi_late_limit);
  rsi->addRow(m_serve_rsi);
  m_controller_files = new QPushButton(tr("Controller Files…"), robot_box);
  m_controller_files->setToolTip(
      tr("Write the KUKA controller's RSI files for these settings: the ETHERNET configuration, "
         "the RSI context, the KRL program and INSTALL.txt"));
  rsi->addRow(m_controller_files);
  m_doctor = new RsiDoctorBox(controller, *m_rsi_host, *m_rsi_port, robot_box);
  rsi->addRow(m_doctor);
  robot->addLayout(rsi);
  connect(m_controller_files, &QPushButton::clicked, this, [this] {
    if (m_files_dialog) m_files_dialog->close();
    const ControllerFilesDefaults defaults{m_rsi_host->text(), m_rsi_port->value(),
                                           m_rsi_cycle->currentData().toDouble() > 0.008 ? 12 : 4};
    m_files_dialog = new ControllerFilesDialog(m_controller, defaults, this);
    m_files_dialog->setAttribute(Qt::WA_DeleteOnClose);
    m_files_dialog->show();
  });
  connect(m_doctor, &RsiDoctorBox::runningChanged, this, &ConnectionsPanel::showLink);
  connect(m_serve_rsi, &QPushButton::clicked, this, [this] {
    std::string error;
    m_controller.robot().setRsiCycle(m_rsi_cycle->currentData().toDouble());
    m_controller.robot().connectRsi(m_rsi_host->text().toStdString(), m_rsi_port->value(), error);
  });
  layout->addWidget(robot_box);
  auto* headset_box = new QGroupBox(tr("Headset"), this);
  auto* form = new QFormLayout(headset_box);
  form->setRowWrapPolicy(QFormLayout::WrapLongRows);
  m_address = new QLineEdit("127.0.0.1", headset_box);
  m_address->setToolTip(
      tr("The address the headset server binds: 127.0.0.1 for this machine only; a LAN address "
         "(or 0.0.0.0) serves headsets on the network over TLS"));
  m_port = new QSpinBox(headset_box);
  m_port->setRange(1, 65535);
  m_port->setValue(8765);
  m_token = new QLineEdit(headset_box);
  m_token->setReadOnly(true);
  m_token->setToolTip(tr("The pairing token a headset presents; kept in %1")
                          .arg(QString::fromStdString(m_headset.tokenFile().string())));
  m_copy_token = new QPushButton(tr("Copy"), headset_box);
  m_copy_token->setToolTip(tr("Copy the pairing token to the clipboard"));
  m_new_token = new QPushButton(tr("New Token"), headset_box);
  m_new_token->setToolTip(tr("Replace the pairing token; paired headsets must pair again"));
  // The token above its buttons, so the row fits a narrow dock.
  auto* token_row = new QGridLayout;
  token_row->addWidget(m_token, 0, 0, 1, 2);
  token_row->addWidget(m_copy_token, 1, 0);
  token_row->addWidget(m_new_token, 1, 1);
  m_serve = new QPushButton(tr("Start Server"), headset_box);
  // The URL and the pairing link have no spaces to wrap at: they take the dock's width and are
  // read (and copied) whole from their tooltips, the selection or Copy Link.
  m_url = new QLabel(headset_box);
  m_url->setTextInteractionFlags(Qt::TextSelectableByMouse);
  m_url->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  m_fingerprint = new QLabel(headset_box);
  m_fingerprint->setWordWrap(true);
  m_fingerprint->setTextInteractionFlags(Qt::TextSelectableByMouse);
  m_protocol = new QLabel(tr("version %1").arg(headset::kProtocolVersion), headset_box);
  m_pairing = new QLabel(headset_box);
  m_pairing->setWordWrap(true);
  m_pairing->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  m_pairing->setTextInteractionFlags(Qt::TextSelectableByMouse);
  m_copy_link = new QPushButton(tr("Copy Link"), headset_box);
  m_copy_link->setToolTip(tr("Copy the pairing link (the page with the token) to the clipboard"));
  m_qr = new QrCodeView(headset_box);
  m_qr->setToolTip(tr("Scan with the headset to open the web client already paired"));
  auto* pairing_row = new QHBoxLayout;
  pairing_row->addWidget(m_pairing, 1);
  pairing_row->addWidget(m_copy_link);
  m_controller_label = new QLabel(headset_box);
  m_devices = new QTreeWidget(headset_box);
  m_devices->setHeaderLabels({tr("Address"), tr("Device"), tr("Role")});
  m_devices->setRootIsDecorated(false);
  m_devices->setMinimumHeight(70);
  form->addRow(tr("Bind address:"), m_address);
  form->addRow(tr("Port:"), m_port);
  form->addRow(tr("Token:"), token_row);
  form->addRow(m_serve);
  form->addRow(tr("URL:"), m_url);
  form->addRow(tr("Pairing link:"), pairing_row);
  form->addRow(m_qr);
  form->addRow(tr("TLS fingerprint:"), m_fingerprint);
  form->addRow(tr("Protocol:"), m_protocol);
  form->addRow(tr("Controller:"), m_controller_label);
  form->addRow(m_devices);
  layout->addWidget(headset_box);
  layout->addStretch(1);

  connect(m_connect_sim, &QPushButton::clicked, this, [this] {
    std::string error;
    m_controller.robot().connectSimulated(error);
  });
  connect(m_disconnect, &QPushButton::clicked, this,
          [this] { m_controller.robot().disconnectRobot(); });
  connect(&controller.robot(), &RobotLinkAdapter::linkChanged, this, &ConnectionsPanel::showLink);
  connect(&controller, &SessionController::modelChanged, this, &ConnectionsPanel::showLink);
  connect(&controller, &SessionController::stateUpdated, this, &ConnectionsPanel::showStatistics);

  connect(m_serve, &QPushButton::clicked, this, [this] {
    if (m_headset.listening()) {
      m_headset.stop();
      return;
    }
    std::string error;
    m_headset.start(m_address->text().trimmed(), static_cast<quint16>(m_port->value()), error);
    showServer();  // a failed start changes nothing but is logged
  });
  connect(m_copy_token, &QPushButton::clicked, this,
          [this] { QApplication::clipboard()->setText(m_headset.token()); });
  connect(m_copy_link, &QPushButton::clicked, this,
          [this] { QApplication::clipboard()->setText(m_headset.pairingUrl()); });
  connect(m_new_token, &QPushButton::clicked, this, [this] {
    std::string error;
    if (!m_headset.regenerateToken(error))
      m_controller.log(
          SessionController::Error,
          tr("Cannot make a new pairing token: %1").arg(QString::fromStdString(error)));
    showServer();
  });
  connect(&headset, &HeadsetServerAdapter::serverChanged, this, &ConnectionsPanel::showServer);
  connect(&headset, &HeadsetServerAdapter::connectionsChanged, this,
          &ConnectionsPanel::showDevices);
  // The controller can be the mouse too: follow the session.
  connect(&controller, &SessionController::sessionEvents, this,
          [this] { m_controller_label->setText(controllerText()); });
  connect(&controller, &SessionController::modelChanged, this, &ConnectionsPanel::showServer);
  showLink();
  showServer();
}

QString ConnectionsPanel::robotSpec() const { return m_controller.robot().specText(); }

void ConnectionsPanel::showLink() {
  const bool has_link = m_controller.session() && m_controller.session()->link().hasLink();
  m_link->setText(linkText());
  m_connect_sim->setEnabled(m_controller.hasSession());
  m_disconnect->setEnabled(has_link);
  // While the doctor listens on the RSI port, the server could not bind it.
  if (m_serve_rsi) m_serve_rsi->setEnabled(m_controller.hasSession() && !m_doctor->running());
  if (m_controller_files) m_controller_files->setEnabled(m_controller.hasSession());
  const bool rsi = has_link && m_controller.robot().spec().kind == LinkSpec::Kind::Rsi;
  m_meter->setVisible(rsi);
  m_meter_label->setVisible(rsi);
  m_meter->reset();
  showStatistics();
}

QString ConnectionsPanel::linkText() const {
  const LinkStatus status = m_controller.robot().status();
  QString state = stateText(status.state);
  if (status.state == LinkState::Connected && status.moving) state = tr("%1, moving").arg(state);
  if (!status.message.empty() &&
      (status.state == LinkState::Fault || status.state == LinkState::Lost))
    state = tr("%1: %2").arg(state, QString::fromStdString(status.message));
  return tr("<b>%1</b> — %2").arg(m_controller.robot().name(), state);
}

void ConnectionsPanel::showStatistics() {
  if (!isVisible()) return;
  if (!m_controller.session() || !m_controller.session()->link().hasLink()) {
    m_statistics->setText(tr("No robot link."));
    return;
  }
  const LinkStatistics s = m_controller.robot().statistics();
  const LinkStatus status = m_controller.robot().status();
  m_link->setText(linkText());
  if (m_meter->isVisibleTo(this)) {
    static const QElapsedTimer clock = [] {
      QElapsedTimer t;
      t.start();
      return t;
    }();
    m_meter->setStatistics(s, m_controller.robot().rsiCycle() * 1e6, clock.elapsed() / 1000.0);
    m_meter_label->setText(m_meter->summary());
  }
  m_statistics->setText(tr("%1 cycles, %2 rejected targets, %3 losses, %4\n"
                           "latency p50 %5 µs, p99 %6 µs")
                            .arg(s.cycles)
                            .arg(s.rejected_targets)
                            .arg(s.link_losses)
                            .arg(status.moving ? tr("moving") : tr("at rest"))
                            .arg(localNumber(s.latency_p50_us, 0))
                            .arg(localNumber(s.latency_p99_us, 0)));
}

void ConnectionsPanel::showServer() {
  const bool serving = m_headset.listening();
  m_serve->setText(serving ? tr("Stop Server") : tr("Start Server"));
  m_serve->setEnabled(m_controller.hasSession());
  m_address->setEnabled(!serving);
  m_port->setEnabled(!serving);
  m_new_token->setEnabled(!serving);
  std::string error;
  const QString token = m_headset.token(&error);
  m_token->setText(token);
  m_copy_token->setEnabled(!token.isEmpty());
  if (token.isEmpty()) m_token->setPlaceholderText(QString::fromStdString(error));
  m_url->setText(serving ? m_headset.url() : tr("not serving"));
  m_url->setToolTip(serving ? m_headset.url() : QString());
  const QString pairing = serving && !token.isEmpty() ? m_headset.pairingUrl() : QString();
  m_pairing->setText(pairing);
  m_copy_link->setEnabled(!pairing.isEmpty());
  std::string qr_error;
  if (!m_qr->setText(pairing, &qr_error))
    m_controller.log(
        SessionController::Error,
        tr("Cannot draw the pairing QR code: %1").arg(QString::fromStdString(qr_error)));
  m_qr->setVisible(!pairing.isEmpty());
  m_fingerprint->setText(serving && m_headset.tls() ? m_headset.fingerprint()
                         : serving                  ? tr("none (loopback, no TLS)")
                                                    : QString());
  showDevices();
}

void ConnectionsPanel::showDevices() {
  const std::vector<headset::ConnectionInfo> connections = m_headset.connections();
  m_devices->clear();
  for (const headset::ConnectionInfo& c : connections) {
    const QString role = !c.paired                          ? tr("pairing")
                         : c.controller                     ? tr("controls")
                         : c.role == headset::Role::Control ? tr("control")
                                                            : tr("observes");
    auto* item = new QTreeWidgetItem(
        m_devices, {QString::fromStdString(c.address), QString::fromStdString(c.device), role});
    item->setData(0, Qt::UserRole, QVariant::fromValue<qulonglong>(c.id));
  }
  m_controller_label->setText(controllerText());
}

ControllerFilesDialog* ConnectionsPanel::controllerFilesDialog() const { return m_files_dialog; }

QString ConnectionsPanel::headsetUrlText() const { return m_url->text(); }

QString ConnectionsPanel::pairingUrlText() const { return m_pairing->text(); }

QString ConnectionsPanel::fingerprintText() const { return m_fingerprint->text(); }

QString ConnectionsPanel::controllerText() const {
  const Session* session = m_controller.session();
  const std::optional<InputId> who = session ? session->control().controller() : std::nullopt;
  if (!who) return tr("none");
  if (who->kind == InputKind::Headset)
    if (const auto c = m_headset.controllerConnection())
      return tr("headset %1 (%2, %3)")
          .arg(c->id)
          .arg(QString::fromStdString(c->device), QString::fromStdString(c->address));
  if (who->kind == InputKind::Mouse) return tr("the mouse");
  return QString::fromStdString(who->name());
}

}  // namespace hg
