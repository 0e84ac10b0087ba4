// The controller side end to end, all on 127.0.0.1: `kuka-package` writes the files, `rsi-sim
// --config` plays the controller the generated ETHERNET configuration describes against `serve`
// (a hand track reaches guide's targets), and `rsi-doctor` names each fault rsi-sim injects.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "tests/support/cli_runner.hpp"
#include "tests/support/guidance_tracks.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/test_paths.hpp"

namespace hg {
namespace {

using test::CliProcess;
using test::CliResult;
using test::runCli;

/// kuka-package for 127.0.0.1:port into a fresh folder; returns the ETHERNET file's path.
std::string package(int port, const std::string& folder,
                    const std::vector<std::string>& extra = {}) {
  const auto out = test::writeTemp(folder + "/.keep", "").parent_path();
  std::vector<std::string> args = {"kuka-package",       "--pc-address", "127.0.0.1", "--port",
                                   std::to_string(port), "--out",        out.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  const CliResult r = runCli(args);
  EXPECT_EQ(r.status, 0) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  EXPECT_EQ(json["files"][0]["name"], "handguide_rsi_ethernet.xml");
  return json["files"][0]["path"].get<std::string>();
}

TEST(CliKuka, PackageListsTheFilesItWrote) {
  const auto out = test::writeTemp("kuka_rsi3/.keep", "").parent_path();
  const CliResult r = runCli({"kuka-package", "--pc-address", "192.168.1.10", "--port", "49152",
                              "--rsi", "3", "--cycle", "12", "--out", out.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  std::vector<std::string> names;
  for (const auto& f : json["files"]) {
    names.push_back(f["name"]);
    EXPECT_FALSE(test::readText(f["path"].get<std::string>()).empty()) << f["name"];
  }
  EXPECT_EQ(names,
            (std::vector<std::string>{"handguide_rsi_ethernet.xml", "handguide_rsi.rsi",
                                      "handguide_rsi.rsi.xml", "handguide_rsi.rsi.diagram",
                                      "handguide_rsi.src", "handguide_rsi.dat", "INSTALL.txt"}));
  EXPECT_EQ(json["files"][0]["destination"],
            "C:\\KRC\\ROBOTER\\Config\\User\\Common\\SensorInterface");
  EXPECT_EQ(json["files"][4]["destination"], "KRC:\\R1\\Program");
  EXPECT_EQ(json["serve_command"],
            "handguide-cli serve --robot rsi:192.168.1.10:49152 --cycle-ms 12");

  const CliResult bad = runCli(
      {"kuka-package", "--pc-address", "192.168.1.300", "--port", "1", "--out", out.string()});
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(bad.err,
            "handguide-cli kuka-package: pc_address = '192.168.1.300' must be an IPv4 address "
            "(the PC's RSI address)\n");
}

TEST(CliKuka, SimulatorPlaysTheGeneratedConfigurationAgainstServe) {
  const int port = test::freeTcpPort();
  const std::string config = package(port, "kuka_serve");
  const auto track = test::link3Track(6.0, 3);
  const auto expected = test::guideTargets(track);
  CliResult served;
  std::thread server([&] {
    served = runCli(
        {"serve", "--robot", "rsi:127.0.0.1:" + std::to_string(port), "--track", track.string()});
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const CliResult controller = runCli({"rsi-sim", "--config", config, "--duration", "40"});
  server.join();
  ASSERT_EQ(served.status, 0) << served.err;
  const auto summary = nlohmann::json::parse(served.out);
  const auto joints = summary["final_joints"].get<std::vector<double>>();
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(joints[i], expected[i], 1e-6) << "joint " << i;
  test::expectServeWithinLimits(summary);
  EXPECT_EQ(summary["link"]["bad_packets"], 0);
  EXPECT_LT(summary["link"]["late_answers"].get<double>(),
            0.02 * summary["link"]["cycles"].get<double>());
  // The controller took our answers as the configuration describes them, and ended there.
  const auto sim = nlohmann::json::parse(controller.out);
  EXPECT_EQ(sim["bad_answers"], 0);
  const auto axes = sim["final_axes_rad"].get<std::vector<double>>();
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(axes[i], expected[i], 1e-6) << "axis " << i;
}

/// Waits until a socket is bound to UDP `port` (read from /proc/net/udp, so the check never
/// races the doctor's own bind); false after `timeout_s`.
bool waitForUdpPort(int port, double timeout_s = 30.0) {
  char suffix[8];
  std::snprintf(suffix, sizeof suffix, ":%04X", port);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    std::ifstream table("/proc/net/udp");
    for (std::string line; std::getline(table, line);) {
      std::istringstream fields(line);
      std::string slot, local;
      fields >> slot >> local;
      if (local.size() > 5 && local.compare(local.size() - 5, 5, suffix) == 0) return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

/// rsi-doctor on 127.0.0.1:port for `seconds` while rsi-sim runs with `sim` (none: silence).
nlohmann::json doctor(int port, const std::string& config, double seconds,
                      const std::vector<std::string>& sim) {
  CliProcess process({"rsi-doctor", "--listen", "127.0.0.1:" + std::to_string(port), "--seconds",
                      std::to_string(seconds), "--config", config});
  if (!sim.empty()) {
    EXPECT_TRUE(waitForUdpPort(port)) << "rsi-doctor did not open its port";
    std::vector<std::string> args = {"rsi-sim", "--config", config};
    args.insert(args.end(), sim.begin(), sim.end());
    runCli(args);
  }
  const CliResult r = process.wait(60);
  EXPECT_NE(r.out, "") << r.err;
  const auto json = nlohmann::json::parse(r.out);
  // The plain-words line on stderr is the same verdict.
  EXPECT_EQ(r.err.substr(0, r.err.find('\n')), "rsi-doctor: " + json["verdict"].get<std::string>());
  EXPECT_EQ(r.status, json["ok"].get<bool>() ? 0 : 3);
  return json;
}

struct DoctorCase : testing::Test {
  int port = test::freeTcpPort();
  std::string config = package(port, "kuka_doctor_" + std::to_string(port));
};

TEST_F(DoctorCase, AllGood) {
  const auto json = doctor(port, config, 2.5, {"--duration", "1.5"});
  EXPECT_EQ(json["verdict"],
            "all good: the controller sends every 4 ms and takes the answers; its axes lie within "
            "the model's limits");
  EXPECT_TRUE(json["ok"].get<bool>());
  EXPECT_NEAR(json["cycle_ms"]["mean"].get<double>(), 4.0, 1.0);
  const auto axes = json["axes_deg"].get<std::vector<double>>();
  ASSERT_EQ(axes.size(), 6u);
  for (int i = 0; i < 6; ++i)  // rsi-sim starts at the SRDF's home, held by the zero corrections
    EXPECT_NEAR(axes[i], test::kr5Home()[i] * 180.0 / M_PI, 1e-6) << "A" << i + 1;
  EXPECT_TRUE(json["within_limits"].get<bool>());
  EXPECT_EQ(json["senders"].size(), 1u);
}

TEST_F(DoctorCase, Silence) {
  const auto json = doctor(port, config, 1, {});
  EXPECT_EQ(json["verdict"], "nothing arrived on 127.0.0.1:" + std::to_string(port) +
                                 " within 1 s; this PC has the configured IP_NUMBER 127.0.0.1, "
                                 "so a firewall or the wrong network card is the next suspect");
  EXPECT_TRUE(json["config_address_is_local"].get<bool>());
  EXPECT_FALSE(json["local_addresses"].empty());
}

TEST_F(DoctorCase, AnotherSourcePort) {
  const auto json = doctor(port, config, 2.5, {"--duration", "1.5", "--switch-port-after", "100"});
  EXPECT_EQ(json["verdict"],
            "packets came from 2 senders (address or port): only one controller may send to this "
            "port; another program sends to it, or the controller restarted its RSI context");
  EXPECT_EQ(json["senders"].size(), 2u);
}

TEST_F(DoctorCase, NoAipos) {
  const auto json = doctor(port, config, 2.5, {"--duration", "1.5", "--no-aipos"});
  EXPECT_EQ(json["verdict"],
            "the controller's packets carry no <AIPos> (the actual axis angles): add DEF_AIPos to "
            "the SEND elements of its ETHERNET configuration");
  EXPECT_EQ(json["missing_elements"], nlohmann::json::array({"AIPos"}));
}

TEST_F(DoctorCase, TypeMismatch) {
  const auto json = doctor(port, config, 2.5, {"--duration", "1.5", "--sen-type", "Other"});
  EXPECT_EQ(json["verdict"],
            "the controller rejects every answer: its Delay counter rose with each packet "
            "although this PC answered within the cycle; its SENTYPE is probably not 'ImFree' "
            "(the Type of the answers), or it reads other elements than AK.A1 ... AK.A6");
  EXPECT_GE(json["delay"]["last"].get<int>(), 90);  // then RSI stopped on the Timeout (100)
}

TEST_F(DoctorCase, LateAnswers) {
  const auto json = doctor(port, config, 2.5, {"--duration", "1.5", "--late-answer-every", "5"});
  EXPECT_EQ(json["verdict"],
            "the controller counts late answers (its Delay counter rose) although this PC "
            "answered in time (cycle 4 ms): the answers are delayed on the way (a switch or "
            "another network card in between, or this PC's network load)");
}

TEST_F(DoctorCase, Garbage) {
  // A configuration with AIPos first, so the broken byte's place is known: 17 bytes of
  // <Rob TYPE="KUKA">, then <AIPos A1= and the value whose quote is lost.
  const std::string minimal =
      test::writeTemp(
          "kuka_doctor_min_" + std::to_string(port) + ".xml",
          "<ROOT><CONFIG><IP_NUMBER>127.0.0.1</IP_NUMBER><PORT>" + std::to_string(port) +
              "</PORT><SENTYPE>ImFree</SENTYPE><ONLYSEND>FALSE</ONLYSEND></CONFIG>"
              "<SEND><ELEMENTS><ELEMENT TAG=\"DEF_AIPos\" TYPE=\"DOUBLE\" INDX=\"INTERNAL\"/>"
              "<ELEMENT TAG=\"DEF_ASPos\" TYPE=\"DOUBLE\" INDX=\"INTERNAL\"/>"
              "<ELEMENT TAG=\"DEF_Delay\" TYPE=\"LONG\" INDX=\"INTERNAL\"/></ELEMENTS></SEND>"
              "<RECEIVE><ELEMENTS><ELEMENT TAG=\"AK.A1\" TYPE=\"DOUBLE\" INDX=\"1\" HOLDON=\"1\"/>"
              "<ELEMENT TAG=\"AK.A2\" TYPE=\"DOUBLE\" INDX=\"2\" HOLDON=\"1\"/>"
              "<ELEMENT TAG=\"AK.A3\" TYPE=\"DOUBLE\" INDX=\"3\" HOLDON=\"1\"/>"
              "<ELEMENT TAG=\"AK.A4\" TYPE=\"DOUBLE\" INDX=\"4\" HOLDON=\"1\"/>"
              "<ELEMENT TAG=\"AK.A5\" TYPE=\"DOUBLE\" INDX=\"5\" HOLDON=\"1\"/>"
              "<ELEMENT TAG=\"AK.A6\" TYPE=\"DOUBLE\" INDX=\"6\" "
              "HOLDON=\"1\"/></ELEMENTS></RECEIVE>"
              "</ROOT>")
          .string();
  const auto json = doctor(port, minimal, 2.5, {"--duration", "1.5", "--malformed-every", "1"});
  EXPECT_EQ(json["verdict"],
            "the controller's packets are not valid RSI XML: malformed at byte 27 in <AIPos>");
  EXPECT_EQ(json["first_malformed"]["packet"], 1);
  // Random garbage is named too (where it breaks is random).
  const auto random = doctor(port, config, 2.5, {"--duration", "1.5", "--garbage", "0.5"});
  EXPECT_EQ(random["verdict"].get<std::string>().rfind(
                "the controller's packets are not valid RSI XML: ", 0),
            0u)
      << random["verdict"];
}

TEST_F(DoctorCase, ElementsOtherThanTheConfiguration) {
  // The controller (rsi-sim without --config) also sends EIPos, Tech and DiL.
  CliProcess process({"rsi-doctor", "--listen", "127.0.0.1:" + std::to_string(port), "--seconds",
                      "2.5", "--config", config});
  ASSERT_TRUE(waitForUdpPort(port));
  runCli({"rsi-sim", "--connect", "127.0.0.1:" + std::to_string(port), "--duration", "1.5"});
  const CliResult r = process.wait(60);
  const auto json = nlohmann::json::parse(r.out);
  EXPECT_EQ(json["verdict"],
            "the controller's packets differ from the configuration: it sends <EIPos>, <Tech>, "
            "<DiL>, which the file does not list: the controller uses another ETHERNET "
            "configuration");
}

}  // namespace
}  // namespace hg
