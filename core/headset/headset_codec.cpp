// Protocol v1 codec: JSON text and the binary HGM1 mesh chunk → typed messages, and the
// workstation's messages → JSON text. Every refusal names the field (core/headset/PROTOCOL.md).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "core/headset/headset_messages.hpp"

namespace hg::headset {
namespace {

using nlohmann::json;

/// Thrown inside the decoder only; decodeText() turns it into a DecodeError.
struct FieldError {
  std::string code, message;
};

[[noreturn]] void fail(const std::string& field, const std::string& what) {
  throw FieldError{"bad_field", "'" + field + "' " + what};
}

const json& member(const json& object, const char* name) {
  const auto it = object.find(name);
  if (it == object.end()) fail(name, "is missing");
  return *it;
}

double finiteNumber(const json& value, const std::string& field) {
  if (!value.is_number()) fail(field, "must be a number");
  const double x = value.get<double>();
  if (!std::isfinite(x)) fail(field, "must be finite");
  return x;
}

double number(const json& object, const char* name) {
  return finiteNumber(member(object, name), name);
}

bool boolean(const json& object, const char* name) {
  const json& value = member(object, name);
  if (!value.is_boolean()) fail(name, "must be true or false");
  return value.get<bool>();
}

std::string text(const json& object, const char* name, std::size_t max_length = 256) {
  const json& value = member(object, name);
  if (!value.is_string()) fail(name, "must be a string");
  std::string s = value.get<std::string>();
  if (s.size() > max_length) fail(name, "is longer than " + std::to_string(max_length));
  return s;
}

Eigen::Vector3d vector3(const json& value, const std::string& field) {
  if (!value.is_array() || value.size() != 3) fail(field, "must be [x, y, z]");
  return {finiteNumber(value[0], field), finiteNumber(value[1], field),
          finiteNumber(value[2], field)};
}

Pose pose(const json& object, const char* name) {
  const json& value = member(object, name);
  if (!value.is_object()) fail(name, "must be {\"p\":[x,y,z], \"q\":[x,y,z,w]}");
  Pose result;
  result.p = vector3(member(value, "p"), std::string(name) + ".p");
  const json& q = member(value, "q");
  const std::string field = std::string(name) + ".q";
  if (!q.is_array() || q.size() != 4) fail(field, "must be [x, y, z, w]");
  result.q = Eigen::Quaterniond(finiteNumber(q[3], field), finiteNumber(q[0], field),
                                finiteNumber(q[1], field), finiteNumber(q[2], field));
  const double norm = result.q.norm();
  if (std::abs(norm - 1.0) > 1e-3) fail(field, "must be a unit quaternion");
  result.q.normalize();
  return result;
}

Hello decodeHello(const json& j) {
  Hello hello;
  const json& protocol = member(j, "protocol");
  if (!protocol.is_number_integer()) fail("protocol", "must be an integer");
  hello.protocol = protocol.get<int>();
  hello.token = text(j, "token");
  if (j.contains("device")) hello.device = text(j, "device");
  if (j.contains("role")) {
    const std::string role = text(j, "role");
    if (role == "control")
      hello.role = Role::Control;
    else if (role == "observe")
      hello.role = Role::Observe;
    else
      fail("role", "must be \"control\" or \"observe\"");
  }
  return hello;
}

HandMsg decodeHand(const json& j) {
  HandMsg hand;
  hand.t = number(j, "t");
  const std::string which = text(j, "hand");
  if (which == "left")
    hand.hand = Hand::Left;
  else if (which == "right")
    hand.hand = Hand::Right;
  else
    fail("hand", "must be \"left\" or \"right\"");
  hand.tracked = boolean(j, "tracked");
  hand.hold = boolean(j, "hold");
  if (hand.tracked || j.contains("p")) hand.p = vector3(member(j, "p"), "p");
  if (const auto it = j.find("joints"); it != j.end() && !it->is_null()) {
    if (!it->is_array() || it->size() != kWebXrHandJoints)
      fail("joints", "must hold the 25 WebXR hand joints");
    hand.joints.reserve(kWebXrHandJoints);
    for (const json& joint : *it) hand.joints.push_back(vector3(joint, "joints[]"));
  }
  return hand;
}

template <class T>
std::vector<T> numberArray(const json& value, const std::string& field, std::size_t max_size,
                           std::size_t multiple) {
  if (!value.is_array()) fail(field, "must be an array of numbers");
  if (value.size() > max_size) fail(field, "holds more than " + std::to_string(max_size));
  if (value.size() % multiple != 0) fail(field, "must hold a multiple of 3 numbers");
  std::vector<T> out;
  out.reserve(value.size());
  for (const json& x : value) {
    if constexpr (std::is_same_v<T, float>) {
      const double v = finiteNumber(x, field);
      if (std::abs(v) > 1e6) fail(field, "holds a coordinate beyond 1000 km");
      out.push_back(static_cast<float>(v));
    } else {
      if (!x.is_number_unsigned() && !(x.is_number_integer() && x.get<std::int64_t>() >= 0))
        fail(field, "must hold non-negative integers");
      const std::uint64_t i = x.get<std::uint64_t>();
      if (i > 0xffffffffULL) fail(field, "holds an index beyond 2^32");
      out.push_back(static_cast<T>(i));
    }
  }
  return out;
}

/// Every index must name a vertex of its own chunk.
void checkIndices(const MeshChunk& chunk) {
  const std::size_t vertex_count = chunk.vertices.size() / 3;
  for (std::size_t i = 0; i < chunk.indices.size(); ++i)
    if (chunk.indices[i] >= vertex_count)
      fail("indices", "[" + std::to_string(i) + "] = " + std::to_string(chunk.indices[i]) +
                          " names no vertex (the chunk has " + std::to_string(vertex_count) + ")");
}

MeshChunk decodeMesh(const json& j, const DecodeLimits& limits) {
  MeshChunk chunk;
  const json& id = member(j, "id");
  if (!id.is_number_unsigned() && !(id.is_number_integer() && id.get<std::int64_t>() >= 0))
    fail("id", "must be a non-negative integer");
  if (id.get<std::uint64_t>() > 0xffffffffULL) fail("id", "must fit in 32 bits");
  chunk.id = static_cast<std::uint32_t>(id.get<std::uint64_t>());
  chunk.vertices =
      numberArray<float>(member(j, "vertices"), "vertices", 3 * limits.max_chunk_vertices, 3);
  chunk.indices =
      numberArray<std::uint32_t>(member(j, "indices"), "indices", limits.max_chunk_indices, 3);
  checkIndices(chunk);
  return chunk;
}

Message decodeObject(const json& j, const std::string& type, std::size_t size,
                     const DecodeLimits& limits) {
  if (type != "mesh" && size > limits.max_text_bytes)
    throw FieldError{"too_large", "a '" + type + "' message may hold at most " +
                                      std::to_string(limits.max_text_bytes) + " bytes"};
  if (type == "hello") return decodeHello(j);
  if (type == "hand") return decodeHand(j);
  if (type == "head") return HeadMsg{number(j, "t"), pose(j, "pose")};
  if (type == "seed") return SeedMsg{pose(j, "pose")};
  if (type == "mode") {
    const std::string mode = text(j, "mode");
    if (mode == "push_pull") return ModeMsg{Mode::PushPull};
    if (mode == "drag") return ModeMsg{Mode::Drag};
    fail("mode", "must be \"push_pull\" or \"drag\"");
  }
  if (type == "drag") return DragMsg{number(j, "t"), boolean(j, "hold"), pose(j, "pose")};
  if (type == "mesh") return decodeMesh(j, limits);
  if (type == "mesh_done") {
    if (!j.contains("purpose")) return MeshDone{};
    const std::string purpose = text(j, "purpose");
    if (purpose == "register") return MeshDone{false};
    if (purpose == "drift") return MeshDone{true};
    fail("purpose", "must be \"register\" or \"drift\"");
  }
  if (type == "register") return RegisterRequest{};
  if (type == "accept_registration") return AcceptRegistration{};
  if (type == "stop") return StopRequest{};
  if (type == "world_reset") return WorldReset{};
  throw FieldError{"unknown_type", "unknown message type '" + type.substr(0, 64) + "'"};
}

std::uint32_t readU32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

json poseJson(const Pose& pose) {
  return {{"p", {pose.p.x(), pose.p.y(), pose.p.z()}},
          {"q", {pose.q.x(), pose.q.y(), pose.q.z(), pose.q.w()}}};
}

const Eigen::Matrix3d& yUpToZUp() {
  static const Eigen::Matrix3d C = (Eigen::Matrix3d() << 1, 0, 0, 0, 0, -1, 0, 1, 0).finished();
  return C;
}

/// The deepest array/object nesting outside strings, stopping once past `limit` (protocol v1
/// nests at most 4 deep; refusing deep input before parsing keeps a hostile 16 MiB of '['
/// from costing the parser and the destructor anything).
int nestingDepth(std::string_view text, int limit) {
  int depth = 0, deepest = 0;
  bool in_string = false, escaped = false;
  for (const char c : text) {
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    if (c == '[' || c == '{') deepest = std::max(deepest, ++depth);
    if (c == ']' || c == '}') --depth;
    if (deepest > limit) break;
  }
  return deepest;
}

constexpr int kMaxNesting = 8;

}  // namespace

Decoded decodeText(std::string_view message, const DecodeLimits& limits) {
  if (message.size() > limits.max_mesh_bytes)
    return DecodeError{"too_large", "a message may hold at most " +
                                        std::to_string(limits.max_mesh_bytes) + " bytes"};
  if (nestingDepth(message, kMaxNesting) > kMaxNesting)
    return DecodeError{"malformed",
                       "the message nests deeper than " + std::to_string(kMaxNesting) + " levels"};
  const json j = json::parse(message, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return DecodeError{"malformed", "the message is not valid JSON"};
  if (!j.is_object()) return DecodeError{"malformed", "the message must be a JSON object"};
  const auto type = j.find("type");
  if (type == j.end() || !type->is_string())
    return DecodeError{"malformed", "the message has no \"type\" string"};
  try {
    return decodeObject(j, type->get<std::string>(), message.size(), limits);
  } catch (const FieldError& e) {
    return DecodeError{e.code, e.message};
  } catch (const json::exception& e) {
    return DecodeError{"bad_field", e.what()};
  }
}

Decoded decodeBinary(std::span<const std::uint8_t> bytes, const DecodeLimits& limits) {
  constexpr std::size_t kHeader = 16;
  if (bytes.size() > limits.max_mesh_bytes)
    return DecodeError{"too_large", "a mesh chunk may hold at most " +
                                        std::to_string(limits.max_mesh_bytes) + " bytes"};
  if (bytes.size() < kHeader || std::memcmp(bytes.data(), "HGM1", 4) != 0)
    return DecodeError{"malformed", "a binary message must be an HGM1 mesh chunk"};
  MeshChunk chunk;
  chunk.id = readU32(bytes.data() + 4);
  const std::uint64_t vertex_count = readU32(bytes.data() + 8);
  const std::uint64_t index_count = readU32(bytes.data() + 12);
  if (vertex_count > limits.max_chunk_vertices)
    return DecodeError{"too_large", "the HGM1 chunk claims " + std::to_string(vertex_count) +
                                        " vertices (at most " +
                                        std::to_string(limits.max_chunk_vertices) + ")"};
  if (index_count > limits.max_chunk_indices || index_count % 3 != 0)
    return DecodeError{"bad_field", "the HGM1 chunk's index count " + std::to_string(index_count) +
                                        " must be a multiple of 3 within the limit"};
  const std::uint64_t expected = kHeader + vertex_count * 12 + index_count * 4;
  if (bytes.size() != expected)
    return DecodeError{"malformed", "the HGM1 chunk holds " + std::to_string(bytes.size()) +
                                        " bytes; its header announces " + std::to_string(expected)};
  chunk.vertices.resize(vertex_count * 3);
  const std::uint8_t* p = bytes.data() + kHeader;
  for (std::size_t i = 0; i < chunk.vertices.size(); ++i, p += 4) {
    const std::uint32_t raw = readU32(p);
    float value;
    std::memcpy(&value, &raw, 4);
    if (!std::isfinite(value) || std::abs(value) > 1e6f)
      return DecodeError{"bad_field", "HGM1 vertex coordinate " + std::to_string(i) +
                                          " is not finite or beyond 1000 km"};
    chunk.vertices[i] = value;
  }
  chunk.indices.resize(index_count);
  for (std::size_t i = 0; i < chunk.indices.size(); ++i, p += 4) chunk.indices[i] = readU32(p);
  try {
    checkIndices(chunk);
  } catch (const FieldError& e) {
    return DecodeError{e.code, "HGM1 " + e.message};
  }
  return Message{std::move(chunk)};
}

const char* typeName(const Message& message) {
  static constexpr const char* kNames[] = {
      "hello", "hand",       "head",      "seed",     "mode",
      "drag",  "mesh",       "mesh_done", "register", "accept_registration",
      "stop",  "world_reset"};
  return kNames[message.index()];
}

Eigen::Vector3d headsetToWorld(const Eigen::Vector3d& p) { return {p.x(), -p.z(), p.y()}; }
Eigen::Vector3d worldToHeadset(const Eigen::Vector3d& p) { return {p.x(), p.z(), -p.y()}; }

Eigen::Isometry3d headsetToWorld(const Pose& pose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = yUpToZUp() * pose.q.toRotationMatrix();
  T.translation() = headsetToWorld(pose.p);
  return T;
}

Pose worldToHeadset(const Eigen::Isometry3d& T_world_object) {
  Pose pose;
  pose.p = worldToHeadset(Eigen::Vector3d(T_world_object.translation()));
  pose.q = Eigen::Quaterniond(yUpToZUp().transpose() * T_world_object.rotation()).normalized();
  return pose;
}

std::string encodeWelcome(Role role, const RobotDescription& robot,
                          const std::optional<Eigen::Isometry3d>& T_world_base,
                          const std::string& fingerprint) {
  json joints = json::array();
  for (std::size_t i = 0; i < robot.joint_names.size(); ++i)
    joints.push_back(
        {{"name", robot.joint_names[i]}, {"lower", robot.lower[i]}, {"upper", robot.upper[i]}});
  json j = {{"type", "welcome"},
            {"protocol", kProtocolVersion},
            {"role", role == Role::Control ? "control" : "observe"},
            {"robot",
             {{"name", robot.name},
              {"joints", joints},
              {"urdf", robot.urdf},
              {"mesh_base_url", robot.mesh_base_url}}},
            {"T_world_base", T_world_base ? poseJson(worldToHeadset(*T_world_base)) : json()},
            {"hand_timeout_s", robot.hand_timeout_s}};
  if (!fingerprint.empty()) j["fingerprint"] = fingerprint;
  return j.dump();
}

std::string encodeState(const StateUpdate& s) {
  json j = {{"type", "state"},
            {"t", s.t},
            {"q", s.q},
            {"q_cmd", s.q_cmd},
            {"held_link", s.held_link ? json(*s.held_link) : json()},
            {"mode", s.mode == Mode::PushPull ? "push_pull" : "drag"},
            {"motion", s.motion},
            {"robot_link", s.robot_link},
            {"controller", s.controller ? json(*s.controller) : json()},
            {"tcp_speed_mps", s.tcp_speed_mps},
            {"tcp_cap_mps", s.tcp_cap_mps},
            {"referenced", s.referenced},
            {"placement", s.placement}};
  if (s.stop_reason) j["stop_reason"] = *s.stop_reason;
  if (s.drift_mm) j["drift_mm"] = *s.drift_mm;
  if (s.drift_deg) j["drift_deg"] = *s.drift_deg;
  return j.dump();
}

std::string encodeRegistration(const RegistrationUpdate& u) {
  json j = {{"type", "registration"}, {"status", u.status}, {"progress", u.progress}};
  if (u.T_world_base) {
    j["T_world_base"] = poseJson(worldToHeadset(*u.T_world_base));
    j["rms_mm"] = u.rms_mm;
    j["fitness"] = u.fitness;
    j["bound_mm"] = u.bound_mm;
    j["bound_deg"] = u.bound_deg;
    j["gate"] = u.gate;
  }
  if (!u.message.empty()) j["message"] = u.message;
  if (!u.advice.empty()) j["advice"] = u.advice;
  if (u.drift_mm) j["drift_mm"] = *u.drift_mm;
  if (u.drift_deg) j["drift_deg"] = *u.drift_deg;
  return j.dump();
}

std::string encodeError(std::string_view code, std::string_view message) {
  return json({{"type", "error"}, {"code", code}, {"message", message}})
      .dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace hg::headset
