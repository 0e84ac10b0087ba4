// The headset link end to end on loopback: `serve --headset` with the simulated robot or with
// RSI against `rsi-sim`, and `headset-sim` playing the headset. A track reaches `guide`'s
// targets; killing the headset or letting it fall silent stops the robot within 0.5 s; pairing
// refusals carry their close codes; an uploaded mesh is registered and accepted; a real robot
// refuses headset input until it is referenced.
#include <gtest/gtest.h>
#include <signal.h>

#include <Eigen/Geometry>
#include <chrono>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "core/kinematics/kinematic_model.hpp"
#include "tests/support/brute_distance.hpp"
#include "tests/support/cli_runner.hpp"
#include "tests/support/guidance_tracks.hpp"
#include "tests/support/registration_truth.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/test_paths.hpp"

namespace hg {
namespace {

using nlohmann::json;
const std::string& kHome() { return test::kr5HomeArgument(); }
const std::string kWorldBase = "0.8,-0.3,0.1,35";

double steadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string tokenFile() {
  const auto file = test::writeTemp("headset/token_" + std::to_string(::getpid()), "");
  std::filesystem::remove(file);  // serve creates it (mode 0600)
  return file.string();
}

using test::guideTargets;
using test::pushTrack;

std::vector<json> messages(const std::string& out, const std::string& type = "") {
  std::vector<json> found;
  std::istringstream stream(out);
  for (std::string line; std::getline(stream, line);) {
    const json j = json::parse(line, nullptr, false);
    if (j.is_object() && (type.empty() || j.value("type", "") == type)) found.push_back(j);
  }
  return found;
}

/// serve with a headset server on a free port; returns the port once it accepts connections.
struct Served {
  Served(std::vector<std::string> args, const std::string& token) {
    port = test::freeTcpPort();
    args.insert(args.begin(), "serve");
    args.insert(args.end(),
                {"--headset", "127.0.0.1:" + std::to_string(port), "--token-file", token});
    process = std::make_unique<test::CliProcess>(args);
    ready = test::waitForTcpPort(port);
  }
  std::string url() const { return "ws://127.0.0.1:" + std::to_string(port); }
  int port = 0;
  bool ready = false;
  std::unique_ptr<test::CliProcess> process;
};

/// The time from `since` (steady clock) until the observer saw the robot at rest for good.
double restAfter(const std::vector<json>& states, double since) {
  double rest = -1;
  std::vector<double> previous;
  for (const json& s : states) {
    if (s["t"].get<double>() < since) continue;
    const auto q = s["q"].get<std::vector<double>>();
    double change = previous.empty() ? 1.0 : 0.0;
    for (std::size_t i = 0; i < q.size() && !previous.empty(); ++i)
      change = std::max(change, std::abs(q[i] - previous[i]));
    previous = q;
    if (s["motion"] == "idle" && change < 1e-6) {
      if (rest < 0) rest = s["t"].get<double>();
    } else {
      rest = -1;
    }
  }
  return rest < 0 ? 1e9 : rest - since;
}

TEST(CliHeadset, ATrackOverRsiReachesGuidesTargets) {
  const auto track = pushTrack(3.0, 0.08, "rsi_push");
  const auto expected = guideTargets(track);
  const std::string token = tokenFile();
  const std::string rsi_port = std::to_string(test::freeTcpPort());
  Served served(
      {"--robot", "rsi:127.0.0.1:" + rsi_port, "--world-base", kWorldBase, "--duration", "9"},
      token);
  ASSERT_TRUE(served.ready);
  test::CliProcess controller(
      {"rsi-sim", "--connect", "127.0.0.1:" + rsi_port, "--duration", "25"});
  const auto headset =
      test::runCli({"headset-sim", "--connect", served.url(), "--token-file", token, "--track",
                    track.string(), "--world-base", kWorldBase, "--hold-at-end", "3",
                    "--wait-for-robot", "10", "--quiet-state"});
  EXPECT_EQ(headset.status, 0) << headset.err << headset.out;
  EXPECT_TRUE(messages(headset.out, "error").empty()) << headset.out;
  const auto result = served.process->wait();
  ASSERT_EQ(result.status, 0) << result.err;
  const json summary = json::parse(result.out);
  const auto targets = summary["final_targets"].get<std::vector<double>>();
  const auto joints = summary["final_joints"].get<std::vector<double>>();
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(targets[i], expected[i], 1e-6) << "joint " << i << ": " << result.out;
    EXPECT_NEAR(joints[i], expected[i], 1e-4) << "joint " << i;
  }
  EXPECT_EQ(summary["input_losses"], 0);
  EXPECT_EQ(summary["placement"], "manual");
  EXPECT_LE(summary["peak_tcp_speed_mps"].get<double>(), 0.25);
  EXPECT_EQ(summary["headset"]["malformed"], 0);
  EXPECT_EQ(summary["link"]["bad_packets"], 0);
  controller.kill(SIGTERM);
}

TEST(CliHeadset, TheLatencyProbeReportsArrivalToAnswerInCyclesOverRsi) {
  const auto track = pushTrack(3.0, 0.08, "rsi_probe_push");
  const std::string token = tokenFile();
  const std::string rsi_port = std::to_string(test::freeTcpPort());
  Served served({"--robot", "rsi:127.0.0.1:" + rsi_port, "--world-base", kWorldBase, "--duration",
                 "9", "--latency-probe"},
                token);
  ASSERT_TRUE(served.ready);
  test::CliProcess controller(
      {"rsi-sim", "--connect", "127.0.0.1:" + rsi_port, "--duration", "25"});
  const auto headset = test::runCli({"headset-sim", "--connect", served.url(), "--token-file",
                                     token, "--track", track.string(), "--world-base", kWorldBase,
                                     "--wait-for-robot", "10", "--steady-stamps", "--quiet-state"});
  EXPECT_EQ(headset.status, 0) << headset.err << headset.out;
  const auto result = served.process->wait();
  ASSERT_EQ(result.status, 0) << result.err;
  const json probe = json::parse(result.out)["headset"];
  const json& end_to_end = probe["arrival_to_answer_us"];
  const json& mailbox = probe["hand_to_mailbox_us"];
  // Every hand message that moved the target was posted once; some are overtaken by a newer
  // one before the controller's next packet, the rest reach an answer.
  ASSERT_GT(mailbox["count"].get<double>(), 0) << result.out;
  EXPECT_GT(end_to_end["count"].get<double>(), 0) << result.out;
  EXPECT_LE(end_to_end["count"].get<double>(), mailbox["count"].get<double>());
  for (const json* h : {&end_to_end, &mailbox}) {
    const double p50 = (*h)["p50"], p99 = (*h)["p99"], max = (*h)["max"];
    EXPECT_GT(p50, 0.0) << "an answer comes after the arrival";
    EXPECT_LE(p50, p99);
    EXPECT_LE(p99, max);
    EXPECT_EQ((*h)["cycle_us"].get<double>(), 4000.0);
    EXPECT_DOUBLE_EQ((*h)["p99_cycles"].get<double>(), p99 / 4000.0);
  }
  controller.kill(SIGTERM);
}

/// Plays a fast push from a controlling headset-sim, watched by an observer; `disrupt` ends the
/// controller's input at some moment and returns that moment (steady clock). Returns the
/// observer's states.
std::vector<json> stopScenario(const std::vector<std::string>& controller_extra,
                               const std::function<double(test::CliProcess&)>& disrupt,
                               json* summary = nullptr) {
  const auto track = pushTrack(6.0, 0.2, "fast_push");
  const std::string token = tokenFile();
  Served served({"--robot", "sim", "--joints", kHome(), "--duration", "8"}, token);
  EXPECT_TRUE(served.ready);
  test::CliProcess observer({"headset-sim", "--connect", served.url(), "--token-file", token,
                             "--role", "observe", "--duration", "7"});
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  std::vector<std::string> args = {"headset-sim", "--connect", served.url(),   "--token-file",
                                   token,         "--track",   track.string(), "--quiet-state"};
  args.insert(args.end(), controller_extra.begin(), controller_extra.end());
  test::CliProcess controller(args);
  const double since = disrupt(controller);
  controller.wait();
  const auto watched = observer.wait();
  const auto served_result = served.process->wait();
  EXPECT_EQ(served_result.status, 0) << served_result.err;
  if (summary) *summary = json::parse(served_result.out, nullptr, false);
  auto states = messages(watched.out, "state");
  // Keep the states after the disruption, stamped with the time since it.
  for (json& s : states) s["since"] = s["t"].get<double>() - since;
  return states;
}

TEST(CliHeadset, KillingTheHeadsetMidMotionStopsTheRobotWithinHalfASecond) {
  double killed_at = 0;
  json summary;
  const auto states = stopScenario(
      {},
      [&](test::CliProcess& controller) {
        std::this_thread::sleep_for(std::chrono::milliseconds(2500));
        killed_at = steadyNow();
        controller.kill(SIGKILL);
        return killed_at;
      },
      &summary);
  // It was moving when killed, and came to rest within 0.5 s.
  bool moving_before = false, saw_stop = false;
  for (const json& s : states) {
    if (s["since"].get<double>() < 0 && s["since"].get<double>() > -0.2)
      moving_before |= s["motion"] == "moving";
    if (s.value("stop_reason", "") == "connection_lost") saw_stop = true;
  }
  EXPECT_TRUE(moving_before);
  EXPECT_TRUE(saw_stop);
  EXPECT_LE(restAfter(states, killed_at), 0.5);
  EXPECT_EQ(summary["input_losses"], 1);
}

TEST(CliHeadset, AHeadsetThatFallsSilentStopsTheRobotWithinHalfASecond) {
  const auto states = stopScenario({"--silent-after", "2.5", "--duration", "2"},
                                   [](test::CliProcess&) { return steadyNow(); });
  // The watchdog starts the stop 100 ms after the last hand message; from that message on, the
  // robot must be at rest within 0.5 s.
  double stop_t = -1;
  bool moving_before = false;
  for (const json& s : states) {
    if (stop_t < 0 && s.value("stop_reason", "") == "tracking_lost") stop_t = s["t"].get<double>();
    if (stop_t < 0) moving_before |= s["motion"] == "moving";
  }
  ASSERT_GT(stop_t, 0) << "no stop for lost tracking";
  EXPECT_TRUE(moving_before);
  EXPECT_LE(restAfter(states, stop_t - 0.1 - 1.0 / 50), 0.5);
}

TEST(CliHeadset, PairingRefusalsCarryTheirCloseCodes) {
  const std::string token = tokenFile();
  Served served({"--robot", "sim", "--duration", "20"}, token);
  ASSERT_TRUE(served.ready);
  const auto wrong_file =
      test::writeTemp("headset/wrong_token", "ffffffffffffffffffffffffffffffff\n");
  std::filesystem::permissions(
      wrong_file, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  const auto wrong =
      test::runCli({"headset-sim", "--connect", served.url(), "--token-file", wrong_file.string()});
  EXPECT_EQ(wrong.status, 3);
  json end = messages(wrong.out, "headset-sim").at(0);
  EXPECT_EQ(end["close_code"], 4001);
  EXPECT_EQ(messages(wrong.out, "error").at(0)["message"], "wrong or missing pairing token");

  const auto old = test::runCli(
      {"headset-sim", "--connect", served.url(), "--token-file", token, "--protocol", "2"});
  EXPECT_EQ(old.status, 3);
  EXPECT_EQ(messages(old.out, "headset-sim").at(0)["close_code"], 4002);

  test::CliProcess first({"headset-sim", "--connect", served.url(), "--token-file", token,
                          "--duration", "4", "--quiet-state"});
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  const auto second =
      test::runCli({"headset-sim", "--connect", served.url(), "--token-file", token});
  EXPECT_EQ(second.status, 3);
  EXPECT_EQ(messages(second.out, "headset-sim").at(0)["close_code"], 4003);
  const auto watcher = test::runCli({"headset-sim", "--connect", served.url(), "--token-file",
                                     token, "--role", "observe", "--duration", "0.5"});
  EXPECT_EQ(watcher.status, 0) << watcher.out;
  EXPECT_EQ(messages(watcher.out, "welcome").at(0)["role"], "observe");
  EXPECT_FALSE(messages(watcher.out, "state").empty());
  EXPECT_EQ(first.wait().status, 0);
  served.process->kill(SIGTERM);
  const auto result = served.process->wait();
  EXPECT_EQ(result.status, 0) << result.err;
  EXPECT_EQ(json::parse(result.out)["headset"]["pairing_failures"], 3);
}

TEST(CliHeadset, AnUploadedMeshIsRegisteredAndAccepted) {
  const auto scan = test::writeTemp("headset/cell.ply", "");
  const auto made = test::runCli({"scene", "--joints", kHome(), "--out", scan.string(), "--seed",
                                  "21", "--points", "60000", "--mesh"});
  ASSERT_EQ(made.status, 0) << made.err;
  Eigen::Isometry3d truth;
  const auto T = json::parse(made.out)["T_world_base"].get<std::vector<double>>();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) truth.matrix()(r, c) = T[4 * r + c];
  const double yaw = std::atan2(truth(1, 0), truth(0, 0)) * 180 / M_PI + 8;
  const std::string seed = std::to_string(truth(0, 3) + 0.04) + "," +
                           std::to_string(truth(1, 3) - 0.03) + "," + std::to_string(truth(2, 3)) +
                           "," + std::to_string(yaw);
  const std::string token = tokenFile();
  Served served({"--robot", "sim", "--joints", kHome(), "--duration", "60"}, token);
  ASSERT_TRUE(served.ready);
  const auto headset = test::runCli({"headset-sim", "--connect", served.url(), "--token-file",
                                     token, "--mesh", scan.string(), "--binary", "--seed", seed,
                                     "--register", "--accept", "--quiet-state"});
  EXPECT_EQ(headset.status, 0) << headset.out << headset.err;
  const auto updates = messages(headset.out, "registration");
  ASSERT_GE(updates.size(), 3u);
  EXPECT_EQ(updates.front()["status"], "running");
  EXPECT_EQ(updates.back()["status"], "accepted");
  served.process->kill(SIGTERM);
  const auto result = served.process->wait();
  ASSERT_EQ(result.status, 0) << result.err;
  const json summary = json::parse(result.out);
  EXPECT_EQ(summary["placement"], "accepted");
  Eigen::Isometry3d found;
  const auto F = summary["headset"]["registration"]["T_world_base"].get<std::vector<double>>();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) found.matrix()(r, c) = F[4 * r + c];
  const test::PoseError error = test::poseError(truth, found);
  EXPECT_LT(error.mm, 5.0);
  EXPECT_LT(error.deg, 0.5);
}

TEST(CliHeadset, ARealRobotRefusesHeadsetInputUntilReferenced) {
  const auto track = pushTrack(1.5, 0.08, "refused_push");
  const std::string token = tokenFile();
  const std::string rsi_port = std::to_string(test::freeTcpPort());
  Served served({"--robot", "rsi:127.0.0.1:" + rsi_port, "--duration", "5"}, token);
  ASSERT_TRUE(served.ready);
  test::CliProcess controller(
      {"rsi-sim", "--connect", "127.0.0.1:" + rsi_port, "--duration", "20"});
  const auto headset = test::runCli({"headset-sim", "--connect", served.url(), "--token-file",
                                     token, "--track", track.string(), "--quiet-state"});
  const auto errors = messages(headset.out, "error");
  ASSERT_FALSE(errors.empty()) << headset.out;
  EXPECT_EQ(errors[0]["code"], "refused");
  EXPECT_EQ(errors[0]["message"],
            "the robot is not referenced yet: accept a registration, or place the robot by hand "
            "(--world-base or manual placement), before headset input moves the real robot");
  const auto result = served.process->wait();
  ASSERT_EQ(result.status, 0) << result.err;
  const json summary = json::parse(result.out);
  const auto joints = summary["final_joints"].get<std::vector<double>>();
  const auto home = test::homePose();
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(joints[i], home[i], 1e-9);
  EXPECT_GT(summary["refused_frames"].get<int>(), 60);
  controller.kill(SIGTERM);
}

TEST(CliHeadset, AHeadJumpStopsARealRobotAndRefusesPinchesUntilANewPlacement) {
  const auto track = pushTrack(4.0, 0.08, "jump_push");
  const std::string token = tokenFile();
  const std::string rsi_port = std::to_string(test::freeTcpPort());
  Served served(
      {"--robot", "rsi:127.0.0.1:" + rsi_port, "--world-base", kWorldBase, "--duration", "9"},
      token);
  ASSERT_TRUE(served.ready);
  test::CliProcess controller(
      {"rsi-sim", "--connect", "127.0.0.1:" + rsi_port, "--duration", "25"});
  // The headset does not announce it: only its head pose jumps 0.5 m in 20 ms, mid-push.
  const auto headset =
      test::runCli({"headset-sim", "--connect", served.url(), "--token-file", token, "--track",
                    track.string(), "--world-base", kWorldBase, "--head", "0.5,0.5,1.6",
                    "--head-jump-at", "2.0", "--wait-for-robot", "10", "--quiet-state"});
  const auto errors = messages(headset.out, "error");
  ASSERT_FALSE(errors.empty()) << headset.out;
  EXPECT_EQ(errors[0]["code"], "refused");
  EXPECT_EQ(errors[0]["message"],
            "the headset's world frame was reset (the head moved 0.50 m in 0.02 s): register and "
            "accept again, or place the robot by hand, before headset input moves the real robot");
  bool stale = false;
  for (const json& r : messages(headset.out, "registration"))
    stale = stale || r["status"] == "stale";
  EXPECT_TRUE(stale) << headset.out;
  const auto result = served.process->wait();
  ASSERT_EQ(result.status, 0) << result.err;
  const json summary = json::parse(result.out);
  EXPECT_EQ(summary["placement"], "stale");
  EXPECT_GE(summary["stops_by_reason"].value("world_reset", 0), 1) << result.out;
  EXPECT_GT(summary["refused_frames"].get<int>(), 30);
  test::expectServeWithinLimits(summary);
  controller.kill(SIGTERM);
}

/// T_world_base of a `--world-base x,y,z,yaw_deg` placement.
Eigen::Isometry3d placement(double x, double y, double z, double yaw_deg) {
  return Eigen::Translation3d(x, y, z) *
         Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ());
}

/// Brute-force distance from every moving link but `exempt`, posed at q, to a head sphere at
/// `head_base` (less its 0.15 m radius).
double headClearance(const std::vector<double>& q, const Eigen::Vector3d& head_base,
                     const std::string& exempt) {
  const auto& kin = test::kr5().kinematics;
  KinematicData data(kin);
  forwardKinematics(kin, data, Eigen::Map<const Eigen::VectorXd>(q.data(), 6));
  double best = INFINITY;
  for (const Link& link : test::kr5().model.links) {
    const int frame = kin.frameIndex(link.name);
    bool moves = false;
    for (int i = 0; frame >= 0 && i < kin.dof(); ++i) moves = moves || kin.moves[i][frame];
    if (!moves || link.name == exempt) continue;
    for (const LinkGeometry& part : link.collisions)
      best = std::min(best, test::pointsDistance(
                                {head_base}, test::bruteMesh(part.mesh, data.T_base_link[frame] *
                                                                            part.T_link_geometry)));
  }
  return best - 0.15;
}

TEST(CliHeadset, TheWearersHeadInTheArmsWayStopsItATenthOfAMetreShort) {
  // The push (link_3) alone would bring the wrist to `expected`: the head stands there.
  const auto track = pushTrack(3.0, 0.08, "operator_push");
  const auto expected = guideTargets(track);
  ASSERT_EQ(expected.size(), 6u);
  const auto& kin = test::kr5().kinematics;
  KinematicData data(kin);
  forwardKinematics(kin, data, Eigen::Map<const Eigen::VectorXd>(expected.data(), 6));
  const Eigen::Vector3d head_base = data.T_base_link[kin.frameIndex("link_6")].translation();
  ASSERT_LT(headClearance(expected, head_base, "link_3"), 0.0);
  const Eigen::Vector3d head = placement(0.8, -0.3, 0.1, 35) * head_base;
  const std::string token = tokenFile();
  Served served(
      {"--robot", "sim", "--joints", kHome(), "--world-base", kWorldBase, "--duration", "7"},
      token);
  ASSERT_TRUE(served.ready);
  const auto headset = test::runCli(
      {"headset-sim", "--connect", served.url(), "--token-file", token, "--track", track.string(),
       "--world-base", kWorldBase, "--head",
       std::to_string(head.x()) + "," + std::to_string(head.y()) + "," + std::to_string(head.z()),
       "--hold-at-end", "2", "--wait-for-robot", "10", "--quiet-state"});
  EXPECT_EQ(headset.status, 0) << headset.err << headset.out;
  const auto result = served.process->wait();
  ASSERT_EQ(result.status, 0) << result.err;
  EXPECT_NE(result.err.find("handguide-cli serve: stopped: link_"), std::string::npos)
      << result.err;
  EXPECT_NE(result.err.find(" m from the operator's"), std::string::npos) << result.err;
  const json summary = json::parse(result.out);
  const auto joints = summary["final_joints"].get<std::vector<double>>();
  const double clearance = headClearance(joints, head_base, "link_3");
  EXPECT_GE(clearance, 0.1) << result.err;
  EXPECT_LT(clearance, 0.3) << "stopped with the guidance distances";
  // The server's own smallest clearance to the head, body and free hands, over the run.
  ASSERT_TRUE(summary["min_operator_clearance_m"].is_number()) << result.out;
  EXPECT_GE(summary["min_operator_clearance_m"].get<double>(), 0.1 - 0.005);
  test::expectServeWithinLimits(summary);
}

TEST(CliHeadset, ServesTheRobotsMeshesOverHttpAndNamesBadOptions) {
  const auto no_token = test::runCli({"serve", "--headset", "9000"});
  EXPECT_EQ(no_token.status, 2);
  EXPECT_EQ(no_token.err,
            "handguide-cli serve: --headset needs --token-file FILE (read, or created with a new "
            "token)\n");
  const auto bad_port =
      test::runCli({"serve", "--headset", "127.0.0.1:99999", "--token-file", "t"});
  EXPECT_EQ(bad_port.status, 2);
  EXPECT_EQ(bad_port.err, "handguide-cli serve: --headset port '99999' must be 0..65535\n");
  const auto lan_plain =
      test::runCli({"serve", "--headset", "0.0.0.0:9000", "--token-file", "t", "--tls", "off"});
  EXPECT_EQ(lan_plain.err,
            "handguide-cli serve: --tls off is allowed on a loopback address only: a LAN headset "
            "needs TLS\n");
  const auto bad_url = test::runCli({"headset-sim", "--connect", "http://x", "--token", "t"});
  EXPECT_EQ(bad_url.status, 2);
  EXPECT_EQ(bad_url.err,
            "handguide-cli headset-sim: --connect must be a ws:// or wss:// URL, got 'http://x'\n");
}

TEST(CliHeadset, ALanAddressUsesTlsWithAKeptCertificate) {
  const std::string token = tokenFile();
  const auto tls_dir = test::writeTemp("headset/tls/.keep", "").parent_path();
  std::filesystem::remove_all(tls_dir);
  const int port = test::freeTcpPort();
  // TLS forced on at loopback: the same server a LAN address gets, reachable from the test.
  test::CliProcess served({"serve", "--robot", "sim", "--headset",
                           "127.0.0.1:" + std::to_string(port), "--tls", "on", "--tls-dir",
                           tls_dir.string(), "--token-file", token, "--duration", "6"});
  ASSERT_TRUE(test::waitForTcpPort(port));
  ASSERT_TRUE(std::filesystem::exists(tls_dir / "cert.pem"));
  EXPECT_EQ(std::filesystem::status(tls_dir / "key.pem").permissions() &
                std::filesystem::perms::group_all,
            std::filesystem::perms::none);
  const std::string url = "wss://127.0.0.1:" + std::to_string(port);
  const auto untrusted = test::runCli({"headset-sim", "--connect", url, "--token-file", token});
  EXPECT_EQ(untrusted.status, 4);
  const auto welcome_run = test::runCli(
      {"headset-sim", "--connect", url, "--token-file", token, "--insecure", "--quiet-state"});
  ASSERT_EQ(welcome_run.status, 0) << welcome_run.out << welcome_run.err;
  const std::string fingerprint = messages(welcome_run.out, "welcome").at(0)["fingerprint"];
  EXPECT_EQ(fingerprint.size(), 95u);  // 32 bytes as AB:CD:…
  const auto pinned = test::runCli({"headset-sim", "--connect", url, "--token-file", token,
                                    "--fingerprint", fingerprint, "--quiet-state"});
  EXPECT_EQ(pinned.status, 0) << pinned.err;
  const auto result = served.wait();
  ASSERT_EQ(result.status, 0) << result.err;
  EXPECT_EQ(json::parse(result.out)["headset"]["fingerprint"], fingerprint);
  EXPECT_NE(result.err.find("certificate SHA-256 " + fingerprint), std::string::npos);
}

}  // namespace
}  // namespace hg
