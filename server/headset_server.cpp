#include "server/headset_server.hpp"

#include <QAbstractHttpServer>
#include <QFile>
#include <QHostInfo>
#include <QHttpServerRequest>
#include <QHttpServerResponder>
#include <QNetworkInterface>
#include <QSslCertificate>
#include <QSslConfiguration>
#include <QSslKey>
#include <QWebSocket>
#include <algorithm>
#include <cctype>
#include <functional>
#include <stdexcept>

#include "server/tls_identity.hpp"

namespace hg::server {
namespace {

using headset::ConnectionId;
using Status = QHttpServerResponder::StatusCode;

constexpr qint64 kMaxIncomingMessage = 17 * 1024 * 1024;  ///< above the hub's mesh-chunk limit

QByteArray mimeType(const std::filesystem::path& file) {
  std::string ext = file.extension().string();  // robot packages write .STL and .DAE too
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".stl") return "model/stl";
  if (ext == ".dae") return "model/vnd.collada+xml";
  if (ext == ".obj") return "model/obj";
  if (ext == ".urdf" || ext == ".xml") return "application/xml";
  return "application/octet-stream";
}

struct Reply {
  QByteArray mime = "text/plain; charset=utf-8";
  QByteArray body;
  Status status = Status::Ok;
};

Reply fileReply(const std::filesystem::path& file) {
  QFile f(QString::fromStdString(file.string()));
  if (!f.open(QIODevice::ReadOnly)) return {"text/plain", "not found\n", Status::NotFound};
  return {mimeType(file), f.readAll(), Status::Ok};
}

bool isWebSocketUpgrade(const QHttpServerRequest& request) {
  return request.value("Upgrade").compare("websocket", Qt::CaseInsensitive) == 0;
}

}  // namespace

/// QHttpServer's routes would answer a WebSocket upgrade as a plain GET; this server accepts
/// upgrades without answering (QAbstractHttpServer then hands the socket to its
/// QWebSocketServer, which Qt 6.4 does only for a request the handler took) and answers the rest
/// itself.
class HttpFront final : public QAbstractHttpServer {
 public:
  explicit HttpFront(std::function<Reply(const QHttpServerRequest&)> respond)
      : m_respond(std::move(respond)) {}

 protected:
  bool handleRequest(const QHttpServerRequest& request, QTcpSocket* socket) override {
    if (isWebSocketUpgrade(request)) return true;
    const Reply reply = request.method() == QHttpServerRequest::Method::Get
                            ? m_respond(request)
                            : Reply{"text/plain", "only GET is served\n", Status::MethodNotAllowed};
    makeResponder(request, socket)
        .write(reply.body, {{"Content-Type", reply.mime}, {"Cache-Control", "no-cache"}},
               reply.status);
    return true;
  }
  void missingHandler(const QHttpServerRequest& request, QTcpSocket* socket) override {
    if (isWebSocketUpgrade(request)) return;
    makeResponder(request, socket).write(Status::NotFound);
  }

 private:
  std::function<Reply(const QHttpServerRequest&)> m_respond;
};

namespace {

/// A path below the web root, or empty when it would leave it.
std::filesystem::path webFile(const std::filesystem::path& root, const QString& url_path) {
  if (root.empty()) return {};
  QString relative = url_path;
  while (relative.startsWith('/')) relative.remove(0, 1);
  if (relative.isEmpty()) relative = "index.html";
  if (relative.contains("..") || relative.contains('\\') || relative.contains('\0')) return {};
  std::error_code ec;
  const auto file = std::filesystem::weakly_canonical(root / relative.toStdString(), ec);
  const auto base = std::filesystem::weakly_canonical(root, ec);
  if (ec || file.string().rfind(base.string(), 0) != 0) return {};
  if (!std::filesystem::is_regular_file(file, ec)) return {};
  return file;
}

}  // namespace

std::filesystem::path findWebClient(const std::vector<std::filesystem::path>& candidates) {
  std::error_code ec;
  for (const std::filesystem::path& candidate : candidates)
    if (!candidate.empty() && std::filesystem::is_regular_file(candidate / "index.html", ec))
      return candidate;
  return {};
}

void parseListenAddress(const std::string& text, QHostAddress& address, quint16& port) {
  std::string host = "127.0.0.1";
  std::string digits = text;
  if (const auto colon = text.rfind(':'); colon != std::string::npos) {
    host = text.substr(0, colon);
    digits = text.substr(colon + 1);
    if (host.size() >= 2 && host.front() == '[' && host.back() == ']')
      host = host.substr(1, host.size() - 2);
    if (host.empty()) host = "127.0.0.1";
  }
  bool ok = false;
  const int value = QString::fromStdString(digits).toInt(&ok);
  if (!ok || value < 0 || value > 65535)
    throw std::invalid_argument("--headset port '" + digits + "' must be 0..65535");
  if (host == "localhost") host = "127.0.0.1";
  if (!address.setAddress(QString::fromStdString(host)))
    throw std::invalid_argument("--headset address '" + host + "' is not an IP address");
  port = static_cast<quint16>(value);
}

HeadsetServer::HeadsetServer(Session& session, headset::HubSettings hub,
                             HeadsetServerSettings settings, QObject* parent)
    : QObject(parent),
      m_session(session),
      m_settings(std::move(settings)),
      m_hub_settings(std::move(hub)) {
  m_state_timer.setTimerType(Qt::PreciseTimer);
  connect(&m_state_timer, &QTimer::timeout, this, &HeadsetServer::onStateTimer);
}

HeadsetServer::~HeadsetServer() { stop(); }

Result<void> HeadsetServer::start() {
  stop();
  m_tls = m_settings.tls == TlsMode::On ||
          (m_settings.tls == TlsMode::Auto && !m_settings.address.isLoopback());
  m_fingerprint.clear();

  auto respond = [this](const QHttpServerRequest& request) -> Reply {
    const QString path = request.url().path();
    const QString base = (m_tls ? "https://" : "http://") + hostFor(request.value("Host"));
    if (path == "/robot/urdf")
      return {"application/xml", QByteArray::fromStdString(m_hub->assets(base.toStdString()).urdf),
              Status::Ok};
    if (path.startsWith("/robot/meshes/")) {
      const auto file =
          headset::assetFile(m_hub->assets(base.toStdString()), path.mid(14).toStdString());
      if (file.empty()) return {"text/plain", "no such mesh\n", Status::NotFound};
      return fileReply(file);
    }
    if (const auto file = webFile(m_settings.web_root, path); !file.empty()) return fileReply(file);
    if (path == "/" || path == "/index.html")
      return {"text/plain", "the web headset client is not part of this build\n", Status::NotFound};
    return {"text/plain", "not found\n", Status::NotFound};
  };
  m_http = std::make_unique<HttpFront>(respond);
  if (m_tls) {
    try {
      std::vector<std::string> names = {QHostInfo::localHostName().toStdString(), "localhost",
                                        "127.0.0.1"};
      for (const QHostAddress& a : QNetworkInterface::allAddresses())
        if (!a.isLoopback() && a.protocol() == QAbstractSocket::IPv4Protocol)
          names.push_back(a.toString().toStdString());
      const TlsIdentity identity = loadOrCreateTlsIdentity(
          m_settings.tls_folder.empty() ? defaultTlsFolder() : m_settings.tls_folder, names);
      const QSslCertificate cert(QByteArray::fromStdString(identity.certificate_pem));
      const QSslKey key(QByteArray::fromStdString(identity.key_pem), QSsl::Ec);
      if (cert.isNull() || key.isNull()) throw std::runtime_error("the TLS identity is unusable");
      m_http->sslSetup(cert, key);
      m_fingerprint = QString::fromStdString(identity.fingerprint);
    } catch (const std::exception& e) {
      m_http.reset();
      return fail(ErrorKind::Io, "", std::string("TLS: ") + e.what());
    }
  }
  m_hub_settings.fingerprint = m_fingerprint.toStdString();
  m_hub = std::make_unique<headset::HeadsetHub>(m_session, m_hub_settings);
  connect(m_http.get(), &QAbstractHttpServer::newWebSocketConnection, this,
          &HeadsetServer::acceptWebSocket);
  m_port = m_http->listen(m_settings.address, m_settings.port);
  if (m_port == 0) {
    m_http.reset();
    m_hub.reset();
    return fail(ErrorKind::Io, "",
                "cannot listen on " + m_settings.address.toString().toStdString() + ":" +
                    std::to_string(m_settings.port) + " (the port may be in use)");
  }
  const double rate = std::clamp(m_settings.state_rate_hz, 30.0, 60.0);
  m_state_timer.start(static_cast<int>(1000.0 / rate));
  m_url = QStringLiteral("%1://%2:%3").arg(m_tls ? "wss" : "ws", hostFor(QString())).arg(m_port);
  m_page_url =
      QStringLiteral("%1://%2:%3/").arg(m_tls ? "https" : "http", hostFor(QString())).arg(m_port);
  emit logMessage(tr("Headset server listening on %1").arg(url()));
  return ok();
}

void HeadsetServer::stop() {
  m_state_timer.stop();
  for (auto& [id, socket] : m_sockets) {
    socket->disconnect(this);
    socket->close(QWebSocketProtocol::CloseCodeGoingAway, "the workstation stops serving");
    socket->deleteLater();
    if (m_hub) m_hub->closed(id);
  }
  m_sockets.clear();
  m_http.reset();
  m_port = 0;  // the hub stays, with its counters and last registration, until the next start
}

bool HeadsetServer::listening() const { return m_http && m_port != 0; }

QString HeadsetServer::url() const { return m_url; }

QString HeadsetServer::pageUrl() const { return m_page_url; }

QString HeadsetServer::fingerprint() const { return m_fingerprint; }

QString HeadsetServer::hostFor(const QString& host_header) const {
  if (!host_header.isEmpty() && host_header.size() < 256 && !host_header.contains('/'))
    return host_header;
  QString host = m_settings.address.toString();
  if (m_settings.address == QHostAddress::Any || m_settings.address == QHostAddress::AnyIPv4) {
    for (const QHostAddress& a : QNetworkInterface::allAddresses())
      if (!a.isLoopback() && a.protocol() == QAbstractSocket::IPv4Protocol) return a.toString();
    host = "127.0.0.1";
  }
  if (m_settings.address.protocol() == QAbstractSocket::IPv6Protocol) host = "[" + host + "]";
  return host;
}

void HeadsetServer::acceptWebSocket() {
  while (m_http && m_http->hasPendingWebSocketConnections()) {
    std::unique_ptr<QWebSocket> owned = m_http->nextPendingWebSocketConnection();
    if (!owned) continue;
    QWebSocket* socket = owned.release();
    socket->setParent(this);
    socket->setMaxAllowedIncomingMessageSize(kMaxIncomingMessage);
    socket->setMaxAllowedIncomingFrameSize(kMaxIncomingMessage);
    const QString host = QString::fromUtf8(socket->request().rawHeader("Host"));
    const QString base = (m_tls ? "https://" : "http://") + hostFor(host);
    const Result<ConnectionId> id =
        m_hub->open(socket->peerAddress().toString().toStdString(), base.toStdString());
    if (!id) {
      const std::string why = id.error().text();
      socket->close(QWebSocketProtocol::CloseCodePolicyViolated, QString::fromStdString(why));
      socket->deleteLater();
      emit logMessage(tr("Headset refused: %1").arg(QString::fromStdString(why)));
      continue;
    }
    const ConnectionId cid = *id;
    m_sockets[cid] = socket;
    connect(socket, &QWebSocket::textMessageReceived, this, [this, cid](const QString& text) {
      if (!m_hub) return;
      const QByteArray utf8 = text.toUtf8();
      m_hub->receiveText(cid, std::string_view(utf8.constData(), utf8.size()));
      flush();
    });
    connect(socket, &QWebSocket::binaryMessageReceived, this, [this, cid](const QByteArray& b) {
      if (!m_hub) return;
      m_hub->receiveBinary(
          cid, std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(b.constData()),
                                             static_cast<std::size_t>(b.size())));
      flush();
    });
    connect(socket, &QWebSocket::disconnected, this, [this, cid]() {
      const auto it = m_sockets.find(cid);
      if (it == m_sockets.end()) return;
      if (it->second->closeCode() == QWebSocketProtocol::CloseCodeTooMuchData && m_hub)
        m_hub->receivedTooLarge(cid);
      it->second->deleteLater();
      m_sockets.erase(it);
      if (m_hub) m_hub->closed(cid);
      flush();
      emit connectionsChanged();
    });
    emit logMessage(tr("Headset connected from %1").arg(socket->peerAddress().toString()));
    emit connectionsChanged();
  }
}

void HeadsetServer::onStateTimer() {
  if (!m_hub) return;
  m_hub->tick();
  m_hub->broadcastState();
  flush();
}

void HeadsetServer::flush() {
  if (!m_hub) return;
  bool changed = false;
  for (headset::Outgoing& out : m_hub->takeOutgoing()) {
    const auto it = m_sockets.find(out.to);
    if (it == m_sockets.end()) continue;
    QWebSocket* socket = it->second;
    if (!out.text.empty()) socket->sendTextMessage(QString::fromStdString(out.text));
    if (out.close_code != 0) {
      socket->close(static_cast<QWebSocketProtocol::CloseCode>(out.close_code),
                    QString::fromStdString(out.close_reason).left(120));
      changed = true;
    }
  }
  if (changed) emit connectionsChanged();
}

}  // namespace hg::server
