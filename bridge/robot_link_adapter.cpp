#include "bridge/robot_link_adapter.hpp"

#include "bridge/session_controller.hpp"
#include "bridge/session_slot.hpp"
#include "core/link/simulated_link.hpp"

namespace hg {
namespace {

QString stateName(LinkState state) {
  switch (state) {
    case LinkState::Disconnected:
      return RobotLinkAdapter::tr("disconnected");
    case LinkState::Waiting:
      return RobotLinkAdapter::tr("waiting for the robot");
    case LinkState::Connected:
      return RobotLinkAdapter::tr("connected");
    case LinkState::Lost:
      return RobotLinkAdapter::tr("connection lost");
    case LinkState::Fault:
      return RobotLinkAdapter::tr("fault");
  }
  return {};
}

}  // namespace

RobotLinkAdapter::RobotLinkAdapter(SessionSlot& slot, bool sim_real_time, QObject* parent)
    : QObject(parent), m_slot(slot), m_sim_real_time(sim_real_time) {}

bool RobotLinkAdapter::connectTo(const LinkSpec& spec, std::string& error) {
  Session* session = m_slot.session.get();
  const bool simulated = spec.kind == LinkSpec::Kind::Simulated;
  const QString what = simulated ? tr("Simulated robot") : tr("KUKA RSI");
  if (!session) {
    error = tr("No robot model is loaded.").toStdString();
    return false;
  }
  LinkFactoryOptions options;
  options.sim_start = session->guidance().joints();
  options.sim_real_time = m_sim_real_time;
  emit aboutToChangeLink();  // the runner's attach() detaches the old link first
  m_stepped = nullptr;
  LinkSpec with_cycle = spec;
  if (!simulated) with_cycle.cycle_s = m_rsi_cycle_s;
  const Result<RobotLink*> attached = m_slot.runner->attach(with_cycle, options);
  if (!attached) {
    error = attached.error().text();
    emit message(SessionController::Error, tr("%1: %2").arg(what, QString::fromStdString(error)));
    return false;
  }
  RobotLink* link = *attached;
  if (simulated && !options.sim_real_time) m_stepped = dynamic_cast<SimulatedLink*>(link);
  m_spec = spec;
  session->link().setTcpSpeedCap(m_tcp_cap_mps);
  if (simulated) {
    (void)session->commandJoints(options.sim_start);
    emit message(SessionController::Info, tr("Connected the simulated robot."));
  } else {
    emit message(
        SessionController::Info,
        tr("Serving KUKA RSI on %1:%2.").arg(QString::fromStdString(spec.host)).arg(spec.port));
  }
  m_status = session->link().get()->status();
  emit linkChanged();
  return true;
}

bool RobotLinkAdapter::connectSimulated(std::string& error) { return connectTo(LinkSpec{}, error); }

bool RobotLinkAdapter::connectRsi(const std::string& host, int port, std::string& error) {
  LinkSpec spec;
  spec.kind = LinkSpec::Kind::Rsi;
  spec.host = host;
  spec.port = port;
  return connectTo(spec, error);
}

void RobotLinkAdapter::disconnectRobot() {
  if (!connected()) return;
  emit aboutToChangeLink();
  m_stepped = nullptr;
  m_slot.runner->detach();
  m_status = LinkStatus{};
  emit message(SessionController::Info, tr("Disconnected the robot."));
  emit linkChanged();
}

bool RobotLinkAdapter::connected() const {
  return m_slot.session && m_slot.session->link().hasLink();
}

QString RobotLinkAdapter::name() const {
  if (!connected()) return tr("No robot");
  if (m_spec.kind == LinkSpec::Kind::Simulated) return tr("Simulated robot");
  return tr("KUKA RSI %1:%2").arg(QString::fromStdString(m_spec.host)).arg(m_spec.port);
}

QString RobotLinkAdapter::specText() const {
  if (!connected()) return "none";
  if (m_spec.kind == LinkSpec::Kind::Simulated) return "sim";
  return QString("rsi:%1:%2").arg(QString::fromStdString(m_spec.host)).arg(m_spec.port);
}

LinkStatistics RobotLinkAdapter::statistics() const {
  return connected() ? m_slot.session->link().get()->statistics() : LinkStatistics{};
}

bool RobotLinkAdapter::stepSimulation() {
  if (!m_stepped || !connected()) return false;
  m_stepped->step();
  return true;
}

void RobotLinkAdapter::setTcpSpeedCap(double cap_mps) {
  m_tcp_cap_mps = cap_mps;
  if (m_slot.session) m_slot.session->link().setTcpSpeedCap(cap_mps);
  emit speedCapChanged();
}

bool RobotLinkAdapter::startRecording(const RecorderSettings& settings, std::string& error) {
  if (!m_slot.session) {
    error = tr("No robot model is loaded.").toStdString();
    return false;
  }
  const Result<void> started = m_slot.session->link().startRecording(settings);
  if (!started) error = started.error().text();
  return static_cast<bool>(started);
}

std::optional<Trajectory> RobotLinkAdapter::stopRecording() {
  return m_slot.session ? m_slot.session->link().stopRecording() : std::nullopt;
}

bool RobotLinkAdapter::recording() const {
  return m_slot.session && m_slot.session->link().recording();
}

std::size_t RobotLinkAdapter::recordedWaypoints() const {
  return m_slot.session ? m_slot.session->link().recordedWaypoints() : 0;
}

void RobotLinkAdapter::poll() {
  if (!connected()) {
    m_status = LinkStatus{};
    return;
  }
  const LinkState before = m_status.state;
  m_status = m_slot.session->link().get()->status();
  if (m_status.state == before) return;
  const QString detail =
      m_status.message.empty()
          ? QString()
          : QStringLiteral(" (%1)").arg(QString::fromStdString(m_status.message));
  const bool down = m_status.state == LinkState::Lost || m_status.state == LinkState::Fault;
  emit message(down ? SessionController::Warning : SessionController::Info,
               tr("Robot link: %1%2").arg(stateName(m_status.state), detail));
  emit linkChanged();
}

void RobotLinkAdapter::robotSwitched() {
  m_stepped = nullptr;
  m_status = LinkStatus{};
}

}  // namespace hg
