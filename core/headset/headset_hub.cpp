#include "core/headset/headset_hub.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/headset/pairing_token.hpp"
#include "core/link/cyclic_link.hpp"
#include "core/session/link_factory.hpp"

namespace hg::headset {
namespace {

constexpr double kRefusalRepeatS = 1.0;  ///< the same refusal is repeated at most once a second

/// The registration settings with the headset's viewpoint: the mean of the head positions.
Eigen::Vector3d meanOf(const std::deque<Eigen::Vector3d>& heads) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : heads) mean += p;
  return mean / static_cast<double>(heads.size());
}

RegistrationSettings seenFrom(RegistrationSettings settings,
                              const std::deque<Eigen::Vector3d>& heads) {
  if (heads.empty()) return settings;
  settings.head_world = meanOf(heads);
  return settings;
}

/// The robot's joints now: measured when the link reports them, else the guidance targets.
JointVector robotJointsNow(const Session& session) {
  RobotState state;
  return session.link().robotState(state) ? state.position : session.guidance().joints();
}

}  // namespace

Eigen::Isometry3d guessFromSeed(const Eigen::Isometry3d& T_world_seed) {
  const Eigen::Vector3d front = T_world_seed.linear().col(2);
  const double yaw =
      std::hypot(front.x(), front.y()) > 1e-6 ? std::atan2(front.y(), front.x()) : 0.0;
  return seedPose(T_world_seed.translation(), yaw);
}

HeadsetHub::HeadsetHub(Session& session, HubSettings settings)
    : m_session(session),
      m_settings(std::move(settings)),
      m_robot(session.robot().shared_from_this()),
      m_data(m_robot->kinematics()) {}

const SessionRobot& HeadsetHub::robot() {
  if (m_robot.get() == &m_session.robot()) return *m_robot;
  m_registration.cancel();  // its models are the old robot's
  m_drift.cancel();
  m_drift_pending = false;
  m_robot = m_session.robot().shared_from_this();
  m_data = KinematicData(m_robot->kinematics());
  m_assets.clear();
  // A paired headset shows the old robot (its joints, URDF and meshes came with its welcome):
  // it reconnects for the new one.
  std::vector<ConnectionId> paired;
  for (const auto& [id, c] : m_connections)
    if (c.info.paired) paired.push_back(id);
  for (const ConnectionId id : paired)
    close(id, kCloseRobotChanged,
          "the workstation switched to the robot " + m_robot->model().name +
              ": reconnect for its model");
  return *m_robot;
}

HeadsetHub::~HeadsetHub() {
  m_registration.cancel();
  m_drift.cancel();
  if (m_controller)
    m_session.control().releaseControl({InputKind::Headset, *m_controller},
                                       StopReason::ConnectionLost);
}

// --- Connections ------------------------------------------------------------------------------

Result<ConnectionId> HeadsetHub::open(const std::string& address, const std::string& base_url) {
  const auto same_address =
      std::count_if(m_connections.begin(), m_connections.end(),
                    [&](const auto& c) { return c.second.info.address == address; });
  if (static_cast<std::size_t>(same_address) >= m_settings.limits.max_connections_per_address) {
    ++m_counters.connections_refused;
    return fail(ErrorKind::Refused, "",
                "too many connections from " + address + " (at most " +
                    std::to_string(m_settings.limits.max_connections_per_address) + ")");
  }
  Connection c;
  c.info.id = m_next_id++;
  c.info.address = address;
  c.base_url = base_url;
  c.tokens = m_settings.limits.input_burst;
  c.last_refill_s = sessionNow_s(m_session);
  const ConnectionId id = c.info.id;
  m_connections.emplace(id, std::move(c));
  return id;
}

void HeadsetHub::closed(ConnectionId id) {
  const auto it = m_connections.find(id);
  if (it == m_connections.end()) return;
  if (protects(it->second)) untrackOperator();
  if (m_controller == id) {
    m_session.release(inputOf(it->second), StopReason::ConnectionLost);
    m_session.control().releaseControl(inputOf(it->second), StopReason::ConnectionLost);
    m_controller.reset();
  }
  m_connections.erase(it);
}

void HeadsetHub::receivedTooLarge(ConnectionId id) {
  ++m_counters.malformed;
  (void)id;
}

void HeadsetHub::receiveText(ConnectionId id, std::string_view text) {
  if (m_settings.probe_latency) m_received_s = TargetLatencyProbe::nowSeconds();
  const auto it = m_connections.find(id);
  if (it == m_connections.end() || it->second.closing) return;
  ++m_counters.messages;
  Decoded decoded = decodeText(text, m_settings.limits.decode);
  if (auto* error = std::get_if<DecodeError>(&decoded)) {
    ++m_counters.malformed;
    if (!it->second.info.paired) {
      close(id, kCloseWrongToken, "the first message must be a valid hello: " + error->message);
      return;
    }
    send(id, encodeError(error->code, error->message));
    return;
  }
  Message& message = std::get<Message>(decoded);
  if (auto* chunk = std::get_if<MeshChunk>(&message)) {
    if (it->second.info.paired) {
      handleMesh(it->second, std::move(*chunk), text.size());
      return;
    }
  }
  handle(it->second, std::move(message));
}

void HeadsetHub::receiveBinary(ConnectionId id, std::span<const std::uint8_t> bytes) {
  const auto it = m_connections.find(id);
  if (it == m_connections.end() || it->second.closing) return;
  ++m_counters.messages;
  if (!it->second.info.paired) {
    ++m_counters.pairing_failures;
    close(id, kCloseWrongToken, "the first message must be hello");
    return;
  }
  Decoded decoded = decodeBinary(bytes, m_settings.limits.decode);
  if (auto* error = std::get_if<DecodeError>(&decoded)) {
    ++m_counters.malformed;
    send(id, encodeError(error->code, error->message));
    return;
  }
  handleMesh(it->second, std::get<MeshChunk>(std::move(std::get<Message>(decoded))), bytes.size());
}

void HeadsetHub::handle(Connection& c, Message&& message) {
  if (auto* hello = std::get_if<Hello>(&message)) {
    handleHello(c, *hello);
    return;
  }
  if (!c.info.paired) {
    ++m_counters.pairing_failures;
    close(c.info.id, kCloseWrongToken, "the first message must be hello with the token");
    return;
  }
  std::visit(
      [&](auto& m) {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, HandMsg>) {
          handleHand(c, m);
        } else if constexpr (std::is_same_v<T, HeadMsg>) {
          if (!admitInput(c)) return;
          if (const auto jump = headJump(c, m)) worldReset(*jump);
          c.info.head = headsetToWorld(m.pose);
          c.head_arrival_s = sessionNow_s(m_session);
          if (protects(c))
            m_session.guard().trackOperator(OperatorPart::Head, c.info.head->translation());
          m_heads.push_back(c.info.head->translation());
          if (m_heads.size() > m_settings.limits.max_head_poses) m_heads.pop_front();
        } else if constexpr (std::is_same_v<T, SeedMsg>) {
          if (requireControl(c, "place the seed")) m_seed = headsetToWorld(m.pose);
        } else if constexpr (std::is_same_v<T, ModeMsg>) {
          if (!requireControl(c, "change the mode")) return;
          // Switching modes ends a hold in progress (smooth stop); control stays.
          if (m.mode != c.info.mode && m_session.control().holding())
            m_session.release(inputOf(c), StopReason::Released);
          c.info.mode = m.mode;
          c.guiding_hand.reset();
        } else if constexpr (std::is_same_v<T, DragMsg>) {
          handleDrag(c, m);
        } else if constexpr (std::is_same_v<T, MeshDone>) {
          handleMeshDone(c, m);
        } else if constexpr (std::is_same_v<T, RegisterRequest>) {
          handleRegister(c);
        } else if constexpr (std::is_same_v<T, AcceptRegistration>) {
          handleAccept(c);
        } else if constexpr (std::is_same_v<T, WorldReset>) {
          worldReset("the headset " + c.info.device + " reported a reset of its world frame");
        } else if constexpr (std::is_same_v<T, StopRequest>) {
          // Any paired headset may stop the robot, observers included: Stop is always allowed.
          m_session.stop(StopReason::StopCommand);
        } else if constexpr (std::is_same_v<T, Hello>) {
          refuse(c, "refused", "hello was already received");
        }
      },
      message);
}

void HeadsetHub::handleHello(Connection& c, const Hello& hello) {
  if (c.info.paired) {
    refuse(c, "refused", "hello was already received");
    return;
  }
  if (!tokensEqual(hello.token, m_settings.token)) {
    ++m_counters.pairing_failures;
    close(c.info.id, kCloseWrongToken, "wrong or missing pairing token");
    return;
  }
  if (hello.protocol != kProtocolVersion) {
    ++m_counters.pairing_failures;
    close(c.info.id, kCloseUnsupportedVersion,
          "unsupported protocol version " + std::to_string(hello.protocol) +
              "; this workstation speaks version " + std::to_string(kProtocolVersion));
    return;
  }
  if (hello.role == Role::Control) {
    const Result<void> acquired =
        m_controller ? fail(ErrorKind::Refused, "", "another headset controls the robot")
                     : m_session.control().acquireControl(inputOf(c), /*persistent=*/true);
    if (!acquired) {
      ++m_counters.pairing_failures;
      close(c.info.id, kCloseControlRefused,
            acquired.error().text() + "; connect with role \"observe\"");
      return;
    }
    m_controller = c.info.id;
    c.info.controller = true;
  }
  c.info.paired = true;
  c.info.role = hello.role;
  c.info.device = hello.device.substr(0, 128);
  const KinematicModel& kin = m_session.robot().kinematics();
  const RobotAssets& robot_assets = assets(c.base_url);
  RobotDescription robot;
  robot.name = kin.robot_name;
  robot.joint_names = kin.joint_names;
  robot.lower.assign(kin.lower.data(), kin.lower.data() + kin.dof());
  robot.upper.assign(kin.upper.data(), kin.upper.data() + kin.dof());
  robot.urdf = robot_assets.urdf;
  robot.mesh_base_url = c.base_url + "/robot/meshes";
  robot.hand_timeout_s = m_session.settings().hand_timeout_s;
  std::optional<Eigen::Isometry3d> T;
  if (m_session.placement().kind() != Placement::None) T = m_session.placement().T_world_base();
  send(c.info.id, encodeWelcome(hello.role, robot, T, m_settings.fingerprint));
}

bool HeadsetHub::admitInput(Connection& c) {
  // Token bucket: input_rate_hz sustained, input_burst at once.
  const double now = sessionNow_s(m_session);
  c.tokens = std::min(m_settings.limits.input_burst,
                      c.tokens + (now - c.last_refill_s) * m_settings.limits.input_rate_hz);
  c.last_refill_s = now;
  if (c.tokens < 1.0) {
    ++m_counters.rate_limited;
    refuse(c, "rate_limited",
           "more than " + std::to_string(static_cast<int>(m_settings.limits.input_rate_hz)) +
               " hand, head and drag messages per second; the excess is dropped");
    return false;
  }
  c.tokens -= 1.0;
  return true;
}

bool HeadsetHub::requireControl(Connection& c, const char* what) {
  if (m_controller == c.info.id) return true;
  refuse(c, "not_controller",
         std::string("an observer cannot ") + what + "; connect with role \"control\"");
  return false;
}

void HeadsetHub::handleHand(Connection& c, const HandMsg& hand) {
  if (!admitInput(c)) return;
  const Eigen::Vector3d p_world = headsetToWorld(hand.p);
  auto& shown = hand.hand == Hand::Left ? c.info.left_hand : c.info.right_hand;
  if (hand.tracked)
    shown = p_world;
  else
    shown.reset();
  guideWithHand(c, hand, p_world);
  trackOperatorHand(c, hand.hand);
}

void HeadsetHub::guideWithHand(Connection& c, const HandMsg& hand, const Eigen::Vector3d& p_world) {
  if (m_controller != c.info.id || c.info.mode != Mode::PushPull) return;  // display only
  // The hand that took hold guides until it lets go; the other hand is shown only.
  if (c.guiding_hand && *c.guiding_hand != hand.hand) return;
  if (!hand.tracked) {
    if (c.guiding_hand) m_session.release(inputOf(c), StopReason::TrackingLost);
    c.guiding_hand.reset();
    return;
  }
  if (!c.guiding_hand && !hand.hold) return;
  const HandFrame frame{hand.t, p_world, hand.hold, -1};
  // The probe: the target this frame posts (if any) answers the message's arrival.
  const auto* probed =
      m_settings.probe_latency ? dynamic_cast<const CyclicLink*>(m_session.link().get()) : nullptr;
  if (probed) probed->latencyProbe().stampNext(m_received_s);
  const SessionInput result = m_session.handFrameInWorld(inputOf(c), frame);
  if (probed) probed->latencyProbe().take();  // no target posted: the stamp is void
  if (m_settings.probe_latency && result.guidance.moved)
    m_hand_to_mailbox.record(1e6 * (sessionNow_s(m_session) - hand.t));
  c.guiding_hand = hand.hold ? std::optional<Hand>(hand.hand) : std::nullopt;
  if (result.refused) refuse(c, "refused", result.why);
}

bool HeadsetHub::protects(const Connection& c) const {
  if (!c.info.paired) return false;
  if (m_controller) return *m_controller == c.info.id;
  // No headset controls (a replay, the desktop, a track): the first paired headset whose head
  // is tracked (connections are ordered by id).
  const double now = sessionNow_s(m_session);
  const double stale_s = m_session.settings().operator_protection.stale_s;
  for (const auto& [id, other] : m_connections)
    if (other.info.paired && now - other.head_arrival_s <= stale_s) return id == c.info.id;
  return true;
}

void HeadsetHub::trackOperatorHand(const Connection& c, Hand side) {
  if (!protects(c)) return;
  const auto part = [](Hand h) {
    return h == Hand::Left ? OperatorPart::LeftHand : OperatorPart::RightHand;
  };
  const auto& shown = side == Hand::Left ? c.info.left_hand : c.info.right_hand;
  // A controlling headset's hands are its input: the hand that does not guide while the other
  // holds is an obstacle, the guiding one and both between holds (the robot rests) are not.
  const bool controls = m_controller == c.info.id;
  const bool obstacle = !controls || (c.guiding_hand && *c.guiding_hand != side);
  m_session.guard().trackOperator(part(side), obstacle ? shown : std::nullopt);
  if (controls && !c.guiding_hand)
    m_session.guard().trackOperator(part(side == Hand::Left ? Hand::Right : Hand::Left),
                                    std::nullopt);
}

void HeadsetHub::untrackOperator() {
  for (OperatorPart part : {OperatorPart::Head, OperatorPart::LeftHand, OperatorPart::RightHand})
    m_session.guard().trackOperator(part, std::nullopt);
}

void HeadsetHub::handleDrag(Connection& c, const DragMsg& drag) {
  if (!admitInput(c)) return;
  if (!requireControl(c, "drag the end effector")) return;
  if (c.info.mode != Mode::Drag) {
    refuse(c, "refused", "drag messages need mode \"drag\"");
    return;
  }
  const SessionDrag result =
      m_session.dragInWorld(inputOf(c), headsetToWorld(drag.pose), drag.hold);
  if (result.refused) refuse(c, "refused", result.why);
}

// --- The spatial mesh and registration --------------------------------------------------------

void HeadsetHub::handleMesh(Connection& c, MeshChunk&& chunk, std::size_t bytes) {
  if (!requireControl(c, "upload the spatial mesh")) return;
  const std::size_t vertices = chunk.vertices.size() / 3;
  const HubLimits& limits = m_settings.limits;
  if (c.mesh_vertices + vertices > limits.max_mesh_vertices ||
      c.mesh_bytes + bytes > limits.max_mesh_bytes) {
    refuse(c, "too_large",
           "the spatial mesh upload exceeds " + std::to_string(limits.max_mesh_vertices) +
               " vertices or " + std::to_string(limits.max_mesh_bytes) +
               " bytes; this chunk was dropped");
    return;
  }
  c.mesh_vertices += vertices;
  c.mesh_bytes += bytes;
  TriangleMesh& part = c.mesh_parts[chunk.id];
  const auto offset = static_cast<std::uint32_t>(part.vertices.size());
  for (std::size_t i = 0; i < vertices; ++i)
    part.vertices.push_back(
        headsetToWorld(Eigen::Vector3d(chunk.vertices[3 * i], chunk.vertices[3 * i + 1],
                                       chunk.vertices[3 * i + 2]))
            .cast<float>());
  for (std::size_t i = 0; i + 2 < chunk.indices.size(); i += 3)
    part.triangles.emplace_back(offset + chunk.indices[i], offset + chunk.indices[i + 1],
                                offset + chunk.indices[i + 2]);
}

void HeadsetHub::handleMeshDone(Connection& c, const MeshDone& done) {
  if (!requireControl(c, "upload the spatial mesh")) return;
  std::map<std::uint32_t, TriangleMesh> parts;
  parts.swap(c.mesh_parts);
  c.mesh_vertices = c.mesh_bytes = 0;
  if (done.drift_check && m_session.placement().kind() != Placement::Registered) {
    refuse(c, "refused",
           "a drift check (mesh_done purpose \"drift\") needs an accepted registration");
    return;
  }
  const bool empty = std::all_of(parts.begin(), parts.end(),
                                 [](const auto& part) { return part.second.triangles.empty(); });
  if (empty) {
    refuse(c, "empty_mesh", "mesh_done ended an upload without triangles");
    return;
  }
  // Either upload replaces the parts with its ids and keeps the others: a drift upload carries
  // the meshes that changed (PROTOCOL.md, "Drift checks"); an upload for `register` from a second
  // position adds what the headset saw from there to the session's meshes until a world reset.
  for (auto& [id, part] : parts) m_uploaded_parts[id] = std::move(part);
  if (!done.drift_check && !m_heads.empty()) m_upload_heads.push_back(meanOf(m_heads));
  TriangleMesh mesh;
  for (const auto& [id, part] : m_uploaded_parts) mesh.append(part);
  m_uploaded = std::move(mesh);
  if (done.drift_check) {
    m_drift_pending = true;
    tickDriftCheck();
  }
}

void HeadsetHub::tickDriftCheck() {
  if (m_drift.running()) return;
  if (std::optional<DriftCheck> check = m_drift.takeResult()) {
    // A placement made since (a new accept, a reset) is not judged by an old check.
    if (check->status != RegistrationStatus::Cancelled &&
        m_session.placement().generation() == m_drift_generation &&
        m_session.placement().kind() == Placement::Registered) {
      ++m_counters.drift_checks;
      m_session.placement().noteDrift({check->translation_m, check->rotation_rad, check->drifted},
                                      check->summary);
      if (check->drifted) {
        RegistrationUpdate update;
        update.status = "stale";
        update.message = check->summary;
        update.drift_mm = 1000.0 * check->translation_m;
        update.drift_deg = check->rotation_rad * 180.0 / M_PI;
        sendAll(encodeRegistration(update));
      }
    }
  }
  if (!m_drift_pending || !m_uploaded) return;
  m_drift_pending = false;
  if (m_session.placement().kind() != Placement::Registered) return;
  Scan scan = uploadedScan();
  const RegistrationSettings settings = scanSettings();
  const JointVector q = robotJointsNow(m_session);
  m_drift_generation = m_session.placement().generation();
  m_drift.start(std::move(scan), robot().model(), robot().kinematics(), q,
                m_session.placement().T_world_base(), settings, m_settings.drift);
}

RegistrationSettings HeadsetHub::scanSettings() const {
  // Meshes from two sides of the robot: no one viewpoint saw them all, and the registration
  // judges what is visible from its default places instead.
  for (const Eigen::Vector3d& a : m_upload_heads)
    for (const Eigen::Vector3d& b : m_upload_heads)
      if ((a - b).norm() > 1.0) return m_settings.registration;
  return seenFrom(m_settings.registration, m_heads);
}

Scan HeadsetHub::uploadedScan() const {
  Scan scan;
  scan.file = "headset mesh";
  scan.mesh = *m_uploaded;
  return scan;
}

void HeadsetHub::handleRegister(Connection& c) {
  if (!requireControl(c, "start a registration")) return;
  if (!m_uploaded) {
    refuse(c, "no_mesh", "upload the spatial mesh (mesh … mesh_done) before register");
    return;
  }
  if (!m_seed) {
    refuse(c, "no_seed", "place the seed cube near the robot base (seed) before register");
    return;
  }
  if (m_registration.running()) {
    refuse(c, "busy", "a registration is already running");
    return;
  }
  Scan scan = uploadedScan();
  const RegistrationSettings settings = scanSettings();
  const JointVector q = robotJointsNow(m_session);
  const Eigen::Isometry3d guess = guessFromSeed(*m_seed);
  if (const Result<void> valid =
          validateRegistration(scan, robot().kinematics(), q, guess, settings);
      !valid) {
    refuse(c, "bad_registration_input", valid.error().text());
    return;
  }
  m_registration.start(std::move(scan), robot().model(), robot().kinematics(), q, guess, settings);
  m_last_progress_sent = -1.0;
  RegistrationUpdate update;
  update.status = "running";
  sendAll(encodeRegistration(update));
}

std::optional<std::string> HeadsetHub::headJump(Connection& c, const HeadMsg& head) {
  // Faster than a person moves: the headset relocalised and its origin jumped (PROTOCOL.md).
  constexpr double kHeadJump_m = 0.25, kHeadJump_s = 0.1;
  const Eigen::Vector3d p = headsetToWorld(head.pose).translation();
  const auto last = c.last_head;
  c.last_head = std::make_pair(head.t, p);
  if (!last) return std::nullopt;
  const double dt = head.t - last->first, moved = (p - last->second).norm();
  if (!(dt >= 0.0 && dt < kHeadJump_s && moved > kHeadJump_m)) return std::nullopt;
  std::ostringstream text;
  text.precision(2);
  text << "the head moved " << std::fixed << moved << " m in " << dt << " s";
  return text.str();
}

void HeadsetHub::worldReset(const std::string& why) {
  ++m_counters.world_resets;
  // The session's meshes lie in the reference space that is gone: the next register needs an
  // upload in the new one.
  m_uploaded_parts.clear();
  m_uploaded.reset();
  m_upload_heads.clear();
  const bool was_placed = m_session.placement().kind() != Placement::None;
  m_session.placement().worldReset(why);
  if (!was_placed) return;
  RegistrationUpdate update;
  update.status = "stale";
  update.message = why + ": the registration is stale; register and accept again";
  sendAll(encodeRegistration(update));
}

void HeadsetHub::handleAccept(Connection& c) {
  if (!requireControl(c, "accept a registration")) return;
  if (!m_last_result || m_last_result->status != RegistrationStatus::Ok ||
      !m_last_result->gate.accepted) {
    refuse(c, "nothing_to_accept", "no registration that passed the quality gate to accept");
    return;
  }
  m_session.placement().acceptRegistration(registeredPlacement(*m_last_result));
  const RobotPlacement& accepted = m_session.placement().current();
  RegistrationUpdate update;
  update.status = "accepted";
  update.progress = 1.0;
  update.T_world_base = accepted.T_world_base;
  update.rms_mm = accepted.figures.rms_mm;
  update.fitness = accepted.figures.fitness;
  update.bound_mm = accepted.figures.bound_mm;
  update.bound_deg = accepted.figures.bound_deg;
  update.gate = "accepted";
  sendAll(encodeRegistration(update));
}

void HeadsetHub::tick() {
  robot();  // follows a switched robot before collecting a worker's result
  tickDriftCheck();
  if (m_registration.running()) {
    const double progress = m_registration.progress();
    if (progress - m_last_progress_sent >= 0.02) {
      m_last_progress_sent = progress;
      RegistrationUpdate update;
      update.status = "running";
      update.progress = progress;
      sendAll(encodeRegistration(update));
    }
    return;
  }
  std::optional<RegistrationResult> result = m_registration.takeResult();
  if (!result) return;
  RegistrationUpdate update;
  update.progress = 1.0;
  if (result->status != RegistrationStatus::Ok) {
    update.status = "rejected";
    update.gate = result->status == RegistrationStatus::Cancelled ? "cancelled" : "invalid input";
    update.message = result->message;
  } else {
    update.status = result->gate.accepted ? "done" : "rejected";
    update.T_world_base = result->T_world_base;
    update.rms_mm = result->rms_mm;
    update.fitness = result->fitness;
    update.bound_mm = result->bound_mm;
    update.bound_deg = result->bound_deg;
    update.gate = result->gate.accepted ? "accepted" : result->gate.reason;
    update.advice = result->advice;
  }
  m_last_result = std::move(result);
  sendAll(encodeRegistration(update));
}

// --- State out --------------------------------------------------------------------------------

void HeadsetHub::noteEvents(const std::vector<SessionEvent>& events) {
  for (const SessionEvent& e : events) {
    if (e.kind == SessionEvent::Kind::Stopped) m_stop_reason = stopReasonName(e.reason);
    if (e.kind == SessionEvent::Kind::ControlAcquired) m_stop_reason.reset();
  }
}

void HeadsetHub::broadcastState() {
  const KinematicModel& kin = robot().kinematics();
  StateUpdate s;
  s.t = sessionNow_s(m_session);
  RobotState robot;
  const JointVector& targets = m_session.guidance().joints();
  const bool has_state = m_session.link().robotState(robot) && robot.position.size() == kin.dof();
  const JointVector q = has_state ? robot.position : targets;
  s.q.assign(q.data(), q.data() + q.size());
  s.q_cmd.assign(targets.data(), targets.data() + targets.size());
  const int held = m_session.guidance().heldFrame();
  if (held >= 0 && m_session.control().holding()) s.held_link = kin.link_names[held];
  s.mode = Mode::PushPull;
  if (m_controller) s.mode = m_connections.at(*m_controller).info.mode;
  const MotionState motion = m_session.link().motionState();
  s.motion = motionStateName(motion);
  s.robot_link = linkStateName(m_session.link().robotLinkState());
  if (const auto who = m_session.control().controller()) s.controller = who->name();
  if (has_state && robot.velocity.size() == kin.dof()) {
    forwardKinematics(kin, m_data, robot.position);
    computeJacobian(kin, m_data);
    s.tcp_speed_mps = (m_data.jacobian.topRows<3>() * robot.velocity).norm();
  }
  s.tcp_cap_mps = m_session.link().tcpSpeedCap();
  s.referenced = m_session.placement().kind() != Placement::None;
  s.placement = placementName(m_session.placement().kind());
  if (motion == MotionState::Stopping) s.stop_reason = m_stop_reason;
  if (const auto& drift = m_session.placement().lastDrift()) {
    s.drift_mm = 1000.0 * drift->translation_m;
    s.drift_deg = drift->rotation_rad * 180.0 / M_PI;
  }
  const std::string text = encodeState(s);
  for (const auto& [id, c] : m_connections)
    if (c.info.paired) send(id, text);
}

std::vector<Outgoing> HeadsetHub::takeOutgoing() {
  std::vector<Outgoing> out;
  out.swap(m_outgoing);
  return out;
}

std::vector<ConnectionInfo> HeadsetHub::connections() const {
  std::vector<ConnectionInfo> out;
  for (const auto& [id, c] : m_connections) out.push_back(c.info);
  return out;
}

std::optional<ConnectionId> HeadsetHub::controller() const { return m_controller; }

const RobotAssets& HeadsetHub::assets(const std::string& base_url) {
  robot();  // the assets are of the robot the session drives now
  auto it = m_assets.find(base_url);
  if (it == m_assets.end()) {
    if (m_assets.size() > 16) m_assets.clear();  // a bounded cache of host names
    it = m_assets
             .emplace(base_url, buildRobotAssets(robot().model(), robot().modelFile(),
                                                 m_settings.model_load, base_url + "/robot/meshes"))
             .first;
  }
  return it->second;
}

// --- Sending ----------------------------------------------------------------------------------

void HeadsetHub::refuse(Connection& c, std::string_view code, const std::string& message) {
  ++m_counters.refused;
  const double now = sessionNow_s(m_session);
  if (message == c.last_refusal && now - c.last_refusal_s < kRefusalRepeatS) return;
  c.last_refusal = message;
  c.last_refusal_s = now;
  send(c.info.id, encodeError(code, message));
}

void HeadsetHub::send(ConnectionId to, std::string text) {
  m_outgoing.push_back(Outgoing{to, std::move(text), 0, {}});
}

void HeadsetHub::sendAll(const std::string& text) {
  for (const auto& [id, c] : m_connections)
    if (c.info.paired) send(id, text);
}

void HeadsetHub::close(ConnectionId to, int code, const std::string& reason) {
  m_outgoing.push_back(
      Outgoing{to,
               encodeError(code == kCloseControlRefused       ? "control_refused"
                           : code == kCloseUnsupportedVersion ? "unsupported_version"
                           : code == kCloseRobotChanged       ? "robot_changed"
                                                              : "unauthorized",
                           reason),
               code, reason});
  // The transport closes it and calls closed(); until then nothing more is accepted.
  if (const auto it = m_connections.find(to); it != m_connections.end()) {
    it->second.info.paired = false;
    it->second.closing = true;
  }
}

}  // namespace hg::headset
