// The RSI answer path, beside its baseline of the same run:
//   Parse / Answer:   our hand-written parser and formatter on a KR C4 packet, against TinyXML
//                     (DOM parse + attribute reads + a DOM answer printed to a string: what the
//                     open ROS-Industrial driver does every cycle).
//   Session:          parse + one MotionController step + answer (everything but the socket),
//                     TCP cap off and on.
//   Loopback:         RsiLink against the controller simulator over UDP on 127.0.0.1 at 4 ms for
//                     HG_BENCH_LINK_SECONDS (default 10) s, one iteration; counters: the link's
//                     answer latency (kernel arrival → sent, µs) p50/p99/p99.9/max, our late
//                     answers, the simulator's round trip and late count, and its own late sends
//                     (a sign that the machine itself was overloaded).
// Run: build/<preset>/tests/bench/hg_bench_link
//      (loaded figures: run it while `cmake --build ... -j2` compiles something else)
#include <benchmark/benchmark.h>
#include <tinyxml.h>

#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "core/link/command_mailbox.hpp"
#include "core/link/rsi_controller_sim.hpp"
#include "core/link/rsi_link.hpp"
#include "core/link/rsi_session.hpp"
#include "tests/core/link/link_test_support.hpp"
#include "tests/support/robots.hpp"

namespace {

using hg::test::kr5;

const char* const kPacket =
    "<Rob TYPE=\"KUKA\">\r\n"
    "  <RIst X=\"445.0001\" Y=\"-0.0002\" Z=\"890.0\" A=\"180.0\" B=\"0.0\" C=\"-180.0\" />\r\n"
    "  <RSol X=\"445.0\" Y=\"0.0\" Z=\"890.0\" A=\"180.0\" B=\"0.0\" C=\"-180.0\" />\r\n"
    "  <AIPos A1=\"0.0012\" A2=\"-90.0003\" A3=\"89.9998\" A4=\"0.0\" A5=\"90.0001\" "
    "A6=\"-0.0005\" />\r\n"
    "  <ASPos A1=\"0.0\" A2=\"-90.0\" A3=\"90.0\" A4=\"0.0\" A5=\"90.0\" A6=\"0.0\" />\r\n"
    "  <EIPos E1=\"0.0\" E2=\"0.0\" E3=\"0.0\" E4=\"0.0\" E5=\"0.0\" E6=\"0.0\" />\r\n"
    "  <Delay D=\"0\" />\r\n"
    "  <Tech C11=\"0.0\" C12=\"0.0\" C13=\"0.0\" />\r\n"
    "  <DiL>0</DiL>\r\n"
    "  <IPOC>4208758</IPOC>\r\n"
    "</Rob>\r\n";

void BM_Parse_TinyXmlBaseline(benchmark::State& state) {
  const char* names[] = {"A1", "A2", "A3", "A4", "A5", "A6"};
  for (auto _ : state) {
    TiXmlDocument document;
    document.Parse(kPacket);
    TiXmlElement* rob = document.FirstChildElement("Rob");
    double axes[12] = {};
    for (int e = 0; e < 2; ++e) {
      TiXmlElement* element = rob->FirstChildElement(e == 0 ? "AIPos" : "ASPos");
      for (int i = 0; i < 6; ++i) element->Attribute(names[i], &axes[e * 6 + i]);
    }
    const char* ipoc = rob->FirstChildElement("IPOC")->FirstChild()->ToText()->Value();
    benchmark::DoNotOptimize(std::strtoull(ipoc, nullptr, 10));
    benchmark::DoNotOptimize(axes);
  }
}
BENCHMARK(BM_Parse_TinyXmlBaseline);

void BM_Parse(benchmark::State& state) {
  const std::string_view packet(kPacket);
  for (auto _ : state) benchmark::DoNotOptimize(hg::rsi::parseRobotPacket(packet));
}
BENCHMARK(BM_Parse);

void BM_Answer_TinyXmlBaseline(benchmark::State& state) {
  const char* names[] = {"A1", "A2", "A3", "A4", "A5", "A6"};
  for (auto _ : state) {
    TiXmlDocument document;
    TiXmlElement* root = new TiXmlElement("Sen");
    root->SetAttribute("Type", "ImFree");
    TiXmlElement* ak = new TiXmlElement("AK");
    for (int i = 0; i < 6; ++i) ak->SetAttribute(names[i], std::to_string(0.1 * i));
    root->LinkEndChild(ak);
    TiXmlElement* ipoc = new TiXmlElement("IPOC");
    ipoc->LinkEndChild(new TiXmlText(std::to_string(4208758)));
    root->LinkEndChild(ipoc);
    document.LinkEndChild(root);
    TiXmlPrinter printer;
    printer.SetStreamPrinting();
    document.Accept(&printer);
    benchmark::DoNotOptimize(printer.CStr());
  }
}
BENCHMARK(BM_Answer_TinyXmlBaseline);

void BM_Answer(benchmark::State& state) {
  std::array<char, hg::rsi::kMaxAnswerBytes> buffer{};
  const hg::rsi::SensorAnswer answer{"ImFree", {0.0, 0.1, 0.2, 0.3, 0.4, 0.5}, 4208758};
  for (auto _ : state) {
    benchmark::DoNotOptimize(hg::rsi::formatSensorAnswer(answer, buffer));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Answer);

/// The generator moving between two targets; the packets (prepared beforehand, IPOC rising)
/// report the robot where the session sends it.
void BM_Session(benchmark::State& state) {
  hg::RsiLinkSettings settings;
  settings.motion.tcp_speed_cap_mps = state.range(0) != 0 ? 0.25 : 0.0;
  hg::RsiSession session(kr5().kinematics, settings);
  hg::CommandMailbox& mailbox = session.motion().mailbox();
  std::vector<std::string> packets;
  hg::rsi::RobotPacket packet;
  packet.actual_deg = packet.setpoint_deg = hg::test::homeDeg();
  packet.has_actual = packet.has_setpoint = packet.has_delay = true;
  for (std::uint64_t k = 0; k < 4096; ++k) {
    std::array<char, hg::rsi::kMaxDatagramBytes> buffer{};
    packet.ipoc = 1000 + 4 * k;  // wraps by more than the reorder window: a new time base
    packets.emplace_back(buffer.data(), hg::rsi::formatRobotPacket(packet, buffer));
  }
  std::array<char, hg::rsi::kMaxAnswerBytes> answer{};
  hg::JointVector near(6), far(6);
  near << 0.1, -1.4, 1.4, 0.2, 1.4, 0.1;
  far << -0.4, -1.0, 1.8, -0.6, 1.0, 0.8;
  std::uint64_t cycle = 0;
  for (auto _ : state) {
    if (cycle % 500 == 0) mailbox.postTarget((cycle / 500) % 2 ? near : far);
    const hg::RsiCycle result =
        session.handle(packets[cycle & 4095], 0.004 * static_cast<double>(cycle), answer);
    benchmark::DoNotOptimize(result.answer_size);
    ++cycle;
  }
}
BENCHMARK(BM_Session)->ArgName("cap")->Arg(0)->Arg(1);

void BM_Loopback(benchmark::State& state) {
  double seconds = 10.0;
  if (const char* text = std::getenv("HG_BENCH_LINK_SECONDS")) seconds = std::atof(text);
  for (auto _ : state) {
    hg::RsiLinkSettings settings;
    settings.bind_address = "127.0.0.1";
    settings.port = 0;
    hg::RsiLink link(kr5().kinematics, settings);
    if (const hg::Result<void> connected = link.connect(); !connected) {
      state.SkipWithError(connected.error().text().c_str());
      return;
    }
    hg::RsiControllerSimSettings sim;
    sim.port = link.port();
    sim.duration_s = seconds;
    for (int i = 0; i < 6; ++i) sim.start_axes_rad[i] = hg::test::kr5Home()[i];
    sim.timeout = 1u << 30;  // measure, never stop
    hg::RsiControllerSimResult result;
    std::thread controller([&] {
      if (auto ran = hg::runRsiControllerSim(sim, &kr5().kinematics)) result = *ran;
    });
    // Alternate between two targets so that the generator works all the time.
    hg::JointVector a(6), b(6);
    a << 0.3, -1.3, 1.3, 0.4, 1.2, 0.5;
    b << -0.3, -1.7, 1.8, -0.4, 1.8, -0.5;
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    for (int k = 0; std::chrono::steady_clock::now() < end; ++k) {
      link.setTarget(k % 2 ? a : b);
      std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    }
    controller.join();
    const hg::RsiStatistics stats = link.rsiStatistics();
    link.disconnect();
    state.counters["cycles"] = static_cast<double>(stats.link.cycles);
    state.counters["p50_us"] = stats.link.latency_p50_us;
    state.counters["p99_us"] = stats.link.latency_p99_us;
    state.counters["p999_us"] = stats.link.latency_p999_us;
    state.counters["max_us"] = stats.link.latency_max_us;
    state.counters["late"] = static_cast<double>(stats.link.late_answers);
    state.counters["sim_late"] = static_cast<double>(result.late_answers);
    state.counters["sim_late_sends"] = static_cast<double>(result.late_sends);
    state.counters["sim_stale"] = static_cast<double>(result.stale_answers);
    state.counters["rtt_p50_us"] = result.round_trip_p50_us;
    state.counters["rtt_p99_us"] = result.round_trip_p99_us;
    state.counters["rtt_p999_us"] = result.round_trip_p999_us;
    state.counters["rtt_max_us"] = result.round_trip_max_us;
  }
}
BENCHMARK(BM_Loopback)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
