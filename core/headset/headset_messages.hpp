#pragma once
/// Headset protocol, version 1: the typed messages and their codec (core/headset/PROTOCOL.md).
/// Free of any transport, so the codec is tested and fuzzed headless; the WebSocket server
/// (server/) hands it every message it receives.
///
/// Frames: positions arrive in the headset's world frame as WebXR/OpenXR give them (right-handed,
/// y up, metres). decode*() keeps them as received; headsetToWorld() converts them once, at the
/// boundary, into HandGuide's z-up world frame.

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace hg::headset {

inline constexpr int kProtocolVersion = 1;
inline constexpr int kWebXrHandJoints = 25;

/// A pose {"p":[x,y,z], "q":[x,y,z,w]}: an object's local frame in the sender's world frame.
struct Pose {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
};

enum class Role { Control, Observe };
enum class Hand { Left, Right };
enum class Mode { PushPull, Drag };

struct Hello {
  int protocol = 0;
  std::string token, device;
  Role role = Role::Control;
};
struct HandMsg {
  double t = 0.0;
  Hand hand = Hand::Right;
  bool tracked = false, hold = false;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  ///< the guidance point (pinch point)
  std::vector<Eigen::Vector3d> joints;          ///< empty or the 25 WebXR joints (display only)
};
struct HeadMsg {
  double t = 0.0;
  Pose pose;
};
struct SeedMsg {
  Pose pose;
};
struct ModeMsg {
  Mode mode = Mode::PushPull;
};
struct DragMsg {
  double t = 0.0;
  bool hold = false;
  Pose pose;
};
/// One chunk of the spatial mesh: xyz per vertex, three indices per triangle.
struct MeshChunk {
  std::uint32_t id = 0;
  std::vector<float> vertices;
  std::vector<std::uint32_t> indices;
};
/// Ends an upload. `drift_check` (`"purpose":"drift"`): the re-upload of the meshes that changed
/// since, for the drift watch of the accepted registration; else the mesh `register` uses.
struct MeshDone {
  bool drift_check = false;
};
struct RegisterRequest {};
struct AcceptRegistration {};
struct StopRequest {};
/// The headset's reference space was reset or its tracking was lost and regained.
struct WorldReset {};

using Message =
    std::variant<Hello, HandMsg, HeadMsg, SeedMsg, ModeMsg, DragMsg, MeshChunk, MeshDone,
                 RegisterRequest, AcceptRegistration, StopRequest, WorldReset>;

/// Why a message was refused: `code` for programs, `message` for people (names the field).
struct DecodeError {
  std::string code;  ///< "malformed", "unknown_type", "bad_field", "too_large"
  std::string message;
};

struct DecodeLimits {
  std::size_t max_text_bytes = 64 * 1024;         ///< any text message but a mesh chunk
  std::size_t max_mesh_bytes = 16 * 1024 * 1024;  ///< one mesh chunk, text or binary
  std::size_t max_chunk_vertices = 1'000'000;     ///< per chunk
  std::size_t max_chunk_indices = 3 * 2'000'000;  ///< per chunk
};

using Decoded = std::variant<Message, DecodeError>;

/// Decodes one text message. Never throws; every problem is a DecodeError naming the field.
Decoded decodeText(std::string_view text, const DecodeLimits& limits = {});
/// Decodes one binary message ("HGM1" mesh chunk, little-endian). Never throws.
Decoded decodeBinary(std::span<const std::uint8_t> bytes, const DecodeLimits& limits = {});

/// The message's "type" as on the wire ("hello", "hand", ...).
const char* typeName(const Message& message);

// --- Frames -----------------------------------------------------------------------------------

/// y-up headset coordinates → z-up world: (x, y, z) = (x_h, −z_h, y_h), a rotation of +90° about
/// x (PROTOCOL.md "Frames", applied once at the boundary).
Eigen::Vector3d headsetToWorld(const Eigen::Vector3d& p_headset);
Eigen::Vector3d worldToHeadset(const Eigen::Vector3d& p_world);
/// An object pose: the world axes change, the object's local axes stay its own
/// (T_world_object = C · T_headset_object).
Eigen::Isometry3d headsetToWorld(const Pose& pose);
Pose worldToHeadset(const Eigen::Isometry3d& T_world_object);

// --- Workstation → headset --------------------------------------------------------------------

struct RobotDescription {
  std::string name;
  std::vector<std::string> joint_names;
  std::vector<double> lower, upper;
  std::string urdf;  ///< mesh URIs rewritten to URLs on this server
  std::string mesh_base_url;
  double hand_timeout_s = 0.1;  ///< the deadman: silence while holding that stops the robot
};

std::string encodeWelcome(Role role, const RobotDescription& robot,
                          const std::optional<Eigen::Isometry3d>& T_world_base,
                          const std::string& fingerprint);

struct StateUpdate {
  double t = 0.0;
  std::vector<double> q, q_cmd;
  std::optional<std::string> held_link;
  Mode mode = Mode::PushPull;
  std::string motion;                     ///< "idle" | "moving" | "stopping" | "fault"
  std::string robot_link;                 ///< "connected", "lost", ...
  std::optional<std::string> controller;  ///< the controlling input, for observers
  double tcp_speed_mps = 0.0, tcp_cap_mps = 0.0;
  bool referenced = false;  ///< the robot has a place in the headset's world (any but "none")
  std::string placement = "none";          ///< placementName(): none, accepted, manual, unverified
  std::optional<std::string> stop_reason;  ///< the last stop's reason, while stopping
  std::optional<double> drift_mm, drift_deg;  ///< the last drift check, since the placement
};
std::string encodeState(const StateUpdate& state);

struct RegistrationUpdate {
  std::string status;  ///< "running" | "done" | "accepted" | "rejected"
  double progress = 0.0;
  std::optional<Eigen::Isometry3d> T_world_base;
  double rms_mm = 0.0, fitness = 0.0;
  double bound_mm = 0.0, bound_deg = 0.0;  ///< the result's 95 % error bound (0: none)
  std::string gate;                        ///< "accepted" or the gate's reason
  std::string message;                     ///< a failure's explanation
  std::string advice;  ///< a rejection's second view: which side of the robot to scan as well
  std::optional<double> drift_mm, drift_deg;  ///< a drift check's figure (status "stale")
};
std::string encodeRegistration(const RegistrationUpdate& update);

std::string encodeError(std::string_view code, std::string_view message);

}  // namespace hg::headset
