// Protocol v1 codec: every message decodes to its fields, every defect gets its exact message,
// binary chunks are bounded by their header before anything is allocated, and the y-up → z-up
// conversion is the one PROTOCOL.md pins.
#include <gtest/gtest.h>

#include <cstring>
#include <nlohmann/json.hpp>
#include <random>

#include "core/headset/headset_messages.hpp"

namespace hg::headset {
namespace {

template <class T>
T decoded(const std::string& text) {
  const Decoded d = decodeText(text);
  if (const auto* e = std::get_if<DecodeError>(&d)) {
    ADD_FAILURE() << text << " → " << e->code << ": " << e->message;
    return T{};
  }
  const Message& m = std::get<Message>(d);
  EXPECT_TRUE(std::holds_alternative<T>(m)) << typeName(m);
  return std::holds_alternative<T>(m) ? std::get<T>(m) : T{};
}

DecodeError error(const std::string& text, const DecodeLimits& limits = {}) {
  const Decoded d = decodeText(text, limits);
  EXPECT_TRUE(std::holds_alternative<DecodeError>(d)) << text;
  return std::holds_alternative<DecodeError>(d) ? std::get<DecodeError>(d) : DecodeError{};
}

std::vector<std::uint8_t> hgm1(std::uint32_t id, const std::vector<float>& v,
                               const std::vector<std::uint32_t>& idx,
                               std::optional<std::uint32_t> claimed_vertices = {}) {
  std::vector<std::uint8_t> out = {'H', 'G', 'M', '1'};
  auto u32 = [&out](std::uint32_t x) {
    for (int b = 0; b < 4; ++b) out.push_back(static_cast<std::uint8_t>(x >> (8 * b)));
  };
  u32(id);
  u32(claimed_vertices.value_or(static_cast<std::uint32_t>(v.size() / 3)));
  u32(static_cast<std::uint32_t>(idx.size()));
  for (float f : v) {
    std::uint32_t raw;
    std::memcpy(&raw, &f, 4);
    u32(raw);
  }
  for (auto i : idx) u32(i);
  return out;
}

TEST(HeadsetCodec, DecodesHello) {
  const Hello h = decoded<Hello>(
      R"({"type":"hello","protocol":1,"token":"abc","device":"Quest 3","role":"observe"})");
  EXPECT_EQ(h.protocol, 1);
  EXPECT_EQ(h.token, "abc");
  EXPECT_EQ(h.device, "Quest 3");
  EXPECT_EQ(h.role, Role::Observe);
  EXPECT_EQ(decoded<Hello>(R"({"type":"hello","protocol":2,"token":""})").role, Role::Control);
}

TEST(HeadsetCodec, DecodesHandWithAndWithoutJoints) {
  const HandMsg h = decoded<HandMsg>(
      R"({"type":"hand","t":1.5,"hand":"left","tracked":true,"hold":true,"p":[0.1,1.2,-0.3]})");
  EXPECT_EQ(h.t, 1.5);
  EXPECT_EQ(h.hand, Hand::Left);
  EXPECT_TRUE(h.tracked && h.hold);
  EXPECT_EQ(h.p, Eigen::Vector3d(0.1, 1.2, -0.3));
  EXPECT_TRUE(h.joints.empty());
  nlohmann::json j = {{"type", "hand"},  {"t", 0},        {"hand", "right"},
                      {"tracked", true}, {"hold", false}, {"p", {0, 0, 0}}};
  for (int i = 0; i < 25; ++i) j["joints"].push_back({i, 0, 0});
  EXPECT_EQ(decoded<HandMsg>(j.dump()).joints.size(), 25u);
  EXPECT_EQ(decoded<HandMsg>(R"({"type":"hand","t":0,"hand":"right","tracked":false,"hold":false})")
                .tracked,
            false);
}

TEST(HeadsetCodec, DecodesPosesModesAndCommands) {
  const SeedMsg s = decoded<SeedMsg>(
      R"({"type":"seed","pose":{"p":[1,2,3],"q":[0,0.7071067811865476,0,0.7071067811865476]}})");
  EXPECT_NEAR(s.pose.q.norm(), 1.0, 1e-15);
  EXPECT_NEAR(s.pose.q.y(), std::sqrt(0.5), 1e-15);
  EXPECT_EQ(decoded<ModeMsg>(R"({"type":"mode","mode":"drag"})").mode, Mode::Drag);
  EXPECT_TRUE(
      decoded<DragMsg>(R"({"type":"drag","t":2,"hold":true,"pose":{"p":[0,0,0],"q":[0,0,0,1]}})")
          .hold);
  decoded<HeadMsg>(R"({"type":"head","t":0,"pose":{"p":[0,1.6,0],"q":[0,0,0,1]}})");
  decoded<MeshDone>(R"({"type":"mesh_done"})");
  decoded<RegisterRequest>(R"({"type":"register"})");
  decoded<AcceptRegistration>(R"({"type":"accept_registration"})");
  decoded<StopRequest>(R"({"type":"stop"})");
  const MeshChunk m = decoded<MeshChunk>(
      R"({"type":"mesh","id":7,"vertices":[0,0,0,1,0,0,0,1,0],"indices":[0,1,2]})");
  EXPECT_EQ(m.id, 7u);
  EXPECT_EQ(m.vertices.size(), 9u);
  EXPECT_EQ(m.indices, (std::vector<std::uint32_t>{0, 1, 2}));
}

TEST(HeadsetCodec, NamesEveryDefect) {
  EXPECT_EQ(error("{nope").message, "the message is not valid JSON");
  EXPECT_EQ(error("[1,2]").message, "the message must be a JSON object");
  EXPECT_EQ(error(std::string(100000, '[')).message, "the message nests deeper than 8 levels");
  EXPECT_EQ(error(R"({"type":"hand","p":[[[[[[[[[1]]]]]]]]]})").message,
            "the message nests deeper than 8 levels");
  // Brackets inside strings are text, not nesting.
  EXPECT_EQ(decoded<Hello>(R"({"type":"hello","protocol":1,"token":"[[[[[[[[[[[[\"]"})").token,
            "[[[[[[[[[[[[\"]");
  EXPECT_EQ(error(R"({"t":1})").message, "the message has no \"type\" string");
  EXPECT_EQ(error(R"({"type":"teleport"})").code, "unknown_type");
  EXPECT_EQ(error(R"({"type":"teleport"})").message, "unknown message type 'teleport'");
  EXPECT_EQ(error(R"({"type":"hello","token":"x"})").message, "'protocol' is missing");
  EXPECT_EQ(error(R"({"type":"hello","protocol":1.5,"token":"x"})").message,
            "'protocol' must be an integer");
  EXPECT_EQ(error(R"({"type":"hello","protocol":1,"token":"x","role":"boss"})").message,
            "'role' must be \"control\" or \"observe\"");
  EXPECT_EQ(
      error(R"({"type":"hand","t":0,"hand":"right","tracked":true,"hold":1,"p":[0,0,0]})").message,
      "'hold' must be true or false");
  EXPECT_EQ(
      error(R"({"type":"hand","t":0,"hand":"right","tracked":true,"hold":true,"p":[0,0]})").message,
      "'p' must be [x, y, z]");
  EXPECT_EQ(
      error(R"({"type":"hand","t":0,"hand":"right","tracked":true,"hold":true,"p":[0,"a",0]})")
          .message,
      "'p' must be a number");
  EXPECT_EQ(
      error(
          R"({"type":"hand","t":0,"hand":"right","tracked":true,"hold":true,"p":[0,0,0],"joints":[[0,0,0]]})")
          .message,
      "'joints' must hold the 25 WebXR hand joints");
  EXPECT_EQ(error(R"({"type":"seed","pose":{"p":[0,0,0],"q":[0,0,0,2]}})").message,
            "'pose.q' must be a unit quaternion");
  EXPECT_EQ(error(R"({"type":"mode","mode":"fly"})").message,
            "'mode' must be \"push_pull\" or \"drag\"");
  EXPECT_EQ(error(R"({"type":"mesh","id":1,"vertices":[0,0,0,1,0,0],"indices":[0,1,2]})").message,
            "'indices' [2] = 2 names no vertex (the chunk has 2)");
  EXPECT_EQ(error(R"({"type":"mesh","id":1,"vertices":[0,0,0,1],"indices":[]})").message,
            "'vertices' must hold a multiple of 3 numbers");
  EXPECT_EQ(error(R"({"type":"mesh","id":-1,"vertices":[],"indices":[]})").message,
            "'id' must be a non-negative integer");
  // JSON has no infinity; an overflowing literal is refused either way.
  const DecodeError overflow =
      error(R"({"type":"hand","t":1e999,"hand":"right","tracked":false,"hold":false})");
  EXPECT_TRUE(overflow.code == "malformed" || overflow.message == "'t' must be finite")
      << overflow.message;
}

TEST(HeadsetCodec, LimitsSizesPerType) {
  DecodeLimits limits;
  limits.max_text_bytes = 100;
  const std::string padded =
      R"({"type":"hello","protocol":1,"token":")" + std::string(120, 'x') + R"("})";
  const DecodeError e = error(padded, limits);
  EXPECT_EQ(e.code, "too_large");
  EXPECT_EQ(e.message, "a 'hello' message may hold at most 100 bytes");
  // A mesh chunk may be larger than other messages.
  nlohmann::json mesh = {{"type", "mesh"}, {"id", 1}, {"indices", nlohmann::json::array()}};
  mesh["vertices"] = std::vector<double>(300, 0.5);
  EXPECT_TRUE(std::holds_alternative<Message>(decodeText(mesh.dump(), limits)));
}

TEST(HeadsetCodec, DecodesBinaryChunksAndBoundsThemByTheHeader) {
  const auto good = hgm1(3, {0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2});
  const Decoded d = decodeBinary(good);
  ASSERT_TRUE(std::holds_alternative<Message>(d));
  const MeshChunk& m = std::get<MeshChunk>(std::get<Message>(d));
  EXPECT_EQ(m.id, 3u);
  EXPECT_EQ(m.vertices[3], 1.0f);
  // A 16-byte message claiming 2^32 − 1 vertices is refused before any allocation.
  const auto huge = hgm1(1, {}, {}, 0xffffffffu);
  const auto e = std::get<DecodeError>(decodeBinary(huge));
  EXPECT_EQ(e.code, "too_large");
  EXPECT_EQ(e.message, "the HGM1 chunk claims 4294967295 vertices (at most 1000000)");
  auto truncated = good;
  truncated.pop_back();
  EXPECT_EQ(std::get<DecodeError>(decodeBinary(truncated)).message,
            "the HGM1 chunk holds 63 bytes; its header announces 64");
  EXPECT_EQ(std::get<DecodeError>(decodeBinary(std::vector<std::uint8_t>{'H', 'G'})).message,
            "a binary message must be an HGM1 mesh chunk");
  const auto bad_index = hgm1(1, {0, 0, 0}, {0, 0, 5});
  EXPECT_EQ(std::get<DecodeError>(decodeBinary(bad_index)).message,
            "HGM1 'indices' [2] = 5 names no vertex (the chunk has 1)");
  const auto nan = hgm1(1, {0, std::numeric_limits<float>::quiet_NaN(), 0}, {});
  EXPECT_EQ(std::get<DecodeError>(decodeBinary(nan)).message,
            "HGM1 vertex coordinate 1 is not finite or beyond 1000 km");
}

TEST(HeadsetCodec, RandomBytesNeverCrashOrDecodeSilently) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255), length(0, 200);
  int decoded_count = 0;
  for (int i = 0; i < 20000; ++i) {
    std::string text(static_cast<std::size_t>(length(rng)), '\0');
    for (char& c : text) c = static_cast<char>(byte(rng));
    if (i % 2) text = R"({"type":"hand",)" + text;
    const Decoded d = decodeText(text);
    if (std::holds_alternative<Message>(d)) ++decoded_count;
    std::vector<std::uint8_t> bytes(text.begin(), text.end());
    decodeBinary(bytes);
  }
  EXPECT_EQ(decoded_count, 0);
}

TEST(HeadsetFrames, YUpBecomesZUp) {
  EXPECT_EQ(headsetToWorld(Eigen::Vector3d(1, 2, 3)), Eigen::Vector3d(1, -3, 2));
  EXPECT_EQ(worldToHeadset(headsetToWorld(Eigen::Vector3d(1, 2, 3))), Eigen::Vector3d(1, 2, 3));
  // Up is up, and the headset's forward (−z) is the world's +y.
  EXPECT_EQ(headsetToWorld(Eigen::Vector3d(0, 1, 0)), Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(headsetToWorld(Eigen::Vector3d(0, 0, -1)), Eigen::Vector3d(0, 1, 0));
  // Object poses: positions convert, the object's own axes stay its own.
  Pose p;
  p.p = {0.5, 1.0, -2.0};
  p.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()));
  const Eigen::Isometry3d T = headsetToWorld(p);
  const Eigen::Vector3d local(0.1, 0.2, 0.3);
  EXPECT_LT((T * local - headsetToWorld(Eigen::Vector3d(p.p + p.q * local))).norm(), 1e-15);
  const Pose back = worldToHeadset(T);
  EXPECT_LT((back.p - p.p).norm(), 1e-15);
  EXPECT_LT(back.q.angularDistance(p.q), 1e-12);
}

TEST(HeadsetCodec, EncodesTheWorkstationsMessages) {
  RobotDescription robot{"kr5", {"a1"}, {-1}, {1}, "<robot/>", "http://h/robot/meshes"};
  const auto welcome = nlohmann::json::parse(
      encodeWelcome(Role::Control, robot, Eigen::Isometry3d::Identity(), "AB:CD"));
  EXPECT_EQ(welcome["type"], "welcome");
  EXPECT_EQ(welcome["protocol"], 1);
  EXPECT_EQ(welcome["robot"]["joints"][0]["name"], "a1");
  EXPECT_EQ(welcome["fingerprint"], "AB:CD");
  // The identity base in the z-up world is a +90° turn about x in the y-up headset frame...
  // inverted: Cᵀ, so the URDF's z axis points up (headset +y).
  const auto q = welcome["T_world_base"]["q"];
  const Eigen::Quaterniond rotation(q[3], q[0], q[1], q[2]);
  EXPECT_LT((rotation * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  EXPECT_TRUE(
      nlohmann::json::parse(encodeWelcome(Role::Observe, robot, std::nullopt, ""))["T_world_base"]
          .is_null());
  StateUpdate s;
  s.q = {1, 2};
  s.motion = "moving";
  const auto state = nlohmann::json::parse(encodeState(s));
  EXPECT_EQ(state["motion"], "moving");
  EXPECT_TRUE(state["held_link"].is_null());
  EXPECT_EQ(nlohmann::json::parse(encodeError("bad_field", "x"))["code"], "bad_field");
}

}  // namespace
}  // namespace hg::headset
