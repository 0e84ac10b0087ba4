#pragma once
/// The headset side of a session, transport-free: pairing, roles, the hand/drag/mode/stop
/// messages into the Session, the spatial-mesh upload, registration, and the state stream out
/// (core/headset/PROTOCOL.md). The WebSocket server (server/) feeds it every message and
/// sends what takeOutgoing() returns; tests drive it directly.
///
/// Operator protection: the head and the hands that do not guide of one headset's wearer go to
/// SessionGuard::trackOperator() (the controlling headset's, else the first paired one that sends
/// head poses), so the robot stops short of them (PROTOCOL.md, "Operator protection").
///
/// Rules it adds to the Session's: hello first (else 4001), the token (4001), protocol 1 (4002),
/// one controlling headset (4003, or connect as observer), limits on message size, hand-message
/// rate, mesh totals and connections per address. Every refusal is an `error` message with its
/// reason, counted; a malformed message never moves the robot or closes the connection.
///
/// Threading: the owner thread of the Session calls everything. Registration runs on its own
/// worker (BackgroundRegistration), the drift check of an accepted registration on another
/// (BackgroundDriftCheck); tick() collects both.

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/result.hpp"
#include "core/headset/headset_messages.hpp"
#include "core/headset/robot_assets.hpp"
#include "core/link/latency_histogram.hpp"
#include "core/model/triangle_mesh.hpp"
#include "core/registration/drift_check.hpp"
#include "core/registration/robot_registration.hpp"
#include "core/session/background_drift_check.hpp"
#include "core/session/background_registration.hpp"
#include "core/session/session.hpp"

namespace hg::headset {

using ConnectionId = std::uint64_t;

/// WebSocket close codes of protocol v1.
enum CloseCode : int {
  kCloseWrongToken = 4001,
  kCloseUnsupportedVersion = 4002,
  kCloseControlRefused = 4003,
  /// The workstation switched to another robot: the headset reconnects and its new `welcome`
  /// describes that robot (WebSocket's "going away", as when the workstation stops serving).
  kCloseRobotChanged = 1001,
  kCloseTooLarge = 1009
};

struct HubLimits {
  DecodeLimits decode;
  std::size_t max_connections_per_address = 4;
  double input_rate_hz = 240.0;               ///< hand + head + drag messages per second, sustained
  double input_burst = 60.0;                  ///< … and in a burst
  std::size_t max_mesh_vertices = 4'000'000;  ///< one upload, all chunks
  std::size_t max_mesh_bytes = 256u * 1024 * 1024;  ///< one upload, all chunks as received
  std::size_t max_head_poses = 2000;                ///< kept for the registration's viewpoints
};

struct HubSettings {
  std::string token;
  HubLimits limits;
  RegistrationSettings registration;
  /// The drift watch's bound for an accepted registration (`mesh_done` with purpose "drift").
  DriftSettings drift;
  std::string fingerprint;  ///< the TLS certificate's SHA-256, shown on the headset; "" on ws://
  ModelLoadSettings model_load;  ///< to re-read the URDF for the robot description
  /// The latency probe. Hand → mailbox: the headsets stamp `t` with this machine's steady clock
  /// (headset-sim --steady-stamps), and `now − t` when a hand message hands its target to the
  /// link's mailbox is the socket, the event loop and guidance. End to end: the hub stamps each
  /// hand message when it receives it, and the link (a CyclicLink) stamps again at its first
  /// command that target changed, the RSI answer (core/link/target_latency_probe.hpp).
  bool probe_latency = false;
};

/// Something to send: a text message, then (when close_code ≠ 0) closing the connection.
struct Outgoing {
  ConnectionId to = 0;
  std::string text;
  int close_code = 0;
  std::string close_reason;
};

struct ConnectionInfo {
  ConnectionId id = 0;
  std::string address, device;
  bool paired = false;
  Role role = Role::Observe;
  bool controller = false;
  Mode mode = Mode::PushPull;
  std::optional<Eigen::Vector3d> left_hand, right_hand;  ///< world frame, last tracked
  std::optional<Eigen::Isometry3d> head;                 ///< world frame, last received
};

struct HubCounters {
  std::uint64_t messages = 0;
  std::uint64_t malformed = 0;  ///< messages that did not decode
  std::uint64_t refused = 0;    ///< decoded but refused (role, order, rules, limits)
  std::uint64_t rate_limited = 0;
  std::uint64_t pairing_failures = 0;  ///< wrong token, old version, refused control
  std::uint64_t connections_refused = 0;
  std::uint64_t world_resets = 0;  ///< `world_reset` messages and head jumps
  std::uint64_t drift_checks = 0;  ///< drift checks completed
};

class HeadsetHub {
 public:
  /// The session must outlive the hub.
  HeadsetHub(Session& session, HubSettings settings);
  ~HeadsetHub();

  /// A new connection from `address`; `base_url` is how the headset reached us
  /// ("http://host:port"), for the robot's mesh URLs. A Refused error says why it is refused.
  Result<ConnectionId> open(const std::string& address, const std::string& base_url);
  void receiveText(ConnectionId id, std::string_view text);
  void receiveBinary(ConnectionId id, std::span<const std::uint8_t> bytes);
  /// The transport refused an oversized message (it closes with 1009); counted.
  void receivedTooLarge(ConnectionId id);
  /// The connection is gone (closed by either side): a controlling headset's hold stops.
  void closed(ConnectionId id);

  /// Collects a finished registration and streams its progress. Call at the state rate.
  void tick();
  /// Queues one `state` message to every paired connection.
  void broadcastState();
  /// The driver passes on the session's events (it owns takeEvents()).
  void noteEvents(const std::vector<SessionEvent>& events);
  std::vector<Outgoing> takeOutgoing();

  std::vector<ConnectionInfo> connections() const;
  std::optional<ConnectionId> controller() const;
  const HubCounters& counters() const { return m_counters; }
  /// Hand message (sender's steady stamp) → target posted to the link's mailbox, µs
  /// (probe_latency). The end-to-end figure is the link's (CyclicLink::latencyProbe()).
  const LatencyHistogram& handToMailboxLatency() const { return m_hand_to_mailbox; }
  /// The last completed mesh upload (world frame, z up), for the GUI and tests.
  const std::optional<TriangleMesh>& uploadedMesh() const { return m_uploaded; }
  /// The last registration result (done, rejected or accepted): the last run, which is not the
  /// placement. What an accept made of it, with its date, is the session's
  /// (PlacementKeeper::current()); a later run that is not accepted changes only this.
  const std::optional<RegistrationResult>& lastRegistration() const { return m_last_result; }
  /// The robot's URDF with mesh URLs below `base_url` + "/robot/meshes" (cached per base).
  const RobotAssets& assets(const std::string& base_url);

 private:
  /// The robot the session drives now, after a Session::switchRobot(): the workers built for
  /// the old one are cancelled, its kinematic workspace and assets dropped.
  const SessionRobot& robot();
  struct Connection {
    ConnectionInfo info;
    std::string base_url;
    bool closing = false;  ///< a close was queued: nothing more is accepted
    double tokens = 0.0, last_refill_s = 0.0;
    std::optional<Hand> guiding_hand;  ///< the hand whose hold guides, while it holds
    std::string last_refusal;
    double last_refusal_s = -1e9;
    std::optional<std::pair<double, Eigen::Vector3d>> last_head;  ///< sender's t, world position
    double head_arrival_s = -1e9;  ///< the session's clock at the last head message
    // The mesh upload in progress.
    std::map<std::uint32_t, TriangleMesh> mesh_parts;
    std::size_t mesh_vertices = 0, mesh_bytes = 0;
  };

  void handle(Connection& c, Message&& message);
  void handleHello(Connection& c, const Hello& hello);
  void handleHand(Connection& c, const HandMsg& hand);
  void guideWithHand(Connection& c, const HandMsg& hand, const Eigen::Vector3d& p_world);
  /// Whether `c`'s wearer is the operator the session protects.
  bool protects(const Connection& c) const;
  /// Hands `c`'s `side` hand to the session as an obstacle, or withdraws it while it guides.
  void trackOperatorHand(const Connection& c, Hand side);
  /// The protected wearer leaves: their head and hands leave the collision world.
  void untrackOperator();
  void handleDrag(Connection& c, const DragMsg& drag);
  void handleMesh(Connection& c, MeshChunk&& chunk, std::size_t bytes);
  void handleMeshDone(Connection& c, const MeshDone& done);
  /// Starts the pending drift check when none runs; collects a finished one.
  void tickDriftCheck();
  /// The uploaded spatial mesh (m_uploaded, set) as a scan.
  Scan uploadedScan() const;
  /// The registration settings with the headset's position while it scanned, unless the
  /// session's meshes were uploaded from places more than 1 m apart.
  RegistrationSettings scanSettings() const;
  void handleRegister(Connection& c);
  void handleAccept(Connection& c);
  bool admitInput(Connection& c);
  /// How far and fast the head moved when faster than a person can (kHeadJump_m within
  /// kHeadJump_s), else nullopt.
  std::optional<std::string> headJump(Connection& c, const HeadMsg& head);
  void worldReset(const std::string& why);
  bool requireControl(Connection& c, const char* what);
  void refuse(Connection& c, std::string_view code, const std::string& message);
  void send(ConnectionId to, std::string text);
  void sendAll(const std::string& text);
  void close(ConnectionId to, int code, const std::string& reason);
  InputId inputOf(const Connection& c) const { return {InputKind::Headset, c.info.id}; }

  Session& m_session;
  HubSettings m_settings;
  std::map<ConnectionId, Connection> m_connections;
  ConnectionId m_next_id = 1;
  std::optional<ConnectionId> m_controller;
  std::vector<Outgoing> m_outgoing;
  HubCounters m_counters;
  std::shared_ptr<const SessionRobot> m_robot;  ///< what m_data, m_assets and the workers are for
  std::map<std::string, RobotAssets> m_assets;
  KinematicData m_data;

  std::optional<Eigen::Isometry3d> m_seed;  ///< T_world_seed
  std::deque<Eigen::Vector3d> m_heads;      ///< head positions, world frame
  std::optional<TriangleMesh> m_uploaded;
  std::map<std::uint32_t, TriangleMesh> m_uploaded_parts;  ///< m_uploaded by chunk id
  std::vector<Eigen::Vector3d> m_upload_heads;  ///< the mean head position at each upload for
                                                ///< register, world frame
  BackgroundDriftCheck m_drift;
  bool m_drift_pending = false;          ///< a drift upload waits for the worker
  std::uint64_t m_drift_generation = 0;  ///< the placement the running check judges
  BackgroundRegistration m_registration;
  double m_last_progress_sent = -1.0;
  std::optional<RegistrationResult> m_last_result;
  std::optional<std::string> m_stop_reason;
  LatencyHistogram m_hand_to_mailbox;
  double m_received_s = 0.0;  ///< steady clock when the message being handled arrived (probe)
};

/// The registration guess from a seed cube pose: its position is the base origin and its local
/// +z axis, projected on the floor, points out of the robot's front (the paper's cube).
Eigen::Isometry3d guessFromSeed(const Eigen::Isometry3d& T_world_seed);

}  // namespace hg::headset
