// The RSI wire format: packets as KUKA controllers write them, the KR C2 first packet, unknown
// elements, a table of malformed inputs (each with its status), and format → parse round trips.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/link/rsi_protocol.hpp"

namespace hg::rsi {
namespace {

// A KR C4 packet as the controller sends it with the ROS-Industrial RSI context: CRLF line
// ends, indentation, elements we do not use (EIPos, MACur, Tech, DiL, Digout, Source1).
const char* const kKrC4Packet =
    "<Rob TYPE=\"KUKA\">\r\n"
    "  <RIst X=\"445.0001\" Y=\"-0.0002\" Z=\"890.0\" A=\"180.0\" B=\"0.0\" C=\"-180.0\" />\r\n"
    "  <RSol X=\"445.0\" Y=\"0.0\" Z=\"890.0\" A=\"180.0\" B=\"0.0\" C=\"-180.0\" />\r\n"
    "  <AIPos A1=\"0.0012\" A2=\"-90.0003\" A3=\"89.9998\" A4=\"0.0\" A5=\"90.0001\" "
    "A6=\"-0.0005\" />\r\n"
    "  <ASPos A1=\"0.0\" A2=\"-90.0\" A3=\"90.0\" A4=\"0.0\" A5=\"90.0\" A6=\"0.0\" />\r\n"
    "  <EIPos E1=\"0.0\" E2=\"0.0\" E3=\"0.0\" E4=\"0.0\" E5=\"0.0\" E6=\"0.0\" />\r\n"
    "  <MACur A1=\"0.012\" A2=\"-1.3\" A3=\"0.8\" A4=\"0.0\" A5=\"0.1\" A6=\"0.0\" />\r\n"
    "  <Delay D=\"3\" />\r\n"
    "  <Tech C11=\"0.0\" C12=\"0.0\" C13=\"0.0\" C14=\"0.0\" C15=\"0.0\" />\r\n"
    "  <DiL>0</DiL>\r\n"
    "  <Digout o1=\"0\" o2=\"0\" o3=\"0\" />\r\n"
    "  <Source1>0.0</Source1>\r\n"
    "  <IPOC>4208758</IPOC>\r\n"
    "</Rob>\r\n";

// The KR C2's first packet: only the cycle stamp.
const char* const kKrC2FirstPacket = "<Rob TYPE=\"KUKA\"><IPOC>123645634563</IPOC></Rob>";

// A compact packet, attributes in single quotes, an XML declaration and a comment.
const char* const kCompactPacket =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?><!-- from the sim --><Rob TYPE='KUKA'>"
    "<AIPos A6='6' A5='5' A4='4' A3='3' A2='2' A1='1'/><IPOC> 17 </IPOC></Rob>";

std::string valid(
    const std::string& aipos = "A1=\"1\" A2=\"2\" A3=\"3\" A4=\"4\" A5=\"5\" A6=\"6\"",
    const std::string& ipoc = "<IPOC>42</IPOC>") {
  return "<Rob TYPE=\"KUKA\"><AIPos " + aipos + "/>" + ipoc + "</Rob>";
}

TEST(RsiProtocol, ParsesAKrC4Packet) {
  const RobotPacketParse parsed = parseRobotPacket(kKrC4Packet);
  ASSERT_EQ(parsed.status, ParseStatus::Ok) << toString(parsed.status) << " at " << parsed.offset;
  const RobotPacket& p = parsed.packet;
  EXPECT_TRUE(p.has_ist && p.has_sol && p.has_actual && p.has_setpoint && p.has_delay);
  EXPECT_EQ(p.ipoc, 4208758u);
  EXPECT_EQ(p.delay, 3u);
  const Axes actual{0.0012, -90.0003, 89.9998, 0.0, 90.0001, -0.0005};
  const Axes setpoint{0.0, -90.0, 90.0, 0.0, 90.0, 0.0};
  const Axes ist{445.0001, -0.0002, 890.0, 180.0, 0.0, -180.0};
  for (int i = 0; i < kAxisCount; ++i) {
    EXPECT_DOUBLE_EQ(p.actual_deg[i], actual[i]) << "A" << i + 1;
    EXPECT_DOUBLE_EQ(p.setpoint_deg[i], setpoint[i]) << "A" << i + 1;
    EXPECT_DOUBLE_EQ(p.ist[i], ist[i]);
  }
  EXPECT_DOUBLE_EQ(p.sol[0], 445.0);
}

TEST(RsiProtocol, ToleratesTheKrC2FirstPacket) {
  const RobotPacketParse parsed = parseRobotPacket(kKrC2FirstPacket);
  ASSERT_EQ(parsed.status, ParseStatus::Ok);
  EXPECT_EQ(parsed.packet.ipoc, 123645634563u);
  EXPECT_FALSE(parsed.packet.has_actual || parsed.packet.has_setpoint || parsed.packet.has_ist ||
               parsed.packet.has_delay);
}

TEST(RsiProtocol, AcceptsDeclarationsCommentsQuotesAndAttributeOrder) {
  const RobotPacketParse parsed = parseRobotPacket(kCompactPacket);
  ASSERT_EQ(parsed.status, ParseStatus::Ok) << toString(parsed.status) << " at " << parsed.offset;
  EXPECT_EQ(parsed.packet.ipoc, 17u);
  for (int i = 0; i < kAxisCount; ++i) EXPECT_EQ(parsed.packet.actual_deg[i], i + 1.0);
}

TEST(RsiProtocol, SkipsUnknownElementsWithNestedContent) {
  const std::string packet =
      "<Rob TYPE=\"KUKA\"><Vendor a=\"<x>\"><Inner>text<Deeper b='1'/></Inner><!-- c --></Vendor>"
      "<AIPos A1=\"1\" A2=\"2\" A3=\"3\" A4=\"4\" A5=\"5\" A6=\"6\" A7=\"7\" Extra=\"x\"/>"
      "<Flag/><IPOC>9</IPOC><Tail>1</Tail></Rob>";
  // The '<' inside an attribute value is invalid XML even in an unknown element.
  EXPECT_EQ(parseRobotPacket(packet).status, ParseStatus::Malformed);
  std::string fixed = packet;
  fixed.replace(fixed.find("<x>"), 3, "x");
  const RobotPacketParse parsed = parseRobotPacket(fixed);
  ASSERT_EQ(parsed.status, ParseStatus::Ok) << toString(parsed.status) << " at " << parsed.offset;
  EXPECT_EQ(parsed.packet.ipoc, 9u);
  EXPECT_EQ(parsed.packet.actual_deg[5], 6.0);
}

TEST(RsiProtocol, TrailingNulsAndWhitespaceAreFine) {
  std::string padded = valid() + "\r\n";
  padded.append(16, '\0');
  EXPECT_EQ(parseRobotPacket(padded).status, ParseStatus::Ok);
}

struct BadInput {
  const char* name;
  std::string text;
  ParseStatus expected;
};

std::vector<BadInput> badInputs() {
  const std::string ok = valid();
  std::string nul_inside = ok;
  nul_inside[10] = '\0';
  std::string deep = "<Rob TYPE=\"KUKA\">";
  for (int i = 0; i < 12; ++i) deep += "<N>";
  for (int i = 0; i < 12; ++i) deep += "</N>";
  deep += "<IPOC>1</IPOC></Rob>";
  return {
      {"empty", "", ParseStatus::Empty},
      {"huge", std::string(kMaxDatagramBytes + 1, ' '), ParseStatus::TooLarge},
      {"huge_valid_prefix", ok + std::string(kMaxDatagramBytes, ' '), ParseStatus::TooLarge},
      {"binary", "\x01\x02\xff\xfe garbage", ParseStatus::BinaryGarbage},
      {"nul_inside", nul_inside, ParseStatus::BinaryGarbage},
      {"only_nuls", std::string(8, '\0'), ParseStatus::BinaryGarbage},
      {"text", "hello robot", ParseStatus::NotXml},
      {"whitespace", "   \r\n", ParseStatus::NotXml},
      {"wrong_root", "<Sen Type=\"ImFree\"><IPOC>1</IPOC></Sen>", ParseStatus::WrongRoot},
      {"lone_bracket", "<", ParseStatus::Truncated},
      {"open_root", "<Rob", ParseStatus::Truncated},
      {"half", ok.substr(0, ok.size() / 2), ParseStatus::Truncated},
      {"no_end_tag", ok.substr(0, ok.size() - 6), ParseStatus::Truncated},
      {"open_attribute", "<Rob TYPE=\"KUKA", ParseStatus::Truncated},
      {"open_comment", "<Rob><!-- x", ParseStatus::Truncated},
      {"letters", valid("A1=\"abc\" A2=\"2\" A3=\"3\" A4=\"4\" A5=\"5\" A6=\"6\""),
       ParseStatus::BadNumber},
      {"two_points", valid("A1=\"1.0.0\" A2=\"2\" A3=\"3\" A4=\"4\" A5=\"5\" A6=\"6\""),
       ParseStatus::BadNumber},
      {"nan", valid("A1=\"nan\" A2=\"2\" A3=\"3\" A4=\"4\" A5=\"5\" A6=\"6\""),
       ParseStatus::BadNumber},
      {"inf", valid("A1=\"-inf\" A2=\"2\" A3=\"3\" A4=\"4\" A5=\"5\" A6=\"6\""),
       ParseStatus::BadNumber},
      {"overflow", valid("A1=\"1e400\" A2=\"2\" A3=\"3\" A4=\"4\" A5=\"5\" A6=\"6\""),
       ParseStatus::BadNumber},
      {"out_of_range", valid("A1=\"2e6\" A2=\"2\" A3=\"3\" A4=\"4\" A5=\"5\" A6=\"6\""),
       ParseStatus::BadNumber},
      {"empty_number", valid("A1=\"\" A2=\"2\" A3=\"3\" A4=\"4\" A5=\"5\" A6=\"6\""),
       ParseStatus::BadNumber},
      {"hex", valid("A1=\"0x10\" A2=\"2\" A3=\"3\" A4=\"4\" A5=\"5\" A6=\"6\""),
       ParseStatus::BadNumber},
      {"missing_a4", valid("A1=\"1\" A2=\"2\" A3=\"3\" A5=\"5\" A6=\"6\""),
       ParseStatus::MissingAttribute},
      {"delay_without_d", "<Rob><Delay/><IPOC>1</IPOC></Rob>", ParseStatus::MissingAttribute},
      {"duplicate_attribute",
       valid("A1=\"1\" A1=\"1\" A2=\"2\" A3=\"3\" A4=\"4\" A5=\"5\" A6=\"6\""),
       ParseStatus::Duplicate},
      {"duplicate_element", valid().insert(17, "<IPOC>3</IPOC>"), ParseStatus::Duplicate},
      {"missing_ipoc",
       "<Rob TYPE=\"KUKA\"><AIPos A1=\"1\" A2=\"2\" A3=\"3\" A4=\"4\" A5=\"5\" "
       "A6=\"6\"/></Rob>",
       ParseStatus::MissingIpoc},
      {"empty_root", "<Rob TYPE=\"KUKA\"/>", ParseStatus::MissingIpoc},
      {"negative_ipoc", valid(), ParseStatus::BadNumber},  // patched below
      {"ipoc_letters",
       valid("A1=\"1\" A2=\"2\" A3=\"3\" A4=\"4\" A5=\"5\" A6=\"6\"", "<IPOC>12a</IPOC>"),
       ParseStatus::BadNumber},
      {"ipoc_self_closing",
       valid("A1=\"1\" A2=\"2\" A3=\"3\" A4=\"4\" A5=\"5\" A6=\"6\"", "<IPOC/>"),
       ParseStatus::BadNumber},
      {"ipoc_overflow",
       valid("A1=\"1\" A2=\"2\" A3=\"3\" A4=\"4\" A5=\"5\" A6=\"6\"",
             "<IPOC>99999999999999999999999</IPOC>"),
       ParseStatus::BadNumber},
      {"ipoc_nested",
       valid("A1=\"1\" A2=\"2\" A3=\"3\" A4=\"4\" A5=\"5\" A6=\"6\"", "<IPOC><X/>1</IPOC>"),
       ParseStatus::Malformed},
      {"mismatched_end", "<Rob TYPE=\"KUKA\"><IPOC>1</IPOC></Robot>", ParseStatus::Malformed},
      {"mismatched_child", "<Rob><Vendor><A></B></Vendor><IPOC>1</IPOC></Rob>",
       ParseStatus::Malformed},
      {"unquoted", valid("A1=1 A2=\"2\" A3=\"3\" A4=\"4\" A5=\"5\" A6=\"6\""),
       ParseStatus::Malformed},
      {"no_space_between", valid("A1=\"1\"A2=\"2\" A3=\"3\" A4=\"4\" A5=\"5\" A6=\"6\""),
       ParseStatus::Malformed},
      {"stray_text", "<Rob TYPE=\"KUKA\">hello<IPOC>1</IPOC></Rob>", ParseStatus::Malformed},
      {"trailing", ok + "<Rob/>", ParseStatus::Malformed},
      {"two_roots", ok + ok, ParseStatus::Malformed},
      {"too_deep", deep, ParseStatus::TooDeep},
  };
}

TEST(RsiProtocol, RejectsMalformedInputWithTheRightStatus) {
  for (BadInput input : badInputs()) {
    if (std::string(input.name) == "negative_ipoc")
      input.text.replace(input.text.find("<IPOC>42"), 8, "<IPOC>-42");
    const RobotPacketParse parsed = parseRobotPacket(input.text);
    EXPECT_EQ(parsed.status, input.expected) << input.name << ": got '" << toString(parsed.status)
                                             << "', expected '" << toString(input.expected) << "'";
    EXPECT_LE(parsed.offset, input.text.size()) << input.name;
    if (parsed.status != ParseStatus::Ok) {
      EXPECT_EQ(parsed.packet.ipoc, 0u) << input.name;
    }
  }
}

TEST(RsiProtocol, ReportsWhereParsingStopped) {
  const std::string text = valid("A1=\"1\" A2=\"two\" A3=\"3\" A4=\"4\" A5=\"5\" A6=\"6\"");
  const RobotPacketParse parsed = parseRobotPacket(text);
  ASSERT_EQ(parsed.status, ParseStatus::BadNumber);
  EXPECT_TRUE(text.substr(0, parsed.offset).ends_with("A2=\"two\"")) << "offset " << parsed.offset;
}

TEST(RsiProtocol, StatusNamesAreReadable) {
  EXPECT_STREQ(toString(ParseStatus::Ok), "ok");
  EXPECT_STREQ(toString(ParseStatus::MissingIpoc), "missing IPOC");
  EXPECT_STREQ(toString(ParseStatus::Truncated), "truncated");
}

TEST(RsiProtocol, FormatsTheAnswerTheControllerExpects) {
  std::array<char, kMaxAnswerBytes> buffer{};
  const SensorAnswer answer{"ImFree", {1.5, -0.25, 1e-9, -1e-9, 0.0, 90.0}, 4208758};
  const std::size_t size = formatSensorAnswer(answer, buffer);
  EXPECT_EQ(std::string_view(buffer.data(), size),
            "<Sen Type=\"ImFree\"><AK A1=\"1.500000\" A2=\"-0.250000\" A3=\"0.000000\" "
            "A4=\"0.000000\" A5=\"0.000000\" A6=\"90.000000\"/><IPOC>4208758</IPOC></Sen>");
}

TEST(RsiProtocol, AnswerRoundTrip) {
  std::array<char, kMaxAnswerBytes> buffer{};
  const SensorAnswer answer{
      "MySensor_2", {12.3456789, -89.9999994, 0.0000004, 359.5, -0.1, 7}, 18446744073709551615u};
  const std::size_t size = formatSensorAnswer(answer, buffer);
  ASSERT_GT(size, 0u);
  ASSERT_LE(size, kMaxAnswerBytes);
  const SensorAnswerParse parsed = parseSensorAnswer(std::string_view(buffer.data(), size));
  ASSERT_EQ(parsed.status, ParseStatus::Ok) << toString(parsed.status);
  EXPECT_EQ(parsed.answer.type, "MySensor_2");
  EXPECT_EQ(parsed.answer.ipoc, answer.ipoc);
  for (int i = 0; i < kAxisCount; ++i)
    EXPECT_NEAR(parsed.answer.correction_deg[i], answer.correction_deg[i], 0.5e-6 + 1e-12);
}

TEST(RsiProtocol, RefusesToFormatWhatTheControllerCannotTake) {
  std::array<char, kMaxAnswerBytes> buffer{};
  SensorAnswer answer{"ImFree", {}, 1};
  answer.correction_deg[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(formatSensorAnswer(answer, buffer), 0u) << "NaN";
  answer.correction_deg[2] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(formatSensorAnswer(answer, buffer), 0u) << "inf";
  answer.correction_deg[2] = 2 * kMaxAbsValue;
  EXPECT_EQ(formatSensorAnswer(answer, buffer), 0u) << "out of range";
  answer.correction_deg[2] = 0;
  EXPECT_EQ(formatSensorAnswer(answer, std::span<char>(buffer.data(), 40)), 0u) << "small buffer";
  answer.type = "Im Free";
  EXPECT_EQ(formatSensorAnswer(answer, buffer), 0u) << "invalid type";
  answer.type = "";
  EXPECT_EQ(formatSensorAnswer(answer, buffer), 0u) << "empty type";
}

TEST(RsiProtocol, ParsesAnswersStrictly) {
  EXPECT_EQ(parseSensorAnswer("<Sen Type=\"ImFree\"><IPOC>1</IPOC></Sen>").status,
            ParseStatus::MissingCorrection);
  EXPECT_EQ(parseSensorAnswer("<Sen Type=\"ImFree\"><AK A1=\"0\" A2=\"0\" A3=\"0\" A4=\"0\" "
                              "A5=\"0\" A6=\"0\"/></Sen>")
                .status,
            ParseStatus::MissingIpoc);
  const SensorAnswerParse untyped = parseSensorAnswer(
      "<Sen><AK A1=\"0\" A2=\"0\" A3=\"0\" A4=\"0\" A5=\"0\" A6=\"0\"/><Stop>0</Stop>"
      "<IPOC>5</IPOC></Sen>");
  ASSERT_EQ(untyped.status, ParseStatus::Ok);
  EXPECT_TRUE(untyped.answer.type.empty());
  EXPECT_EQ(parseSensorAnswer(kKrC4Packet).status, ParseStatus::WrongRoot);
}

TEST(RsiProtocol, RobotPacketRoundTrip) {
  RobotPacket packet;
  packet.actual_deg = {10.1234564, -90, 90.5, 0.000001, 45, -170};
  packet.setpoint_deg = {10.1234568, -90, 90.5, 0, 45, -170};
  packet.ist = {445.5, -1.25, 890, 180, 0, -180};
  packet.has_actual = packet.has_setpoint = packet.has_ist = packet.has_delay = true;
  packet.delay = 7;
  packet.ipoc = 99;
  for (const bool extras : {false, true}) {
    std::array<char, kMaxDatagramBytes> buffer{};
    const std::size_t size = formatRobotPacket(packet, buffer, extras);
    ASSERT_GT(size, 0u);
    const RobotPacketParse parsed = parseRobotPacket(std::string_view(buffer.data(), size));
    ASSERT_EQ(parsed.status, ParseStatus::Ok) << toString(parsed.status) << " at " << parsed.offset;
    EXPECT_FALSE(parsed.packet.has_sol);
    EXPECT_EQ(parsed.packet.delay, 7u);
    EXPECT_EQ(parsed.packet.ipoc, 99u);
    for (int i = 0; i < kAxisCount; ++i) {
      EXPECT_NEAR(parsed.packet.actual_deg[i], packet.actual_deg[i], 0.5e-6 + 1e-12);
      EXPECT_NEAR(parsed.packet.setpoint_deg[i], packet.setpoint_deg[i], 0.5e-6 + 1e-12);
      EXPECT_NEAR(parsed.packet.ist[i], packet.ist[i], 0.5e-6 + 1e-12);
    }
  }
}

TEST(RsiProtocol, SalvagesTheIpocOfABrokenPacket) {
  const std::string ok = valid();
  EXPECT_EQ(salvageIpoc(ok.substr(10)), 42u);
  EXPECT_EQ(salvageIpoc("\x01\x02<IPOC>77</IPOC>junk"), 77u);
  EXPECT_FALSE(salvageIpoc("<IPOC>77").has_value());
  EXPECT_FALSE(salvageIpoc("<IPOC>7x7</IPOC>").has_value());
  EXPECT_FALSE(salvageIpoc("").has_value());
  EXPECT_FALSE(salvageIpoc(std::string(kMaxDatagramBytes + 1, 'x')).has_value());
}

TEST(RsiProtocol, SenTypeRules) {
  EXPECT_TRUE(isValidSenType("ImFree"));
  EXPECT_TRUE(isValidSenType("A_1"));
  EXPECT_FALSE(isValidSenType(""));
  EXPECT_FALSE(isValidSenType("a\"b"));
  EXPECT_FALSE(isValidSenType(std::string(33, 'a')));
}

}  // namespace
}  // namespace hg::rsi
