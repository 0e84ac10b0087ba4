// The headset hub without a transport: pairing and its close codes, roles, malformed input that
// never moves the robot, the rate limit, the mesh upload in the headset's frame, the robot
// description's mesh URLs, the state stream, lost connections, and a registration from an
// uploaded mesh against the synthetic scene's ground truth.
#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/headset/headset_hub.hpp"
#include "core/link/simulated_link.hpp"
#include "core/session/session_robot.hpp"
#include "synthetic/synthetic_scene.hpp"
#include "tests/support/error_text.hpp"
#include "tests/support/placements.hpp"
#include "tests/support/registration_truth.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/test_paths.hpp"

namespace hg::headset {
namespace {

using nlohmann::json;
constexpr double kCycle = 0.004;
const std::string kToken = "0123456789abcdef0123456789abcdef";

class Hub : public ::testing::Test {
 protected:
  void SetUp() override {
    SessionSettings settings;
    settings.model_file = test::kr5Urdf();
    settings.clock = &clock;
    session = std::make_unique<Session>(settings);
    SimulatedLinkSettings s;
    s.real_time = false;
    s.initial_joints = test::homePose();
    auto link = std::make_unique<SimulatedLink>(session->robot().kinematics(), s);
    sim = link.get();
    ASSERT_EQ(test::errorText(session->attachLink(std::move(link))), "");
    advance(0.02);
    session->link().syncGuidanceToRobot();
    HubSettings hub_settings;
    hub_settings.token = kToken;
    hub = std::make_unique<HeadsetHub>(*session, hub_settings);
  }

  void advance(double seconds) {
    for (int i = 0; i < static_cast<int>(std::lround(seconds / kCycle)); ++i) {
      clock.advance(kCycle);
      sim->step();
      session->tick();
    }
  }

  ConnectionId connect(const std::string& address = "127.0.0.1") {
    auto id = hub->open(address, "http://127.0.0.1:8765");
    EXPECT_TRUE(id);
    return *id;
  }

  ConnectionId pair(const std::string& role = "control") {
    const ConnectionId id = connect();
    send(id, {{"type", "hello"}, {"protocol", 1}, {"token", kToken}, {"role", role}});
    const auto out = hub->takeOutgoing();
    EXPECT_EQ(out.size(), 1u);
    EXPECT_EQ(json::parse(out.at(0).text)["type"], "welcome");
    return id;
  }

  void send(ConnectionId id, const json& message) { hub->receiveText(id, message.dump()); }

  /// The single message queued for `id` (and no other); a failure otherwise.
  json only(ConnectionId id) {
    const auto out = hub->takeOutgoing();
    EXPECT_EQ(out.size(), 1u);
    if (out.empty()) return {};
    EXPECT_EQ(out[0].to, id);
    last_close = out[0].close_code;
    return json::parse(out[0].text);
  }

  /// A hand message at `p_world` (z-up world), sent as the headset would (y up).
  json hand(const Eigen::Vector3d& p_world, bool hold, double t) {
    const Eigen::Vector3d p = worldToHeadset(p_world);
    return {{"type", "hand"},  {"t", t},       {"hand", "right"},
            {"tracked", true}, {"hold", hold}, {"p", {p.x(), p.y(), p.z()}}};
  }

  /// Uploads `mesh` (world frame) moved by `shift` in chunks of 5,000 triangles (or in `chunks`
  /// chunks), ids from `first_id`, the way a headset would, then mesh_done (with `purpose` unless
  /// empty). Returns the number of chunks.
  std::size_t uploadMesh(ConnectionId id, const TriangleMesh& mesh,
                         const Eigen::Vector3d& shift = Eigen::Vector3d::Zero(),
                         const std::string& purpose = "", std::size_t chunks = 0,
                         std::uint32_t first_id = 1) {
    const std::size_t per_chunk =
        chunks > 0 ? (mesh.triangles.size() + chunks - 1) / chunks : std::size_t{5000};
    std::uint32_t chunk_id = first_id;
    for (std::size_t first = 0; first < mesh.triangles.size(); first += per_chunk, ++chunk_id) {
      json vertices = json::array(), indices = json::array();
      std::map<std::uint32_t, std::uint32_t> local;
      for (std::size_t t = first; t < std::min(mesh.triangles.size(), first + per_chunk); ++t)
        for (int k = 0; k < 3; ++k) {
          auto [it, added] = local.emplace(mesh.triangles[t][k], local.size());
          if (added) {
            const Eigen::Vector3d v =
                worldToHeadset(mesh.vertices[mesh.triangles[t][k]].cast<double>() + shift);
            vertices.insert(vertices.end(), {v.x(), v.y(), v.z()});
          }
          indices.push_back(it->second);
        }
      send(id, {{"type", "mesh"}, {"id", chunk_id}, {"vertices", vertices}, {"indices", indices}});
    }
    json done = {{"type", "mesh_done"}};
    if (!purpose.empty()) done["purpose"] = purpose;
    send(id, done);
    return chunk_id - first_id;
  }

  /// Sends the seed cube `offset` (world) off `truth`, its z out of the robot's front turned by
  /// `yaw_deg`.
  void sendSeed(ConnectionId id, const Eigen::Isometry3d& truth, const Eigen::Vector3d& offset,
                double yaw_deg) {
    const double yaw = std::atan2(truth(1, 0), truth(0, 0)) + yaw_deg * M_PI / 180;
    Eigen::Isometry3d cube = Eigen::Isometry3d::Identity();
    cube.linear().col(2) = Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0);
    cube.linear().col(1) = Eigen::Vector3d::UnitZ();
    cube.linear().col(0) = cube.linear().col(1).cross(cube.linear().col(2));
    cube.translation() = truth.translation() + offset;
    const Pose seed = worldToHeadset(cube);
    send(id, {{"type", "seed"},
              {"pose",
               {{"p", {seed.p.x(), seed.p.y(), seed.p.z()}},
                {"q", {seed.q.x(), seed.q.y(), seed.q.z(), seed.q.w()}}}}});
  }

  /// Sends register and ticks the hub until the result: the registration message that ends it.
  json registerAndWait(ConnectionId id) {
    send(id, {{"type", "register"}});
    EXPECT_EQ(only(id)["status"], "running");
    json result;
    for (int i = 0; i < 60000 && result.is_null(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      hub->tick();
      for (const auto& out : hub->takeOutgoing()) {
        const json j = json::parse(out.text);
        if (j["status"] != "running") result = j;
      }
    }
    return result;
  }

  /// Ticks the hub (the robot held still meanwhile) until a drift check is done; the messages
  /// queued meanwhile.
  std::vector<json> awaitDriftCheck(std::uint64_t checks) {
    std::vector<json> out;
    for (int i = 0; i < 12000 && hub->counters().drift_checks < checks; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      hub->tick();
    }
    for (const auto& o : hub->takeOutgoing()) out.push_back(json::parse(o.text));
    return out;
  }

  /// The cell the registration tests use as a spatial mesh, the KR 5 at joints `q`.
  static SyntheticScene meshSceneAt(const Session& session, const Eigen::VectorXd& q) {
    SyntheticSceneSettings scene_settings;
    scene_settings.seed = 11;
    scene_settings.mesh = true;
    scene_settings.points = 60000;
    return makeSyntheticScene(session.robot().model(), session.robot().kinematics(), q,
                              scene_settings);
  }
  /// … with the KR 5 at home.
  static const SyntheticScene& meshScene(const Session& session) {
    static const SyntheticScene scene = meshSceneAt(session, test::homePose());
    return scene;
  }

  Eigen::Vector3d onLink3() const {
    const auto& kin = session->robot().kinematics();
    return session->guidance().kinematics().T_base_link[kin.frameIndex("link_3")] *
           Eigen::Vector3d(0.15, 0.0, 0.02);
  }

  ManualSessionClock clock;
  std::unique_ptr<Session> session;
  SimulatedLink* sim = nullptr;
  std::unique_ptr<HeadsetHub> hub;
  int last_close = 0;
};

TEST_F(Hub, PairsAndWelcomesWithTheRobotAndItsMeshUrls) {
  const ConnectionId id = connect();
  send(id, {{"type", "hello"}, {"protocol", 1}, {"token", kToken}, {"device", "Quest 3"}});
  const json welcome = only(id);
  EXPECT_EQ(last_close, 0);
  EXPECT_EQ(welcome["role"], "control");
  EXPECT_EQ(welcome["robot"]["joints"].size(), 6u);
  EXPECT_EQ(welcome["robot"]["mesh_base_url"], "http://127.0.0.1:8765/robot/meshes");
  EXPECT_TRUE(welcome["T_world_base"].is_null());
  const std::string urdf = welcome["robot"]["urdf"];
  EXPECT_EQ(urdf.find("package://"), std::string::npos);
  const auto at = urdf.find("http://127.0.0.1:8765/robot/meshes/0/");
  ASSERT_NE(at, std::string::npos);
  // Every rewritten URL names a served file, and nothing else is served.
  const RobotAssets& assets = hub->assets("http://127.0.0.1:8765");
  ASSERT_FALSE(assets.files.empty());
  EXPECT_EQ(assetFile(assets, "0/" + assets.names[0]), assets.files[0]);
  EXPECT_TRUE(assetFile(assets, "0/../../etc/passwd").empty());
  EXPECT_TRUE(assetFile(assets, std::to_string(assets.files.size()) + "/x.stl").empty());
  ASSERT_TRUE(hub->controller());
  EXPECT_EQ(hub->connections().at(0).device, "Quest 3");
}

TEST_F(Hub, RefusesAWrongTokenAnOldVersionAndASecondController) {
  const ConnectionId wrong = connect();
  send(wrong, {{"type", "hello"}, {"protocol", 1}, {"token", "guess"}});
  json e = only(wrong);
  EXPECT_EQ(last_close, kCloseWrongToken);
  EXPECT_EQ(e["code"], "unauthorized");
  hub->closed(wrong);

  const ConnectionId old = connect();
  send(old, {{"type", "hello"}, {"protocol", 0}, {"token", kToken}});
  e = only(old);
  EXPECT_EQ(last_close, kCloseUnsupportedVersion);
  EXPECT_EQ(e["message"], "unsupported protocol version 0; this workstation speaks version 1");
  hub->closed(old);

  const ConnectionId first = pair();
  const ConnectionId second = connect();
  send(second, {{"type", "hello"}, {"protocol", 1}, {"token", kToken}});
  e = only(second);
  EXPECT_EQ(last_close, kCloseControlRefused);
  EXPECT_EQ(e["message"], "another headset controls the robot; connect with role \"observe\"");
  hub->closed(second);
  // An observer is welcome beside the controller.
  pair("observe");
  EXPECT_EQ(*hub->controller(), first);
  EXPECT_EQ(hub->counters().pairing_failures, 3u);
}

TEST_F(Hub, TheFirstMessageMustBeHello) {
  const ConnectionId id = connect();
  send(id, {{"type", "stop"}});
  only(id);
  EXPECT_EQ(last_close, kCloseWrongToken);
  hub->receiveText(id, R"({"type":"hello","protocol":1,"token":")" + kToken + R"("})");
  EXPECT_TRUE(hub->takeOutgoing().empty());  // closing: nothing more is accepted
}

TEST_F(Hub, MalformedMessagesAreAnsweredCountedAndMoveNothing) {
  const ConnectionId id = pair();
  const JointVector before = session->guidance().joints();
  hub->receiveText(id, "{\"type\":\"hand\",\"t\":0,\"hand\":\"right\",\"tracked\":true}");
  EXPECT_EQ(only(id)["message"], "'hold' is missing");
  EXPECT_EQ(last_close, 0);
  hub->receiveText(id, "garbage");
  EXPECT_EQ(only(id)["code"], "malformed");
  const std::vector<std::uint8_t> junk = {'H', 'G', 'M', '1', 1};
  hub->receiveBinary(id, junk);
  EXPECT_EQ(only(id)["code"], "malformed");
  EXPECT_EQ(hub->counters().malformed, 3u);
  EXPECT_EQ(session->guidance().joints(), before);
}

TEST_F(Hub, AControllingHandGuidesTheRobotLikeTheSession) {
  const ConnectionId id = pair();
  const JointVector start = session->guidance().joints();
  Eigen::Vector3d p = onLink3();
  for (int i = 0; i < 30; ++i) {
    p.z() += 0.002;
    send(id, hand(p, true, i / 60.0));
    advance(1.0 / 60.0);
  }
  EXPECT_TRUE(hub->takeOutgoing().empty());  // nothing refused
  const JointVector via_hub = session->guidance().joints();
  EXPECT_GT((via_hub - start).norm(), 1e-3);
  // The same frames straight into a fresh session's guidance give the same targets.
  SessionSettings settings;
  settings.model_file = test::kr5Urdf();
  Session reference(settings);
  reference.guidance().reset(start);
  Eigen::Vector3d r = reference.guidance()
                          .kinematics()
                          .T_base_link[reference.robot().kinematics().frameIndex("link_3")] *
                      Eigen::Vector3d(0.15, 0.0, 0.02);
  for (int i = 0; i < 30; ++i) {
    r.z() += 0.002;
    reference.handFrameInBase({InputKind::Track, 0}, {i / 60.0, r, true, -1});
  }
  EXPECT_LT((reference.guidance().joints() - via_hub).norm(), 1e-9);
  // Releasing stops the robot smoothly.
  send(id, hand(p, false, 1.0));
  EXPECT_EQ(session->link().motionState(), MotionState::Stopping);
}

TEST_F(Hub, ObserversAndTheOtherHandAreShownOnly) {
  pair();
  const ConnectionId watcher = pair("observe");
  const JointVector before = session->guidance().joints();
  Eigen::Vector3d p = onLink3();
  for (int i = 0; i < 5; ++i) {
    p.z() += 0.002;
    send(watcher, hand(p, true, i / 60.0));
  }
  EXPECT_EQ(session->guidance().joints(), before);
  const auto infos = hub->connections();
  ASSERT_EQ(infos.size(), 2u);
  ASSERT_TRUE(infos[1].right_hand);
  EXPECT_LT((*infos[1].right_hand - p).norm(), 1e-12);
  send(watcher, {{"type", "seed"}, {"pose", {{"p", {0, 0, 0}}, {"q", {0, 0, 0, 1}}}}});
  EXPECT_EQ(only(watcher)["code"], "not_controller");
}

TEST_F(Hub, ASwitchedRobotClosesEveryPairedHeadsetAndANewConnectionIsWelcomedWithIt) {
  const ConnectionId controller = pair();
  const ConnectionId watcher = pair("observe");
  SessionSettings seven;
  seven.model_file = test::dataDir() / "robots" / "seven_dof.urdf";
  seven.clock = &clock;
  const auto robot = loadSessionRobot(seven);
  ASSERT_TRUE(robot) << robot.error().text();
  ASSERT_EQ(test::errorText(session->switchRobot(*robot)), "");
  hub->tick();
  std::map<ConnectionId, Outgoing> closes;
  for (const Outgoing& out : hub->takeOutgoing())
    if (out.close_code != 0) closes[out.to] = out;
  ASSERT_EQ(closes.size(), 2u);
  for (const ConnectionId id : {controller, watcher}) {
    const Outgoing& out = closes.at(id);
    EXPECT_EQ(out.close_code, 1001);  // WebSocket's "going away": the page reconnects
    const json e = json::parse(out.text);
    EXPECT_EQ(e["code"], "robot_changed");
    EXPECT_EQ(e["message"], "the workstation switched to the robot " + (*robot)->model().name +
                                ": reconnect for its model");
    EXPECT_EQ(out.close_reason, e["message"]);
    hub->closed(id);
  }
  EXPECT_FALSE(hub->controller());
  // The reconnecting headset is welcomed with the robot the session drives now.
  const ConnectionId again = connect();
  send(again, {{"type", "hello"}, {"protocol", 1}, {"token", kToken}});
  const json welcome = only(again);
  EXPECT_EQ(last_close, 0);
  EXPECT_EQ(welcome["robot"]["name"], (*robot)->model().name);
  EXPECT_EQ(welcome["robot"]["joints"].size(), 7u);
  // Nothing more is closed once the hub follows the new robot.
  hub->tick();
  for (const Outgoing& out : hub->takeOutgoing()) EXPECT_EQ(out.close_code, 0);
}

TEST_F(Hub, ClosingTheControllingConnectionStopsTheRobot) {
  const ConnectionId id = pair();
  Eigen::Vector3d p = onLink3();
  for (int i = 0; i < 20; ++i) {
    p.z() += 0.002;
    send(id, hand(p, true, i / 60.0));
    advance(1.0 / 60.0);
  }
  session->takeEvents();
  hub->closed(id);
  bool stopped = false;
  for (const auto& e : session->takeEvents())
    stopped |= e.kind == SessionEvent::Kind::Stopped && e.reason == StopReason::ConnectionLost;
  EXPECT_TRUE(stopped);
  EXPECT_FALSE(hub->controller());
  EXPECT_FALSE(session->control().controller());
  // Another headset may now take control.
  pair();
}

TEST_F(Hub, LimitsTheInputRate) {
  const ConnectionId id = pair();
  for (int i = 0; i < 100; ++i) send(id, hand(Eigen::Vector3d(2, 2, 2), false, i * 1e-4));
  EXPECT_EQ(hub->counters().rate_limited, 40u);  // a burst of 60, then nothing refills
  const auto out = hub->takeOutgoing();
  ASSERT_EQ(out.size(), 1u);  // the refusal is said once, not 40 times
  EXPECT_EQ(json::parse(out[0].text)["code"], "rate_limited");
  advance(1.0);  // refilled
  send(id, hand(Eigen::Vector3d(2, 2, 2), false, 1.0));
  EXPECT_EQ(hub->counters().rate_limited, 40u);
}

TEST_F(Hub, LimitsConnectionsPerAddress) {
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(hub->open("10.0.0.7", "http://x"));
  EXPECT_EQ(test::errorText(hub->open("10.0.0.7", "http://x")),
            "too many connections from 10.0.0.7 (at most 4)");
  EXPECT_TRUE(hub->open("10.0.0.8", "http://x"));
}

TEST_F(Hub, AssemblesTheUploadedMeshInTheWorldFrame) {
  const ConnectionId id = pair();
  // Two chunks of one triangle each, in the headset's y-up frame.
  send(id, {{"type", "mesh"},
            {"id", 1},
            {"vertices", {0, 0, 0, 1, 0, 0, 0, 1, 0}},
            {"indices", {0, 1, 2}}});
  send(id, {{"type", "mesh"},
            {"id", 2},
            {"vertices", {0, 0, -1, 1, 0, -1, 0, 0, -2}},
            {"indices", {0, 1, 2}}});
  EXPECT_FALSE(hub->uploadedMesh());
  send(id, {{"type", "mesh_done"}});
  EXPECT_TRUE(hub->takeOutgoing().empty());
  ASSERT_TRUE(hub->uploadedMesh());
  const TriangleMesh& mesh = *hub->uploadedMesh();
  EXPECT_EQ(mesh.triangles.size(), 2u);
  EXPECT_EQ(mesh.vertices.size(), 6u);
  EXPECT_EQ(mesh.vertices[2], Eigen::Vector3f(0, 0, 1));  // y up → z up
  EXPECT_EQ(mesh.vertices[5], Eigen::Vector3f(0, 2, 0));  // −z forward → +y
  EXPECT_EQ(mesh.triangles[1], (Eigen::Matrix<std::uint32_t, 3, 1>(3, 4, 5)));
  send(id, {{"type", "mesh_done"}});
  EXPECT_EQ(only(id)["code"], "empty_mesh");
}

TEST_F(Hub, LimitsTheMeshUpload) {
  SessionSettings settings;
  HubSettings hub_settings;
  hub_settings.token = kToken;
  hub_settings.limits.max_mesh_vertices = 5;
  hub = std::make_unique<HeadsetHub>(*session, hub_settings);
  const ConnectionId id = pair();
  const json chunk = {{"type", "mesh"},
                      {"id", 1},
                      {"vertices", {0, 0, 0, 1, 0, 0, 0, 1, 0}},
                      {"indices", {0, 1, 2}}};
  send(id, chunk);
  send(id, chunk);
  const json refusal = only(id);
  EXPECT_EQ(refusal["code"], "too_large");
  send(id, {{"type", "mesh_done"}});
  EXPECT_EQ(hub->uploadedMesh()->triangles.size(), 1u);
}

TEST_F(Hub, RegisterNeedsAMeshAndASeed) {
  const ConnectionId id = pair();
  send(id, {{"type", "register"}});
  EXPECT_EQ(only(id)["code"], "no_mesh");
  send(id, {{"type", "mesh"},
            {"id", 1},
            {"vertices", {0, 0, 0, 1, 0, 0, 0, 1, 0}},
            {"indices", {0, 1, 2}}});
  send(id, {{"type", "mesh_done"}});
  send(id, {{"type", "register"}});
  EXPECT_EQ(only(id)["code"], "no_seed");
  send(id, {{"type", "accept_registration"}});
  EXPECT_EQ(only(id)["code"], "nothing_to_accept");
}

TEST_F(Hub, StreamsTheState) {
  const ConnectionId id = pair();
  pair("observe");
  hub->broadcastState();
  const auto out = hub->takeOutgoing();
  ASSERT_EQ(out.size(), 2u);
  const json state = json::parse(out[0].text);
  EXPECT_EQ(out[0].to, id);
  EXPECT_EQ(state["type"], "state");
  EXPECT_EQ(state["q"].size(), 6u);
  EXPECT_NEAR(state["q"][1].get<double>(), -M_PI / 2, 1e-6);
  EXPECT_EQ(state["motion"], "idle");
  EXPECT_EQ(state["robot_link"], "connected");
  EXPECT_EQ(state["controller"], "headset 1");
  EXPECT_EQ(state["tcp_cap_mps"], 0.25);
  EXPECT_FALSE(state["referenced"].get<bool>());
}

TEST_F(Hub, AWorldResetStopsTheRobotAndMakesThePlacementStale) {
  const ConnectionId id = pair();
  session->placement().acceptRegistration(
      test::registrationAt(Eigen::Isometry3d::Identity(), "rms 5.0 mm"));
  Eigen::Vector3d p = onLink3();
  for (int i = 0; i < 20; ++i) {
    p.z() += 0.003;
    send(id, hand(p, true, i / 60.0));
    advance(1.0 / 60.0);
  }
  ASSERT_EQ(session->link().motionState(), MotionState::Moving);
  hub->takeOutgoing();
  send(id, {{"type", "world_reset"}});
  EXPECT_EQ(session->placement().kind(), Placement::Stale);
  EXPECT_EQ(session->link().motionState(), MotionState::Stopping);
  EXPECT_FALSE(session->control().holding());
  const json update = only(id);
  EXPECT_EQ(update["type"], "registration");
  EXPECT_EQ(update["status"], "stale");
  EXPECT_EQ(hub->counters().world_resets, 1u);
  EXPECT_EQ(session->counters().world_resets, 1u);
  // The hologram stays where it was; a new accept makes the placement good again.
  EXPECT_TRUE(session->placement().T_world_base().isApprox(Eigen::Isometry3d::Identity()));
  session->placement().acceptRegistration(
      test::registrationAt(Eigen::Isometry3d::Identity(), "rms 4.0 mm"));
  EXPECT_EQ(session->placement().kind(), Placement::Registered);
}

/// A head message at `p_world` (z-up world), as the headset sends it.
json headAt(const Eigen::Vector3d& p_world, double t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = p_world;
  const Pose pose = worldToHeadset(T);
  return json{{"type", "head"},
              {"t", t},
              {"pose",
               {{"p", {pose.p.x(), pose.p.y(), pose.p.z()}},
                {"q", {pose.q.x(), pose.q.y(), pose.q.z(), pose.q.w()}}}}};
}

TEST_F(Hub, AHeadThatJumpsFasterThanAPersonMovesCountsAsAWorldReset) {
  const ConnectionId id = pair();
  session->placement().placeManually(Eigen::Isometry3d::Identity());
  send(id, headAt({0.0, 0.0, 1.6}, 0.00));
  send(id, headAt({0.2, 0.0, 1.6}, 0.05));  // a quick step: 0.2 m in 50 ms
  send(id, headAt({0.5, 0.0, 1.6}, 0.30));  // walking: 0.3 m in 250 ms
  EXPECT_EQ(session->placement().kind(), Placement::Manual);
  EXPECT_TRUE(hub->takeOutgoing().empty());
  send(id, headAt({0.9, 0.0, 1.6}, 0.32));  // 0.4 m in 20 ms: the origin moved, not the person
  EXPECT_EQ(session->placement().kind(), Placement::Stale);
  const json update = only(id);
  EXPECT_EQ(update["status"], "stale");
  EXPECT_EQ(update["message"],
            "the head moved 0.40 m in 0.02 s: the registration is stale; register and accept "
            "again");
  EXPECT_EQ(hub->counters().world_resets, 1u);
}

json handAt(const std::string& side, const Eigen::Vector3d& p_world, bool hold, double t) {
  const Eigen::Vector3d p = worldToHeadset(p_world);
  return {{"type", "hand"},  {"t", t},       {"hand", side},
          {"tracked", true}, {"hold", hold}, {"p", {p.x(), p.y(), p.z()}}};
}

TEST_F(Hub, TheOperatorsHeadAndFreeHandsReachTheSessionInTheBaseFrame) {
  const Eigen::Isometry3d T_world_base(Eigen::Translation3d(1.0, 0.0, 0.0));
  session->placement().placeManually(T_world_base);
  // An observer (a replay may run): its head, body and both hands are obstacles.
  const ConnectionId observer = pair("observe");
  send(observer, headAt({0.0, 0.5, 1.6}, 0.0));
  send(observer, handAt("left", {0.2, 0.3, 1.1}, false, 0.0));
  send(observer, handAt("right", {0.2, 0.7, 1.1}, false, 0.0));
  const OperatorObstacles& seen = session->guard().operatorObstacles();
  ASSERT_TRUE(seen.head && seen.body_top && seen.left_hand && seen.right_hand);
  EXPECT_TRUE(seen.head->isApprox(Eigen::Vector3d(-1.0, 0.5, 1.6), 1e-9));
  EXPECT_TRUE(seen.left_hand->isApprox(Eigen::Vector3d(-0.8, 0.3, 1.1), 1e-9));
  EXPECT_TRUE(seen.right_hand->isApprox(Eigen::Vector3d(-0.8, 0.7, 1.1), 1e-9));
  const OperatorProtectionSettings defaults;
  EXPECT_EQ(seen.band.stop_m, defaults.remote.stop_m);
  EXPECT_EQ(seen.band.slow_down_m, defaults.remote.slow_down_m);
  // Silent for longer than stale_s: dropped.
  advance(0.24);
  EXPECT_FALSE(session->guard().operatorObstacles().any());
  hub->closed(observer);

  // A controlling headset guides with its right hand: that hand is exempt, the left one is an
  // obstacle only while the right one holds, and the held link is exempt.
  const ConnectionId id = pair("control");
  send(id, headAt({0.0, 0.5, 1.6}, 1.0));
  send(id, handAt("left", {0.2, 0.3, 1.1}, false, 1.0));
  EXPECT_TRUE(session->guard().operatorObstacles().head);
  EXPECT_FALSE(session->guard().operatorObstacles().left_hand)
      << "between holds the hands are input";
  EXPECT_EQ(session->guard().operatorObstacles().band.stop_m, defaults.guidance.stop_m);
  send(id, hand(T_world_base * onLink3(), true, 1.0));
  advance(0.02);
  send(id, handAt("left", {0.2, 0.3, 1.1}, false, 1.02));
  EXPECT_TRUE(session->guard().operatorObstacles().left_hand);
  EXPECT_FALSE(session->guard().operatorObstacles().right_hand)
      << "the guiding hand is no obstacle";
  EXPECT_EQ(session->guard().operatorObstacles().exempt_frame,
            session->robot().kinematics().frameIndex("link_3"));
  // The connection closes: the operator leaves the collision world at once.
  hub->closed(id);
  EXPECT_FALSE(session->guard().operatorObstacles().any());
}

TEST(HeadsetSeed, TheCubesZAxisPointsOutOfTheRobotsFront) {
  // A cube whose local +z points along world +y: the robot faces +y, yaw 90°.
  Eigen::Isometry3d cube = Eigen::Isometry3d::Identity();
  cube.linear() << 1, 0, 0,  //
      0, 0, 1,               //
      0, -1, 0;              // columns: x → x, y → −z... local z → world +y
  cube.translation() = Eigen::Vector3d(1, 2, 0.1);
  const Eigen::Isometry3d guess = guessFromSeed(cube);
  EXPECT_LT((guess.translation() - Eigen::Vector3d(1, 2, 0.1)).norm(), 1e-12);
  EXPECT_LT((guess.linear().col(0) - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  EXPECT_LT((guess.linear().col(2) - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
}

TEST_F(Hub, RegistersTheRobotToAnUploadedMeshAndAcceptsIt) {
  // A synthetic cell as a spatial mesh, uploaded in chunks the way a headset would.
  const SyntheticScene& scene = meshScene(*session);
  const ConnectionId id = pair();
  uploadMesh(id, scene.mesh);
  // The seed cube 5 cm and 10° off the truth, its z out of the robot's front.
  const Eigen::Isometry3d truth = scene.T_world_base;
  const double yaw = std::atan2(truth(1, 0), truth(0, 0)) + 10 * M_PI / 180;
  Eigen::Isometry3d cube = Eigen::Isometry3d::Identity();
  cube.linear().col(2) = Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0);
  cube.linear().col(1) = Eigen::Vector3d::UnitZ();
  cube.linear().col(0) = cube.linear().col(1).cross(cube.linear().col(2));
  cube.translation() = truth.translation() + Eigen::Vector3d(0.03, -0.04, 0.0);
  const Pose seed = worldToHeadset(cube);
  send(id, {{"type", "seed"},
            {"pose",
             {{"p", {seed.p.x(), seed.p.y(), seed.p.z()}},
              {"q", {seed.q.x(), seed.q.y(), seed.q.z(), seed.q.w()}}}}});
  const Pose head = worldToHeadset(Eigen::Isometry3d(Eigen::Translation3d(scene.viewpoints[0])));
  send(id, {{"type", "head"},
            {"t", 0},
            {"pose", {{"p", {head.p.x(), head.p.y(), head.p.z()}}, {"q", {0, 0, 0, 1}}}}});
  EXPECT_TRUE(hub->takeOutgoing().empty());
  send(id, {{"type", "register"}});
  EXPECT_EQ(only(id)["status"], "running");
  json result;
  for (int i = 0; i < 60000 && result.is_null(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    hub->tick();
    for (const auto& out : hub->takeOutgoing()) {
      const json j = json::parse(out.text);
      if (j["status"] != "running") result = j;
    }
  }
  ASSERT_EQ(result["status"], "done") << result.dump();
  EXPECT_EQ(result["gate"], "accepted");
  ASSERT_TRUE(hub->lastRegistration());
  const test::PoseError error = test::poseError(truth, hub->lastRegistration()->T_world_base);
  EXPECT_LT(error.mm, 5.0);
  EXPECT_LT(error.deg, 0.5);
  // Its 95 % bound on the wire, holding the true error.
  EXPECT_EQ(result["bound_mm"].get<double>(), hub->lastRegistration()->bound_mm);
  EXPECT_EQ(result["bound_deg"].get<double>(), hub->lastRegistration()->bound_deg);
  EXPECT_GE(result["bound_mm"].get<double>(), error.mm);
  EXPECT_GE(result["bound_deg"].get<double>(), error.deg);
  // The pose on the wire is the same, in the headset's frame.
  const Pose wire{
      Eigen::Vector3d(result["T_world_base"]["p"][0], result["T_world_base"]["p"][1],
                      result["T_world_base"]["p"][2]),
      Eigen::Quaterniond(result["T_world_base"]["q"][3], result["T_world_base"]["q"][0],
                         result["T_world_base"]["q"][1], result["T_world_base"]["q"][2])};
  EXPECT_LT(test::poseError(hub->lastRegistration()->T_world_base, headsetToWorld(wire)).mm, 1e-3);
  EXPECT_EQ(session->placement().kind(), Placement::None);
  send(id, {{"type", "accept_registration"}});
  const json accepted = only(id);
  EXPECT_EQ(accepted["status"], "accepted");
  EXPECT_EQ(session->placement().kind(), Placement::Registered);
  EXPECT_LT(test::poseError(truth, session->placement().T_world_base()).mm, 5.0);
  // The accepted placement holds the run's figures, dated; the message says them.
  const RegistrationResult& run = *hub->lastRegistration();
  const RobotPlacement& placed = session->placement().current();
  EXPECT_EQ(placed.figures,
            (RegistrationFigures{run.rms_mm, run.fitness, run.bound_mm, run.bound_deg}));
  EXPECT_FALSE(placed.date_utc.empty());
  EXPECT_EQ(accepted["rms_mm"].get<double>(), run.rms_mm);
  EXPECT_EQ(accepted["fitness"].get<double>(), run.fitness);
  EXPECT_EQ(accepted["bound_mm"].get<double>(), run.bound_mm);
  EXPECT_EQ(accepted["bound_deg"].get<double>(), run.bound_deg);
  // The session keeps the bound with the placement (the collision stop adds it).
  EXPECT_DOUBLE_EQ(session->placement().bound().translation_m,
                   hub->lastRegistration()->bound_mm / 1000.0);
  EXPECT_DOUBLE_EQ(session->placement().bound().rotation_rad,
                   hub->lastRegistration()->bound_deg * M_PI / 180.0);
}

TEST_F(Hub, AMeshFromASecondPositionAddsToTheFirstAndTheyRegisterTogether) {
  // Realistic cell 3 (a fused 2–5 cm mesh) as the headset maps it from the robot's left, then
  // from its right: two uploads, each mesh under its own ids.
  auto scanned = [&](double azimuth_deg) {
    SyntheticSceneSettings settings = realisticSceneSettings(3);
    settings.view_azimuths_deg = {azimuth_deg};
    return makeSyntheticScene(session->robot().model(), session->robot().kinematics(),
                              test::homePose(), settings);
  };
  const SyntheticScene left = scanned(90.0), right = scanned(-90.0);
  ASSERT_TRUE(left.T_world_base.isApprox(right.T_world_base, 1e-12));  // one cell
  const ConnectionId id = pair();
  const std::size_t left_chunks = uploadMesh(id, left.mesh);
  sendSeed(id, left.T_world_base, Eigen::Vector3d(0.05, 0.0, 0.0), -10.0);
  const json first = registerAndWait(id);
  ASSERT_EQ(first["status"], "rejected") << first.dump();
  EXPECT_EQ(first["advice"], "the scan shows the robot's left side only: scan it from its right");

  uploadMesh(id, right.mesh, Eigen::Vector3d::Zero(), "", 0,
             static_cast<std::uint32_t>(left_chunks + 1));
  ASSERT_TRUE(hub->uploadedMesh());
  EXPECT_EQ(hub->uploadedMesh()->triangles.size(),
            left.mesh.triangles.size() + right.mesh.triangles.size());
  const json second = registerAndWait(id);
  ASSERT_EQ(second["status"], "done") << second.dump();
  EXPECT_EQ(second["gate"], "accepted");
  EXPECT_FALSE(second.contains("advice"));
  ASSERT_TRUE(hub->lastRegistration());
  // The realistic variant's tolerance: 20 mm and 2° from the truth.
  const test::PoseError error =
      test::poseError(left.T_world_base, hub->lastRegistration()->T_world_base);
  EXPECT_LT(error.mm, 20.0);
  EXPECT_LT(error.deg, 2.0);

  // A world reset leaves the meshes in a reference space that is gone.
  send(id, {{"type", "world_reset"}});
  EXPECT_FALSE(hub->uploadedMesh());
}

// The drift watch: the headset re-uploads its refined map while a registration is accepted.
class HubDrift : public Hub {
 protected:
  /// The robot registered where it stands, the map uploaded, a hold moving the forearm.
  ConnectionId acceptAndGuide() {
    const SyntheticScene& scene = meshScene(*session);
    const ConnectionId id = pair();
    chunks = uploadMesh(id, scene.mesh);
    session->placement().acceptRegistration(test::registrationAt(scene.T_world_base, "rms 5.0 mm"));
    const Eigen::Vector3d p_base = onLink3();
    Eigen::Vector3d p = scene.T_world_base * p_base;
    for (int i = 0; i < 20; ++i) {
      p.z() += 0.003;
      send(id, hand(p, true, i / 60.0));
      advance(1.0 / 60.0);
    }
    EXPECT_EQ(session->link().motionState(), MotionState::Moving);
    hub->takeOutgoing();
    return id;
  }

  /// The refined map moved by `shift`: the same cell with the robot where it stands now (the
  /// simulator is not stepped while the check runs), re-uploaded under the same chunk ids.
  void uploadMovedMap(ConnectionId id, const Eigen::Vector3d& shift) {
    RobotState state;
    ASSERT_TRUE(session->link().robotState(state));
    ASSERT_GT((state.position - test::homePose()).cwiseAbs().maxCoeff(), 0.01);  // it moved
    const SyntheticScene now = meshSceneAt(*session, state.position);
    ASSERT_TRUE(now.T_world_base.isApprox(meshScene(*session).T_world_base, 1e-12));
    ASSERT_EQ(uploadMesh(id, now.mesh, shift, "drift", chunks), chunks);
  }

  std::size_t chunks = 0;  ///< of the registration's upload
};

TEST_F(HubDrift, AMapThatMoved3cmUnderTheRobotStopsItAndMakesTheRegistrationStale) {
  const ConnectionId id = acceptAndGuide();
  uploadMovedMap(id, Eigen::Vector3d(0.03, 0.0, 0.0));
  const std::vector<json> out = awaitDriftCheck(1);
  ASSERT_EQ(hub->counters().drift_checks, 1u);
  EXPECT_EQ(session->placement().kind(), Placement::Stale);
  EXPECT_EQ(session->placement().staleCause(), StaleCause::Drift);
  EXPECT_EQ(session->link().motionState(), MotionState::Stopping);
  EXPECT_FALSE(session->control().holding());
  ASSERT_TRUE(session->placement().lastDrift());
  RecordProperty("drift_mm",
                 std::to_string(1000.0 * session->placement().lastDrift()->translation_m));
  EXPECT_NEAR(session->placement().lastDrift()->translation_m, 0.03, 0.005);
  json stale;
  for (const json& j : out)
    if (j["type"] == "registration") stale = j;
  ASSERT_EQ(stale["status"], "stale") << stale.dump();
  EXPECT_NEAR(stale["drift_mm"].get<double>(), 30.0, 5.0);
  const std::string message = stale["message"];
  EXPECT_EQ(message.rfind("the spatial map moved ", 0), 0u) << message;
  EXPECT_NE(message.find(" mm / "), std::string::npos) << message;
  EXPECT_NE(message.find("under the robot: register again"), std::string::npos) << message;
  // The state stream says so too: stopping for the drift, the placement stale, the figure.
  hub->broadcastState();
  hub->noteEvents(session->takeEvents());
  hub->broadcastState();
  const auto states = hub->takeOutgoing();
  const json state = json::parse(states.back().text);
  EXPECT_EQ(state["placement"], "stale");
  EXPECT_EQ(state["stop_reason"], "drift");
  EXPECT_NEAR(state["drift_mm"].get<double>(), 30.0, 5.0);
}

TEST_F(HubDrift, AMapThatMoved2mmIsRecordedAndTheRobotGoesOn) {
  const ConnectionId id = acceptAndGuide();
  const Eigen::Isometry3d accepted = session->placement().T_world_base();
  uploadMovedMap(id, Eigen::Vector3d(0.0, 0.002, 0.0));
  const std::vector<json> out = awaitDriftCheck(1);
  ASSERT_EQ(hub->counters().drift_checks, 1u);
  EXPECT_EQ(session->placement().kind(), Placement::Registered);
  EXPECT_TRUE(session->control().holding());
  EXPECT_TRUE(session->placement().T_world_base().isApprox(accepted));
  ASSERT_TRUE(session->placement().lastDrift());
  EXPECT_FALSE(session->placement().lastDrift()->drifted);
  RecordProperty("drift_mm",
                 std::to_string(1000.0 * session->placement().lastDrift()->translation_m));
  EXPECT_NEAR(session->placement().lastDrift()->translation_m, 0.002, 0.0015);
  for (const json& j : out) EXPECT_NE(j["type"], "registration") << j.dump();
  hub->broadcastState();
  const json state = json::parse(hub->takeOutgoing().back().text);
  EXPECT_EQ(state["placement"], "accepted");
  EXPECT_NEAR(state["drift_mm"].get<double>(), 2.0, 1.5);
}

TEST_F(HubDrift, ADriftUploadNeedsAnAcceptedRegistrationAndReplacesOnlyItsIds) {
  const SyntheticScene& scene = meshScene(*session);
  const ConnectionId id = pair();
  uploadMesh(id, scene.mesh);
  const std::size_t triangles = hub->uploadedMesh()->triangles.size();
  uploadMesh(id, scene.mesh, Eigen::Vector3d::Zero(), "drift");
  const json refused = only(id);
  EXPECT_EQ(refused["code"], "refused");
  EXPECT_EQ(refused["message"],
            "a drift check (mesh_done purpose \"drift\") needs an accepted registration");
  // One changed chunk (id 1) replaces its part; the others stay.
  session->placement().acceptRegistration(test::registrationAt(scene.T_world_base, "rms 5.0 mm"));
  json vertices = json::array({0.0, 0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 0.1, 0.0});
  send(id, {{"type", "mesh"}, {"id", 1}, {"vertices", vertices}, {"indices", {0, 1, 2}}});
  send(id, {{"type", "mesh_done"}, {"purpose", "drift"}});
  EXPECT_EQ(hub->uploadedMesh()->triangles.size(), triangles - 5000 + 1);
  send(id, {{"type", "mesh_done"}, {"purpose", "check"}});
  EXPECT_EQ(only(id)["message"], "'purpose' must be \"register\" or \"drift\"");
}

}  // namespace
}  // namespace hg::headset
