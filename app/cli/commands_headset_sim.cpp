// handguide-cli headset-sim: plays a headset over protocol v1 (core/headset/PROTOCOL.md). It
// pairs, uploads a spatial mesh in chunks, places the seed, asks for a registration, and plays a
// base-frame hand track (the `guide` format) as the headset's y-up world frame sees it. Every
// message it receives is printed as one JSON line; a summary line ends the run. It is the test
// client of the headset server and the demo client until a headset app exists.
#include <QCoreApplication>
#include <QCryptographicHash>
#include <QElapsedTimer>
#include <QSslConfiguration>
#include <QTimer>
#include <QWebSocket>
#include <chrono>
#include <cstring>
#include <iostream>
#include <nlohmann/json.hpp>
#include <unordered_map>

#include "app/cli/arguments.hpp"
#include "app/cli/command.hpp"
#include "app/cli/serve_options.hpp"
#include "core/common/error.hpp"
#include "core/guidance/hand_track.hpp"
#include "core/headset/headset_messages.hpp"
#include "core/headset/pairing_token.hpp"
#include "core/registration/scan_io.hpp"

namespace hg::cli {
namespace {

using nlohmann::json;

struct SimOptions {
  QUrl url;
  std::string token, device = "headset-sim", role = "control";
  int protocol = headset::kProtocolVersion;
  std::string hand = "right";
  std::vector<HandTrackFrame> track;
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();
  std::optional<Scan> mesh;
  std::size_t chunk_triangles = 20000;
  bool binary = false;
  std::optional<Eigen::Isometry3d> seed;  ///< T_world_seed
  std::optional<Eigen::Vector3d> head;    ///< world frame
  bool do_register = false, accept = false, print_state = true, release_at_end = true;
  double hold_at_end_s = 0.0, duration_s = 0.0, register_timeout_s = 120.0;
  std::optional<double> silent_after_s;
  std::string fingerprint;
  bool insecure = false;
  bool steady_stamps = false;  ///< t = this machine's steady clock (serve --latency-probe)
  std::optional<double> wait_for_robot_s;  ///< play only once a state says the robot is connected
  std::optional<double> world_reset_at_s;  ///< send stop and world_reset then (a relocalisation)
  std::optional<double> head_jump_at_s;    ///< the head pose jumps 0.5 m then, unannounced
};

json poseJson(const headset::Pose& p) {
  return {{"p", {p.p.x(), p.p.y(), p.p.z()}}, {"q", {p.q.x(), p.q.y(), p.q.z(), p.q.w()}}};
}

/// The seed cube for a base guess: at the base origin, its local +z out of the robot's front
/// (base +x), its local +y up — the paper's cube as a y-up headset app holds it.
headset::Pose seedCube(const Eigen::Isometry3d& T_world_guess) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d front = T_world_guess.linear().col(0);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  T.linear().col(2) = front;
  T.linear().col(1) = up;
  T.linear().col(0) = up.cross(front);
  T.translation() = T_world_guess.translation();
  return headset::worldToHeadset(T);
}

class HeadsetSim : public QObject {
 public:
  HeadsetSim(const SimOptions& o, QCoreApplication& app) : m_o(o), m_app(app) {
    connect(&m_socket, &QWebSocket::connected, this, [this] { sendHello(); });
    connect(&m_socket, &QWebSocket::textMessageReceived, this,
            [this](const QString& text) { onMessage(text.toStdString()); });
    connect(&m_socket, &QWebSocket::disconnected, this, [this] { onClosed(); });
    connect(&m_socket, &QWebSocket::sslErrors, this, [this](const QList<QSslError>& errors) {
      const QByteArray digest =
          m_socket.sslConfiguration().peerCertificate().digest(QCryptographicHash::Sha256);
      const std::string seen = digest.toHex(':').toUpper().toStdString();
      if (m_o.insecure || (!m_o.fingerprint.empty() && seen == m_o.fingerprint)) {
        m_socket.ignoreSslErrors(errors);
        return;
      }
      std::cerr << "handguide-cli headset-sim: the server's certificate (SHA-256 " << seen
                << ") is not trusted; compare it and pass --fingerprint\n";
    });
    m_timer.setTimerType(Qt::PreciseTimer);
    connect(&m_timer, &QTimer::timeout, this, [this] { step(); });
  }

  int run() {
    m_socket.open(m_o.url);
    QTimer::singleShot(15000, this, [this] {
      if (!m_welcomed && !m_closed) finish("no welcome within 15 s", 4);
    });
    m_app.exec();
    json summary = {{"type", "headset-sim"},          {"close_code", m_close_code},
                    {"close_reason", m_close_reason}, {"sent", m_sent},
                    {"received", m_received},         {"errors", m_errors}};
    if (!m_failure.empty()) summary["failure"] = m_failure;
    std::cout << summary.dump() << std::endl;
    return m_status;
  }

 private:
  enum class Phase {
    Connecting,
    Registering,
    Accepting,
    WaitingForRobot,
    Playing,
    Holding,
    Lingering,
    Done
  };

  void send(const json& message) {
    m_socket.sendTextMessage(QString::fromStdString(message.dump()));
    ++m_sent;
  }

  void sendHello() {
    send({{"type", "hello"},
          {"protocol", m_o.protocol},
          {"token", m_o.token},
          {"device", m_o.device},
          {"role", m_o.role}});
  }

  void onMessage(const std::string& text) {
    ++m_received;
    const json j = json::parse(text, nullptr, false);
    const std::string type = j.is_object() ? j.value("type", "") : "";
    if (type != "state" || m_o.print_state) std::cout << text << '\n' << std::flush;
    if (type == "error") ++m_errors;
    if (type == "state" && j.value("robot_link", "") == "connected") {
      m_robot_connected = true;
      if (m_phase == Phase::WaitingForRobot) startPlaying();
    }
    if (type == "welcome" && !m_welcomed) {
      m_welcomed = true;
      afterWelcome();
    } else if (type == "registration") {
      const std::string status = j.value("status", "");
      if (m_phase == Phase::Registering && (status == "done" || status == "rejected")) {
        if (status == "done" && m_o.accept) {
          send({{"type", "accept_registration"}});
          m_phase = Phase::Accepting;
        } else {
          if (status == "rejected") m_status = 6;
          startPlaying();
        }
      } else if (m_phase == Phase::Accepting && status == "accepted") {
        startPlaying();
      }
    }
  }

  void afterWelcome() {
    if (m_o.head) sendHead(0.0);
    if (m_o.mesh) uploadMesh(*m_o.mesh);
    if (m_o.seed) send({{"type", "seed"}, {"pose", poseJson(seedCube(*m_o.seed))}});
    if (m_o.do_register) {
      send({{"type", "register"}});
      m_phase = Phase::Registering;
      QTimer::singleShot(static_cast<int>(m_o.register_timeout_s * 1000), this, [this] {
        if (m_phase == Phase::Registering) finish("no registration result in time", 6);
      });
      return;
    }
    startPlaying();
  }

  void sendHead(double t) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = *m_o.head + m_head_offset;
    send({{"type", "head"}, {"t", t}, {"pose", poseJson(headset::worldToHeadset(T))}});
  }

  /// Chunks of at most chunk_triangles, each with its own vertices, in the headset's frame.
  void uploadMesh(const Scan& scan) {
    const TriangleMesh& mesh = scan.mesh;
    std::uint32_t id = 1;
    for (std::size_t first = 0; first < mesh.triangles.size(); first += m_o.chunk_triangles) {
      const std::size_t last = std::min(mesh.triangles.size(), first + m_o.chunk_triangles);
      std::vector<float> vertices;
      std::vector<std::uint32_t> indices;
      std::unordered_map<std::uint32_t, std::uint32_t> local;
      for (std::size_t t = first; t < last; ++t)
        for (int k = 0; k < 3; ++k) {
          const std::uint32_t v = mesh.triangles[t][k];
          auto [it, added] = local.emplace(v, static_cast<std::uint32_t>(local.size()));
          if (added) {
            const Eigen::Vector3d p = headset::worldToHeadset(mesh.vertices[v].cast<double>());
            vertices.insert(vertices.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()),
                                             static_cast<float>(p.z())});
          }
          indices.push_back(it->second);
        }
      if (m_o.binary) {
        QByteArray bytes("HGM1");
        auto u32 = [&bytes](std::uint32_t x) {
          for (int b = 0; b < 4; ++b) bytes.append(static_cast<char>((x >> (8 * b)) & 0xff));
        };
        u32(id);
        u32(static_cast<std::uint32_t>(vertices.size() / 3));
        u32(static_cast<std::uint32_t>(indices.size()));
        for (float f : vertices) {
          std::uint32_t raw;
          std::memcpy(&raw, &f, 4);
          u32(raw);
        }
        for (std::uint32_t i : indices) u32(i);
        m_socket.sendBinaryMessage(bytes);
        ++m_sent;
      } else {
        send({{"type", "mesh"}, {"id", id}, {"vertices", vertices}, {"indices", indices}});
      }
      ++id;
    }
    send({{"type", "mesh_done"}});
  }

  void startPlaying() {
    // An operator waits for the robot before grabbing it: input before its first state is refused.
    if (m_o.wait_for_robot_s && !m_robot_connected) {
      if (m_phase == Phase::WaitingForRobot) return;
      m_phase = Phase::WaitingForRobot;
      QTimer::singleShot(static_cast<int>(*m_o.wait_for_robot_s * 1000), this, [this] {
        if (m_phase == Phase::WaitingForRobot)
          finish("the robot link was not connected within --wait-for-robot", 7);
      });
      return;
    }
    m_phase = Phase::Playing;
    m_clock.start();
    m_timer.start(2);
  }

  json handMessage(const HandTrackFrame& f, bool hold) const {
    const Eigen::Vector3d p = headset::worldToHeadset(Eigen::Vector3d(m_o.T_world_base * f.hand));
    const double t =
        m_o.steady_stamps
            ? std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
                  .count()
            : f.time_s;
    return {{"type", "hand"},  {"t", t},       {"hand", m_o.hand},
            {"tracked", true}, {"hold", hold}, {"p", {p.x(), p.y(), p.z()}}};
  }

  void step() {
    const double elapsed = static_cast<double>(m_clock.nsecsElapsed()) * 1e-9;
    if (m_o.silent_after_s && elapsed >= *m_o.silent_after_s) {
      // A headset that just stops sending: the connection stays open and silent.
      if (elapsed >= *m_o.silent_after_s + m_o.duration_s) finish("", 0);
      return;
    }
    if (m_o.world_reset_at_s && !m_world_reset_sent && elapsed >= *m_o.world_reset_at_s) {
      m_world_reset_sent = true;  // as the page does: stop first, then say why
      send({{"type", "stop"}});
      send({{"type", "world_reset"}});
    }
    if (m_o.head_jump_at_s && m_o.head && m_head_offset.isZero() &&
        elapsed >= *m_o.head_jump_at_s) {
      sendHead(elapsed);  // the origin moved under the headset: 0.5 m in 20 ms
      m_head_offset = Eigen::Vector3d(0.5, 0.0, 0.0);
      sendHead(elapsed + 0.02);
      m_last_head_s = elapsed;
    }
    if (m_o.head && elapsed - m_last_head_s >= 0.02) {  // the page sends its head at ~50 Hz
      sendHead(elapsed);
      m_last_head_s = elapsed;
    }
    const auto& track = m_o.track;
    if (m_phase == Phase::Playing) {
      const double t0 = track.empty() ? 0.0 : track.front().time_s;
      while (m_next < track.size() && track[m_next].time_s - t0 <= elapsed) {
        send(handMessage(track[m_next], track[m_next].hold));
        ++m_next;
      }
      if (m_next >= track.size()) {
        m_phase = Phase::Holding;
        m_phase_start_s = elapsed;
      }
    }
    if (m_phase == Phase::Holding) {
      const bool held = !track.empty() && track.back().hold;
      if (held && elapsed - m_phase_start_s < m_o.hold_at_end_s) {
        if (elapsed - m_last_hold_s >= 1.0 / 60.0) {
          HandTrackFrame f = track.back();
          f.time_s += elapsed - m_phase_start_s;
          send(handMessage(f, true));
          m_last_hold_s = elapsed;
        }
        return;
      }
      if (held && m_o.release_at_end) send(handMessage(track.back(), false));
      m_phase = Phase::Lingering;
      m_phase_start_s = elapsed;
    }
    if (m_phase == Phase::Lingering && elapsed - m_phase_start_s >= m_o.duration_s)
      finish("", m_status);
  }

  void finish(const std::string& failure, int status) {
    if (m_phase == Phase::Done) return;
    m_phase = Phase::Done;
    m_failure = failure;
    m_status = status;
    m_timer.stop();
    if (m_socket.state() == QAbstractSocket::ConnectedState) {
      m_socket.close(QWebSocketProtocol::CloseCodeNormal, "headset-sim done");
      QTimer::singleShot(2000, &m_app, &QCoreApplication::quit);
    } else {
      m_app.quit();
    }
  }

  void onClosed() {
    m_closed = true;
    m_close_code = static_cast<int>(m_socket.closeCode());
    m_close_reason = m_socket.closeReason().toStdString();
    if (m_phase != Phase::Done) {
      m_phase = Phase::Done;
      m_timer.stop();
      if (m_close_code >= 4000)
        m_status = 3;
      else if (!m_welcomed) {
        m_status = 4;
        m_failure = m_socket.errorString().toStdString();
      }
    }
    m_app.quit();
  }

  const SimOptions& m_o;
  QCoreApplication& m_app;
  QWebSocket m_socket;
  QTimer m_timer;
  QElapsedTimer m_clock;
  Phase m_phase = Phase::Connecting;
  bool m_welcomed = false, m_closed = false, m_robot_connected = false;
  std::size_t m_next = 0;
  double m_phase_start_s = 0, m_last_hold_s = -1, m_last_head_s = -1;
  bool m_world_reset_sent = false;                          ///< --world-reset-at is done
  Eigen::Vector3d m_head_offset = Eigen::Vector3d::Zero();  ///< --head-jump-at's jump
  std::uint64_t m_sent = 0, m_received = 0, m_errors = 0;
  int m_close_code = 0, m_status = 0;
  std::string m_close_reason, m_failure;
};

SimOptions simOptions(const std::vector<std::string>& argv) {
  const Arguments args(
      argv,
      {"connect",
       "token",
       "token-file",
       "device",
       "role",
       "protocol",
       "hand",
       "track",
       "world-base",
       "mesh",
       "chunk-triangles",
       "seed",
       "head",
       "hold-at-end",
       "duration",
       "silent-after",
       "fingerprint",
       "register-timeout",
       "wait-for-robot",
       "world-reset-at",
       "head-jump-at"},
      {"register", "accept", "binary", "quiet-state", "insecure", "no-release", "steady-stamps"});
  SimOptions o;
  o.url = QUrl(QString::fromStdString(args.require("connect")));
  if (!o.url.isValid() || (o.url.scheme() != "ws" && o.url.scheme() != "wss"))
    throw UsageError("--connect must be a ws:// or wss:// URL, got '" + args.require("connect") +
                     "'");
  if (const auto token = args.value("token"))
    o.token = *token;
  else if (const auto file = args.value("token-file"))
    o.token = headset::readOrCreateToken(*file);
  else
    throw UsageError("give the pairing token with --token-file FILE (or --token T)");
  o.device = args.value("device").value_or(o.device);
  o.role = args.value("role").value_or("control");
  if (o.role != "control" && o.role != "observe")
    throw UsageError("--role must be control or observe");
  if (const auto p = args.number("protocol")) o.protocol = static_cast<int>(*p);
  o.hand = args.value("hand").value_or("right");
  if (o.hand != "left" && o.hand != "right") throw UsageError("--hand must be left or right");
  if (const auto file = args.value("track")) o.track = loadHandTrack(*file);
  if (const auto text = args.value("world-base"))
    o.T_world_base = worldBaseOption(*text, "world-base");
  if (const auto file = args.value("mesh")) {
    o.mesh = loadScan(*file);
    if (!o.mesh->isMesh())
      throw UsageError("--mesh '" + *file + "' holds a point cloud; a headset sends meshes");
  }
  if (const auto n = args.number("chunk-triangles")) {
    if (!(*n >= 1 && *n <= 500000)) throw UsageError("--chunk-triangles must be 1..500000");
    o.chunk_triangles = static_cast<std::size_t>(*n);
  }
  o.binary = args.flag("binary");
  if (const auto text = args.value("seed")) o.seed = worldBaseOption(*text, "seed");
  if (const auto v = args.numbers("head", 3)) o.head = Eigen::Vector3d(*v);
  o.do_register = args.flag("register");
  o.accept = args.flag("accept");
  if (o.accept && !o.do_register) throw UsageError("--accept goes with --register");
  o.print_state = !args.flag("quiet-state");
  o.release_at_end = !args.flag("no-release");
  o.hold_at_end_s = args.number("hold-at-end").value_or(0.0);
  o.duration_s = args.number("duration").value_or(0.0);
  o.silent_after_s = args.number("silent-after");
  o.register_timeout_s = args.number("register-timeout").value_or(120.0);
  o.fingerprint = args.value("fingerprint").value_or("");
  o.insecure = args.flag("insecure");
  o.steady_stamps = args.flag("steady-stamps");
  o.wait_for_robot_s = args.number("wait-for-robot");
  o.world_reset_at_s = args.number("world-reset-at");
  o.head_jump_at_s = args.number("head-jump-at");
  if (o.head_jump_at_s && !o.head) throw UsageError("--head-jump-at needs --head x,y,z");
  if (o.wait_for_robot_s && !(*o.wait_for_robot_s > 0 && *o.wait_for_robot_s <= 600))
    throw UsageError("--wait-for-robot must be more than 0 and at most 600 s");
  return o;
}

int headsetSim(const std::vector<std::string>& argv) {
  const SimOptions options = simOptions(argv);
  int qt_argc = 1;
  char qt_name[] = "handguide-cli";
  char* qt_argv[] = {qt_name, nullptr};
  QCoreApplication app(qt_argc, qt_argv);
  HeadsetSim sim(options, app);
  return sim.run();
}

const CommandRegistrar registrar(
    {{"headset-sim", "play a headset against a headset server (protocol v1)",
      "usage: handguide-cli headset-sim --connect URL --token-file FILE [options]\n\n"
      "Pairs with the server, then in order: sends a head pose (--head), uploads --mesh in\n"
      "chunks, places the seed (--seed), asks for a registration (--register) and accepts\n"
      "it (--accept), then plays --track in real time. Prints every message it receives\n"
      "as a JSON line and a summary line {\"type\":\"headset-sim\", close_code, …} at the end.\n"
      "Exit 3 when the server closed the connection with a protocol code (4001 token,\n"
      "4002 version, 4003 control), 4 when it could not connect, 6 when the\n"
      "registration was rejected or timed out, 7 when --wait-for-robot ran out.\n\nOptions:\n"
      "  --connect URL          ws://HOST:PORT or wss://HOST:PORT\n"
      "  --token-file FILE      the pairing token (or --token T)\n"
      "  --role R               control (default) or observe\n"
      "  --device NAME          the device name in hello\n"
      "  --protocol N           the protocol version to claim (default 1)\n"
      "  --track FILE           a hand track in the robot base frame (the guide format;\n"
      "                         its link fields are ignored: the zones decide)\n"
      "  --world-base x,y,z,yaw_deg  where the base stands in the world (converts the track)\n"
      "  --hand left|right      the hand that plays the track (right)\n"
      "  --wait-for-robot S     play the track once a state reports the robot link\n"
      "                         connected; give up after S seconds\n"
      "  --hold-at-end S        keep holding the last position for S seconds\n"
      "  --no-release           end without releasing the hold\n"
      "  --silent-after S       stop sending after S s (the connection stays open for\n"
      "                         --duration more seconds)\n"
      "  --duration S           stay connected S seconds after the track\n"
      "  --mesh FILE            a spatial mesh (PLY/OBJ/STL, world frame, z up) to upload\n"
      "  --chunk-triangles N    triangles per chunk (20000); --binary sends HGM1 chunks\n"
      "  --seed x,y,z,yaw_deg   the seed cube at the base guess\n"
      "  --head x,y,z           the headset's position (world), sent at 50 Hz\n"
      "  --world-reset-at S     S s after the start, send stop and world_reset (the page's\n"
      "                         answer to a reset of its reference space)\n"
      "  --head-jump-at S       S s after the start, the head pose jumps 0.5 m in 20 ms\n"
      "                         (a relocalisation the headset does not announce)\n"
      "  --register, --accept   ask for a registration and accept it when the gate passes\n"
      "  --register-timeout S   how long to wait for the result (120)\n"
      "  --quiet-state          do not print state messages\n"
      "  --fingerprint FP       trust a wss server whose certificate has this SHA-256\n"
      "  --insecure             trust any wss certificate (tests only)\n"
      "  --steady-stamps        stamp hand messages with this machine's steady clock (for\n"
      "                         serve --latency-probe)\n",
      headsetSim, 45}});

}  // namespace
}  // namespace hg::cli
