#pragma once
/// The headset server: protocol v1 over WebSocket and HTTP(S) on one port (Qt HTTP Server with
/// Qt WebSockets), around a transport-free HeadsetHub (core/headset). HTTP serves the robot's
/// URDF and meshes (`/robot/urdf`, `/robot/meshes/<k>/<name>`) and the web client (`/`).
/// Loopback by default; any other address uses TLS (wss/https) with the workstation's
/// certificate (tls_identity.hpp).
///
/// The owner ticks the Session (the input watchdog) and passes its events to hub().noteEvents();
/// this server only runs the hub: messages in, `state` out at the state rate.
///
/// Threading: the Qt thread that owns the Session.

#include <QHostAddress>
#include <QObject>
#include <QTimer>
#include <filesystem>
#include <map>
#include <memory>
#include <vector>

#include "core/headset/headset_hub.hpp"

class QWebSocket;
class QHttpServerRequest;

namespace hg::server {

class HttpFront;

enum class TlsMode { Auto, On, Off };

struct HeadsetServerSettings {
  QHostAddress address = QHostAddress::LocalHost;
  quint16 port = 8765;               ///< 0: any free port
  TlsMode tls = TlsMode::Auto;       ///< Auto: TLS on any address but loopback
  std::filesystem::path tls_folder;  ///< empty: defaultTlsFolder()
  std::filesystem::path web_root;    ///< the built web client; empty: none
  double state_rate_hz = 50.0;       ///< 30–60 Hz
};

class HeadsetServer : public QObject {
  Q_OBJECT

 public:
  /// The session must outlive the server.
  HeadsetServer(Session& session, headset::HubSettings hub, HeadsetServerSettings settings,
                QObject* parent = nullptr);
  ~HeadsetServer() override;

  /// Binds and listens; the error says why not (the port is taken, the certificate failed).
  Result<void> start();
  void stop();
  bool listening() const;
  quint16 port() const { return m_port; }
  bool tls() const { return m_tls; }
  /// "ws://127.0.0.1:8765" or "wss://…" (of the last start); the page is the same with http(s).
  QString url() const;
  QString pageUrl() const;
  /// The TLS certificate's SHA-256 fingerprint; empty without TLS.
  QString fingerprint() const;
  /// The hub of the last start(); it outlives stop() with its counters (valid after start()).
  headset::HeadsetHub& hub() { return *m_hub; }
  const headset::HeadsetHub& hub() const { return *m_hub; }

 signals:
  void connectionsChanged();
  void logMessage(const QString& text);

 private:
  void acceptWebSocket();
  void flush();
  void onStateTimer();
  void closeSocket(headset::ConnectionId id);
  QString hostFor(const QString& host_header) const;

  Session& m_session;
  HeadsetServerSettings m_settings;
  std::unique_ptr<headset::HeadsetHub> m_hub;
  std::unique_ptr<HttpFront> m_http;
  std::map<headset::ConnectionId, QWebSocket*> m_sockets;
  QTimer m_state_timer;
  quint16 m_port = 0;
  bool m_tls = false;
  QString m_fingerprint;
  QString m_url, m_page_url;  ///< of the last start, kept after stop() for reports
  headset::HubSettings m_hub_settings;
};

/// The first of `candidates` that holds a built web client (an index.html); empty when none.
std::filesystem::path findWebClient(const std::vector<std::filesystem::path>& candidates);

/// Parses `[ADDR:]PORT` (ADDR defaults to 127.0.0.1). Throws std::invalid_argument.
void parseListenAddress(const std::string& text, QHostAddress& address, quint16& port);

}  // namespace hg::server
