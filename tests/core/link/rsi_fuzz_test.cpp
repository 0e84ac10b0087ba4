// Randomised robustness of the RSI answer path (seeded; HG_TEST_CASES raises the count): random
// bytes, XML-ish token soup and mutated valid packets, interleaved with a controller that keeps
// the session moving. Nothing may crash, every input gets a valid answer without NaN, within
// the correction window. (The same entry point suits libFuzzer: see fuzzOne() below.)
#include <gtest/gtest.h>

#include <random>

#include "core/link/command_mailbox.hpp"
#include "tests/core/link/link_test_support.hpp"
#include "tests/support/robots.hpp"

namespace hg {
namespace {

using test::homeDeg;

const char* const kSamples[] = {
    "<Rob TYPE=\"KUKA\">\r\n  <RIst X=\"445.0\" Y=\"0.0\" Z=\"890.0\" A=\"180.0\" B=\"0.0\" "
    "C=\"180.0\" />\r\n  <AIPos A1=\"0.0\" A2=\"-90.0\" A3=\"90.0\" A4=\"0.0\" A5=\"90.0\" "
    "A6=\"0.0\" />\r\n  <ASPos A1=\"0.0\" A2=\"-90.0\" A3=\"90.0\" A4=\"0.0\" A5=\"90.0\" "
    "A6=\"0.0\" />\r\n  <Delay D=\"0\" />\r\n  <Tech C11=\"0\" />\r\n  <IPOC>4208758</IPOC>\r\n"
    "</Rob>\r\n",
    "<Rob TYPE=\"KUKA\"><IPOC>123645634563</IPOC></Rob>",
    "<Rob TYPE='KUKA'><Vendor><X a='1'/>text</Vendor><AIPos A1='1' A2='-80' A3='80' A4='1' "
    "A5='60' A6='2'/><IPOC>99</IPOC></Rob>",
};

const char* const kTokens[] = {"<",
                               ">",
                               "/>",
                               "</",
                               "Rob",
                               " TYPE=\"KUKA\"",
                               "AIPos",
                               "ASPos",
                               "IPOC",
                               "Delay",
                               " A1=",
                               " A6=",
                               "\"",
                               "'",
                               "1.5",
                               "-90",
                               "1e308",
                               "nan",
                               " ",
                               "\r\n",
                               "<!--",
                               "-->",
                               "<?",
                               "?>",
                               "=",
                               "D=\"3\"",
                               "</Rob>",
                               "<Rob>",
                               "<IPOC>7</IPOC>",
                               "\0"};

/// One input through everything that reads untrusted bytes. Returns false on a bad answer.
bool fuzzOne(RsiSession& session, std::string_view input, double stamp_s, std::string& why) {
  const rsi::RobotPacketParse packet = rsi::parseRobotPacket(input);
  if (packet.offset > input.size()) return why = "offset beyond the input", false;
  if (packet.status == rsi::ParseStatus::Ok)
    for (const rsi::Axes* values : {&packet.packet.actual_deg, &packet.packet.setpoint_deg,
                                    &packet.packet.ist, &packet.packet.sol})
      for (const double v : *values)
        if (!std::isfinite(v) || std::abs(v) > rsi::kMaxAbsValue)
          return why = "parsed a non-finite or huge value", false;
  rsi::parseSensorAnswer(input);
  rsi::salvageIpoc(input);

  std::array<char, rsi::kMaxAnswerBytes> buffer{};
  const RsiCycle cycle = session.handle(input, stamp_s, buffer);
  if (cycle.status != packet.status) return why = "session and parser disagree", false;
  if (cycle.answer_size == 0) return why = "no answer", false;
  const rsi::SensorAnswerParse answer =
      rsi::parseSensorAnswer(std::string_view(buffer.data(), cycle.answer_size));
  if (answer.status != rsi::ParseStatus::Ok)
    return why = std::string("answer does not parse: ") + rsi::toString(answer.status), false;
  for (const double ak : answer.answer.correction_deg)
    if (!std::isfinite(ak) || std::abs(ak) > 90.0 + 1e-6)
      return why = "AK not finite or outside the window", false;
  return true;
}

TEST(RsiFuzz, RandomAndMutatedInputNeverBreaksTheAnswerPath) {
  const KinematicModel& model = test::kr5().kinematics;
  RsiSession session(model, RsiLinkSettings{});
  CommandMailbox& mailbox = session.motion().mailbox();
  test::ControllerStandIn controller(session, homeDeg());
  std::mt19937 rng(20240607);
  std::uniform_int_distribution<int> byte(0, 255);
  auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); };

  const int cases = test::caseCount(100000);
  std::string input, why;
  double stamp_s = 0.0;
  int counts[4] = {};
  for (int c = 0; c < cases; ++c) {
    if (c % 500 == 0) {  // new random target: keeps the generator moving
      JointVector target = test::randomJoints(model, rng, 0.05);
      mailbox.postTarget(target);
    }
    if (c % 4 == 0) controller.cycle();  // a real packet every few inputs
    input.clear();
    const int kind = pick(4);
    ++counts[kind];
    switch (kind) {
      case 0: {  // random bytes
        const int length = pick(600);
        for (int i = 0; i < length; ++i) input.push_back(static_cast<char>(byte(rng)));
        break;
      }
      case 1: {  // token soup
        const int length = pick(60);
        for (int i = 0; i < length; ++i) {
          const char* token = kTokens[pick(std::size(kTokens))];
          input += *token ? std::string(token) : std::string(1, '\0');
        }
        break;
      }
      default: {  // a valid packet, mutated
        input = kind == 2 ? std::string(kSamples[pick(std::size(kSamples))])
                          : test::robotPacket(homeDeg(), homeDeg(), 5000 + c, pick(3));
        const int mutations = 1 + pick(4);
        for (int m = 0; m < mutations && !input.empty(); ++m) {
          const std::size_t at = static_cast<std::size_t>(pick(static_cast<int>(input.size())));
          switch (pick(5)) {
            case 0:
              input[at] = static_cast<char>(byte(rng));
              break;
            case 1:
              input.erase(at, 1 + pick(8));
              break;
            case 2:
              input.insert(at, kTokens[pick(std::size(kTokens) - 1)]);
              break;
            case 3:
              input.resize(at);
              break;
            default:
              input.insert(at, input.substr(pick(static_cast<int>(input.size())), 20));
          }
        }
        if (pick(50) == 0) input.append(rsi::kMaxDatagramBytes, ' ');
      }
    }
    stamp_s += 0.001;
    ASSERT_TRUE(fuzzOne(session, input, stamp_s, why))
        << why << " for case " << c << " (kind " << kind << "): '" << input << "'";
  }
  EXPECT_TRUE(session.started());
  RecordProperty("cases", cases);
  EXPECT_GT(counts[0] + counts[1] + counts[2] + counts[3], 0);
}

}  // namespace
}  // namespace hg

#ifdef HG_LIBFUZZER
// clang++ -fsanitize=fuzzer,address -DHG_LIBFUZZER ... : the same checks under libFuzzer.
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static hg::RsiSession session(hg::test::kr5().kinematics, hg::RsiLinkSettings{});
  std::string why;
  if (!hg::fuzzOne(session, std::string_view(reinterpret_cast<const char*>(data), size), 0.0, why))
    __builtin_trap();
  return 0;
}
#endif
