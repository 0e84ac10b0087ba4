#include "widgets/panels/connections_panel.hpp"

#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

#include "widgets/session_controller.hpp"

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

ConnectionsPanel::ConnectionsPanel(SessionController& controller, QWidget* parent)
    : QWidget(parent), m_controller(controller) {
  auto* layout = new QVBoxLayout(this);
  auto* robot_box = new QGroupBox(tr("Robot"), this);
  auto* robot = new QVBoxLayout(robot_box);
  m_link = new QLabel(robot_box);
  m_statistics = new QLabel(robot_box);
  m_statistics->setWordWrap(true);
  auto* buttons = new QHBoxLayout;
  m_connect_sim = new QPushButton(tr("Connect Simulated Robot"), robot_box);
  m_disconnect = new QPushButton(tr("Disconnect"), robot_box);
  buttons->addWidget(m_connect_sim);
  buttons->addWidget(m_disconnect);
  robot->addWidget(m_link);
  robot->addWidget(m_statistics);
  robot->addLayout(buttons);
#if HG_HAVE_RSI_LINK
  auto* rsi = new QFormLayout;
  m_rsi_host = new QLineEdit("0.0.0.0", robot_box);
  m_rsi_port = new QSpinBox(robot_box);
  m_rsi_port->setRange(1, 65535);
  m_rsi_port->setValue(49152);
  auto* serve = new QPushButton(tr("Serve KUKA RSI"), robot_box);
  rsi->addRow(tr("RSI address:"), m_rsi_host);
  rsi->addRow(tr("RSI port:"), m_rsi_port);
  rsi->addRow(serve);
  robot->addLayout(rsi);
  connect(serve, &QPushButton::clicked, this, [this] {
    std::string error;
    if (m_controller.connectRsi(m_rsi_host->text().toStdString(), m_rsi_port->value(), error))
      m_spec = QString("rsi:%1:%2").arg(m_rsi_host->text()).arg(m_rsi_port->value());
  });
#else
  auto* rsi = new QLabel(tr("KUKA RSI: not part of this build yet."), robot_box);
  rsi->setWordWrap(true);
  robot->addWidget(rsi);
#endif
  layout->addWidget(robot_box);
  auto* headset_box = new QGroupBox(tr("Headset"), this);
  auto* headset = new QVBoxLayout(headset_box);
  auto* headset_text = new QLabel(
      tr("The headset server is not part of this build yet; teleoperate with the mouse in the "
         "3D view."),
      headset_box);
  headset_text->setWordWrap(true);
  headset->addWidget(headset_text);
  layout->addWidget(headset_box);
  layout->addStretch(1);

  connect(m_connect_sim, &QPushButton::clicked, this, [this] {
    std::string error;
    if (m_controller.connectSimulated(error)) m_spec = "sim";
  });
  connect(m_disconnect, &QPushButton::clicked, this, [this] {
    m_controller.disconnectRobot();
    m_spec = "none";
  });
  connect(&controller, &SessionController::linkChanged, this, &ConnectionsPanel::showLink);
  connect(&controller, &SessionController::modelChanged, this, &ConnectionsPanel::showLink);
  connect(&controller, &SessionController::stateUpdated, this, &ConnectionsPanel::showStatistics);
  showLink();
}

QString ConnectionsPanel::robotSpec() const {
  return m_controller.isSimulated() ? QString("sim") : m_spec;
}

void ConnectionsPanel::showLink() {
  const bool has_link = m_controller.session() && m_controller.session()->hasLink();
  m_link->setText(tr("<b>%1</b> — %2")
                      .arg(m_controller.linkName(), stateText(m_controller.linkStatus().state)));
  m_connect_sim->setEnabled(m_controller.hasSession());
  m_disconnect->setEnabled(has_link);
  if (m_controller.isSimulated()) m_spec = "sim";
  showStatistics();
}

void ConnectionsPanel::showStatistics() {
  if (!isVisible()) return;
  if (!m_controller.session() || !m_controller.session()->hasLink()) {
    m_statistics->setText(tr("No robot link."));
    return;
  }
  const LinkStatistics s = m_controller.linkStatistics();
  const LinkStatus status = m_controller.linkStatus();
  m_statistics->setText(tr("%1 cycles, %2 rejected targets, %3 losses, %4\n"
                           "latency p50 %5 µs, p99 %6 µs")
                            .arg(s.cycles)
                            .arg(s.rejected_targets)
                            .arg(s.link_losses)
                            .arg(status.moving ? tr("moving") : tr("at rest"))
                            .arg(s.latency_p50_us, 0, 'f', 0)
                            .arg(s.latency_p99_us, 0, 'f', 0));
}

}  // namespace hg
