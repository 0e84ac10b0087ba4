#include "bridge/headset_server_adapter.hpp"

#include <QHostAddress>
#include <QStandardPaths>
#include <system_error>

#include "bridge/session_controller.hpp"
#include "bridge/session_slot.hpp"
#include "core/common/install_paths.hpp"
#include "core/headset/pairing_qr.hpp"
#include "core/headset/pairing_token.hpp"
#include "server/headset_server.hpp"

namespace hg {
namespace {

constexpr std::size_t kMaxTracePoints = 120;  ///< about 2 s at the 60 Hz poll

std::filesystem::path defaultTokenFile() {
  const QString dir = QStandardPaths::writableLocation(QStandardPaths::AppConfigLocation);
  return std::filesystem::path(dir.toStdString()) / "headset-token";
}

const char* roleKey(headset::Role role) {
  return role == headset::Role::Control ? "control" : "observe";
}

}  // namespace

HeadsetServerAdapter::HeadsetServerAdapter(const SessionController& controller, SessionSlot& slot,
                                           QObject* parent)
    : QObject(parent), m_slot(slot), m_token_file(defaultTokenFile()) {
  connect(&controller, &SessionController::sessionEvents, this,
          &HeadsetServerAdapter::onSessionEvents);
  connect(&controller, &SessionController::stateUpdated, this,
          &HeadsetServerAdapter::onStateUpdated);
}

HeadsetServerAdapter::~HeadsetServerAdapter() { m_server.reset(); }

void HeadsetServerAdapter::setTokenFile(const std::filesystem::path& file) {
  m_token_file = file;
  m_token.clear();
}

QString HeadsetServerAdapter::token(std::string* error) {
  if (m_token.empty()) {
    try {
      std::error_code ec;
      std::filesystem::create_directories(m_token_file.parent_path(), ec);
      m_token = headset::readOrCreateToken(m_token_file);
    } catch (const std::exception& e) {
      if (error) *error = e.what();
      return {};
    }
  }
  return QString::fromStdString(m_token);
}

bool HeadsetServerAdapter::regenerateToken(std::string& error) {
  if (listening()) {
    error = tr("Stop the headset server before making a new token.").toStdString();
    return false;
  }
  std::error_code ec;
  std::filesystem::remove(m_token_file, ec);
  if (ec) {
    error = ec.message();
    return false;
  }
  m_token.clear();
  if (token(&error).isEmpty()) return false;
  emit message(SessionController::Info,
               tr("Headset server: new pairing token in %1; paired headsets must pair again.")
                   .arg(QString::fromStdString(m_token_file.string())));
  return true;
}

/// The built web headset client: the build tree's bundle, else the installed one (as
/// handguide-cli serve finds it); empty when neither holds an index.html.
std::filesystem::path HeadsetServerAdapter::webClientRoot() {
  return server::findWebClient({installedDataPath("web"), std::filesystem::path(HG_WEB_ROOT),
                                std::filesystem::path(HG_INSTALLED_RESOURCE_DIR) / "web"});
}

bool HeadsetServerAdapter::start(const QString& address, quint16 port, std::string& error) {
  stop();
  Session* session = m_slot.session.get();
  if (!session) {
    error = tr("No robot model is loaded.").toStdString();
    return false;
  }
  server::HeadsetServerSettings settings;
  if (!settings.address.setAddress(address)) {
    error = tr("%1 is not an IP address.").arg(address).toStdString();
    emit message(SessionController::Error,
                 tr("Headset server: %1").arg(QString::fromStdString(error)));
    return false;
  }
  settings.port = port;
  settings.web_root = webClientRoot();
  headset::HubSettings hub;
  hub.token = token(&error).toStdString();
  if (hub.token.empty()) {
    emit message(SessionController::Error,
                 tr("Headset server: %1").arg(QString::fromStdString(error)));
    return false;
  }
  hub.model_load = session->settings().model;
  m_server = std::make_unique<server::HeadsetServer>(*session, std::move(hub), settings);
  connect(m_server.get(), &server::HeadsetServer::logMessage, this,
          [this](const QString& text) { emit message(SessionController::Info, text); });
  connect(m_server.get(), &server::HeadsetServer::connectionsChanged, this,
          &HeadsetServerAdapter::onStateUpdated);
  if (const Result<void> started = m_server->start(); !started) {
    error = started.error().text();
    m_server.reset();
    emit message(SessionController::Error,
                 tr("Headset server: %1").arg(QString::fromStdString(error)));
    emit serverChanged();
    return false;
  }
  if (m_server->tls())
    emit message(SessionController::Info,
                 tr("Headset server TLS fingerprint (SHA-256): %1").arg(fingerprint()));
  emit serverChanged();
  return true;
}

void HeadsetServerAdapter::stop() {
  if (!m_server) return;
  const bool was_listening = m_server->listening();
  m_server->stop();  // closes every headset: a controlling one's hold ends in a smooth stop
  m_server.reset();
  m_traces.clear();
  m_connections_key.clear();
  if (was_listening) emit message(SessionController::Info, tr("Headset server stopped."));
  emit serverChanged();
  emit connectionsChanged();
  emit handsChanged();
}

bool HeadsetServerAdapter::listening() const { return m_server && m_server->listening(); }

quint16 HeadsetServerAdapter::port() const { return listening() ? m_server->port() : 0; }

bool HeadsetServerAdapter::tls() const { return listening() && m_server->tls(); }

QString HeadsetServerAdapter::url() const { return listening() ? m_server->url() : QString(); }

QString HeadsetServerAdapter::pageUrl() const {
  return listening() ? m_server->pageUrl() : QString();
}

QString HeadsetServerAdapter::pairingUrl() {
  if (!listening()) return {};
  return QString::fromStdString(headset::pairingUrl(pageUrl().toStdString(), m_token));
}

QString HeadsetServerAdapter::fingerprint() const {
  return listening() ? m_server->fingerprint() : QString();
}

std::vector<headset::ConnectionInfo> HeadsetServerAdapter::connections() const {
  return listening() ? m_server->hub().connections() : std::vector<headset::ConnectionInfo>{};
}

std::optional<headset::ConnectionInfo> HeadsetServerAdapter::controllerConnection() const {
  for (const headset::ConnectionInfo& c : connections())
    if (c.controller) return c;
  return std::nullopt;
}

void HeadsetServerAdapter::onSessionEvents(const std::vector<SessionEvent>& events) {
  if (m_server) m_server->hub().noteEvents(events);
}

void HeadsetServerAdapter::onStateUpdated() {
  if (!listening()) return;
  std::string key;
  for (const headset::ConnectionInfo& c : connections())
    key += std::to_string(c.id) + '|' + c.address + '|' + c.device + '|' + roleKey(c.role) +
           (c.paired ? "|p" : "|-") + (c.controller ? "|c;" : "|-;");
  if (key != m_connections_key) {
    m_connections_key = key;
    emit connectionsChanged();
  }
  sampleHands();
}

void HeadsetServerAdapter::sampleHands() {
  bool changed = false;
  std::vector<HeadsetHandTrace> kept;
  for (const headset::ConnectionInfo& c : connections()) {
    for (const headset::Hand hand : {headset::Hand::Left, headset::Hand::Right}) {
      const std::optional<Eigen::Vector3d>& p =
          hand == headset::Hand::Left ? c.left_hand : c.right_hand;
      HeadsetHandTrace trace{c.id, hand, {}};
      for (HeadsetHandTrace& old : m_traces)
        if (old.connection == c.id && old.hand == hand) trace = std::move(old);
      if (p && (trace.points_world.empty() || (trace.points_world.back() - *p).norm() > 1e-6)) {
        trace.points_world.push_back(*p);
        while (trace.points_world.size() > kMaxTracePoints) trace.points_world.pop_front();
        changed = true;
      }
      if (!trace.points_world.empty()) kept.push_back(std::move(trace));
    }
  }
  if (kept.size() != m_traces.size()) changed = true;
  m_traces = std::move(kept);
  if (changed) emit handsChanged();
}

}  // namespace hg
