#pragma once
/// The desktop app's headset server: starts and stops an server HeadsetServer on the GUI's
/// Session, keeps the pairing token file, passes the Session's events on to the hub, reports
/// devices and the controller, and keeps the headsets' recent hand positions for the viewport's
/// tracers. The safety rules stay the Session's and the hub's; this only drives and shows them.
///
/// Threading: GUI thread only (the server runs on the same event loop).

#include <QObject>
#include <QString>
#include <deque>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/headset/headset_hub.hpp"

namespace hg {

namespace server {
class HeadsetServer;
}

class SessionController;
struct SessionEvent;
struct SessionSlot;

/// One headset hand's recent positions (world frame, z up), oldest first.
struct HeadsetHandTrace {
  headset::ConnectionId connection = 0;
  headset::Hand hand = headset::Hand::Right;
  std::deque<Eigen::Vector3d> points_world;
};

class HeadsetServerAdapter : public QObject {
  Q_OBJECT

 public:
  /// Where the web headset client served at `/` lives (empty: not built).
  static std::filesystem::path webClientRoot();
  /// `slot` holds the Session and outlives this adapter, which follows `controller`'s signals
  /// (its events, polls and model changes).
  HeadsetServerAdapter(const SessionController& controller, SessionSlot& slot,
                       QObject* parent = nullptr);
  ~HeadsetServerAdapter() override;

  /// The pairing token file; default `<app config dir>/headset-token`.
  const std::filesystem::path& tokenFile() const { return m_token_file; }
  void setTokenFile(const std::filesystem::path& file);
  /// The token headsets present, read from the token file or created there (mode 0600). Empty
  /// with `error` when the file is unusable.
  QString token(std::string* error = nullptr);
  /// Replaces the token file with a new random token. Refused while serving (the server keeps
  /// the token it started with).
  bool regenerateToken(std::string& error);

  /// Serves protocol v1 on `address`:`port` (TLS on any address but loopback; port 0: any
  /// free port). False with `error` when the address, the token or the port is unusable.
  bool start(const QString& address, quint16 port, std::string& error);
  void stop();
  bool listening() const;
  quint16 port() const;
  bool tls() const;
  /// ws:// or wss:// URL of the running server; empty when stopped.
  QString url() const;
  /// The web client's page (http:// or https://, ending in '/'); empty when stopped.
  QString pageUrl() const;
  /// The page with the token in its fragment, as the pairing QR code encodes it; empty when
  /// stopped.
  QString pairingUrl();
  /// The TLS certificate's SHA-256 fingerprint; empty without TLS.
  QString fingerprint() const;
  /// The connected headsets (empty when stopped).
  std::vector<headset::ConnectionInfo> connections() const;
  /// The controlling headset's connection, if any.
  std::optional<headset::ConnectionInfo> controllerConnection() const;
  /// Recent hand positions of every connected headset (world frame).
  const std::vector<HeadsetHandTrace>& handTraces() const { return m_traces; }
  /// The running server (tests); nullptr when stopped.
  server::HeadsetServer* server() const { return m_server.get(); }

 signals:
  /// Started or stopped.
  void serverChanged();
  /// A headset connected, paired, left, or control changed.
  void connectionsChanged();
  /// The headsets' hands moved.
  void handsChanged();
  /// A line for the session log (SessionController::Level).
  void message(int level, const QString& text);

 private:
  void onSessionEvents(const std::vector<SessionEvent>& events);
  void onStateUpdated();
  void sampleHands();

  SessionSlot& m_slot;
  std::unique_ptr<server::HeadsetServer> m_server;
  std::filesystem::path m_token_file;
  std::string m_token;
  std::vector<HeadsetHandTrace> m_traces;
  std::string m_connections_key;  ///< what connectionsChanged last reported
};

}  // namespace hg
