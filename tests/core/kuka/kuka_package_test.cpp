// The KUKA package generator (core/kuka/kuka_package.hpp): every XML file well-formed (tinyxml2),
// the ETHERNET configuration matching what our server parses and answers, AXISCORR equal to the
// model's joint limits relative to the start pose (the bundled KR 5 and a 6-joint arm with other
// limits), AXISCORRMON just outside them, and the KRL passing the project's KRL check.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <cmath>
#include <map>

#include "core/common/error.hpp"
#include "core/kinematics/home_pose.hpp"
#include "core/kuka/kuka_package.hpp"
#include "core/link/rsi_ethernet_config.hpp"
#include "core/model/model_loader.hpp"
#include "core/trajectory/krl_export.hpp"
#include "tests/support/error_text.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/test_paths.hpp"

namespace hg {
namespace {

using testing::ElementsAre;
using testing::HasSubstr;
constexpr double kDeg = 180.0 / M_PI;

const test::TestRobot& otherArm() {
  static const test::TestRobot robot = [] {
    test::TestRobot r;
    r.model = loadRobotModel(test::dataDir() / "robots/six_dof_other_limits.urdf");
    r.chain = findChain(r.model);
    r.kinematics = KinematicModel::build(r.model, r.chain);
    return r;
  }();
  return robot;
}

KukaPackageSettings settingsFor(const test::TestRobot& robot, int rsi, int cycle_ms = 4) {
  KukaPackageSettings s;
  s.pc_address = "192.168.1.10";
  s.port = 49153;
  s.rsi_version = rsi;
  s.cycle_ms = cycle_ms;
  s.robot_name = robot.model.name;
  s.start = homePose(robot.model, robot.kinematics).q;  // what the CLI and the app pass
  return s;
}

const KukaPackageFile& file(const KukaPackage& p, const std::string& name) {
  for (const KukaPackageFile& f : p.files)
    if (f.name == name) return f;
  static const KukaPackageFile none;
  ADD_FAILURE() << "no file " << name;
  return none;
}

/// Parameter name → value of every <Parameter>/<rSIParameter> in an RSI context document.
std::map<std::string, std::string> parameters(const tinyxml2::XMLElement* e,
                                              std::map<std::string, std::string> out = {}) {
  for (; e != nullptr; e = e->NextSiblingElement()) {
    const std::string name = e->Name();
    if (name == "Parameter" && e->Attribute("Name") && e->Attribute("ParamValue"))
      out[e->Attribute("Name")] = e->Attribute("ParamValue");
    out = parameters(e->FirstChildElement(), out);
  }
  return out;
}

std::map<std::string, std::string> contextParameters(const std::string& text) {
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.Parse(text.c_str()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  return parameters(doc.RootElement());
}

void expectWellFormed(const KukaPackage& package) {
  for (const KukaPackageFile& f : package.files) {
    if (f.name.find(".xml") == std::string::npos && f.name.find(".rsi") == std::string::npos)
      continue;
    tinyxml2::XMLDocument doc;
    EXPECT_EQ(doc.Parse(f.text.c_str()), tinyxml2::XML_SUCCESS) << f.name << ": " << doc.ErrorStr();
  }
}

/// AXISCORR in the context equals the model's limits relative to the start pose (deg), and
/// AXISCORRMON lies just outside.
void expectLimits(const std::map<std::string, std::string>& params, const KinematicModel& model,
                  const Eigen::VectorXd& start) {
  for (int i = 0; i < 6; ++i) {
    const std::string axis = "A" + std::to_string(i + 1);
    ASSERT_TRUE(params.count("LowerLim" + axis)) << axis;
    const double lower = std::stod(params.at("LowerLim" + axis));
    const double upper = std::stod(params.at("UpperLim" + axis));
    EXPECT_NEAR(lower, (model.lower[i] - start[i]) * kDeg, 1e-4) << axis;
    EXPECT_NEAR(upper, (model.upper[i] - start[i]) * kDeg, 1e-4) << axis;
    EXPECT_GE(lower, (model.lower[i] - start[i]) * kDeg - 1e-9) << axis << ": never wider";
    EXPECT_LE(upper, (model.upper[i] - start[i]) * kDeg + 1e-9) << axis << ": never wider";
    const double monitor = std::stod(params.at("Max" + axis));
    EXPECT_NEAR(monitor, std::max(-lower, upper) + 1.0, 1e-9) << axis;
  }
}

TEST(KukaPackage, Kr5Rsi4FilesMatchOurServerAndTheModelsLimits) {
  const auto& kr5 = test::kr5();
  const KukaPackage p = generateKukaPackage(kr5.kinematics, settingsFor(kr5, 4));
  std::vector<std::string> names;
  for (const auto& f : p.files) names.push_back(f.name);
  EXPECT_THAT(names, ElementsAre("handguide_rsi_ethernet.xml", "handguide_rsi.rsix",
                                 "handguide_rsi.src", "handguide_rsi.dat", "INSTALL.txt"));
  expectWellFormed(p);

  // The ETHERNET configuration: the given address and port, our Type and elements.
  const std::string& ethernet = file(p, "handguide_rsi_ethernet.xml").text;
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(ethernet.c_str()), tinyxml2::XML_SUCCESS);
  const auto* config = doc.RootElement()->FirstChildElement("CONFIG");
  EXPECT_STREQ(config->FirstChildElement("IP_NUMBER")->GetText(), "192.168.1.10");
  EXPECT_STREQ(config->FirstChildElement("PORT")->GetText(), "49153");
  EXPECT_STREQ(config->FirstChildElement("SENTYPE")->GetText(), RsiLinkSettings{}.sen_type.c_str());
  EXPECT_STREQ(config->FirstChildElement("ONLYSEND")->GetText(), "FALSE");
  const RsiEthernetConfig parsed = parseRsiEthernetConfig(ethernet);
  EXPECT_THAT(checkRsiEthernetConfigForServer(parsed), ElementsAre());
  std::vector<std::string> sent;
  for (const auto& e : sentElements(parsed)) sent.push_back(e.name);
  EXPECT_THAT(sent, ElementsAre("RIst", "RSol", "AIPos", "ASPos", "Delay"));
  const auto received = receivedElements(parsed);
  ASSERT_EQ(received.size(), 1u);
  EXPECT_EQ(received[0].name, "AK");
  EXPECT_THAT(received[0].attributes, ElementsAre("A1", "A2", "A3", "A4", "A5", "A6"));
  for (const auto& e : parsed.receive) EXPECT_EQ(e.holdon, 1) << e.tag;

  // The context: the ETHERNET object reads that file with the Timeout; AXISCORR = the limits.
  const auto params = contextParameters(file(p, "handguide_rsi.rsix").text);
  EXPECT_EQ(params.at("ConfigFile"), "handguide_rsi_ethernet.xml");
  EXPECT_EQ(params.at("Timeout"), "100");
  const Eigen::VectorXd home = homePose(kr5.model, kr5.kinematics).q;
  ASSERT_EQ(home.size(), 6);
  EXPECT_NEAR(home[1] * kDeg, -90, 1e-12);
  EXPECT_NEAR(home[2] * kDeg, 90, 1e-12);
  EXPECT_NEAR(home[4] * kDeg, 90, 1e-12);
  expectLimits(params, kr5.kinematics, home);
  EXPECT_NEAR(std::stod(params.at("LowerLimA2")), -90.0, 1e-9);  // −180° − (−90°)
  EXPECT_NEAR(std::stod(params.at("UpperLimA2")), 155.0, 1e-9);  // 65° − (−90°)

  // KRL: passes the project's check, moves to the start pose, runs RSI in absolute mode.
  const std::vector<KrlFile> krl = {{"handguide_rsi.src", file(p, "handguide_rsi.src").text},
                                    {"handguide_rsi.dat", file(p, "handguide_rsi.dat").text}};
  EXPECT_THAT(checkKrlProgram(krl), ElementsAre());
  const std::string& src = krl[0].text;
  EXPECT_THAT(src, HasSubstr("PTP XHG_START\r\n"));
  EXPECT_THAT(src, HasSubstr("RET = RSI_CREATE(\"handguide_rsi\",CONTID,TRUE)\r\n"));
  EXPECT_THAT(src, HasSubstr("RET = RSI_ON(#ABSOLUTE)\r\n"));
  EXPECT_THAT(src, HasSubstr("RSI_MOVECORR()\r\n"));
  EXPECT_THAT(src, HasSubstr("RET = RSI_OFF()\r\n"));
  EXPECT_LT(src.find("PTP XHG_START"), src.find("RSI_ON"));
  EXPECT_THAT(krl[1].text,
              HasSubstr("DECL E6AXIS XHG_START={A1 0.0000,A2 -90.0000,A3 90.0000,A4 0.0000,"
                        "A5 90.0000,A6 0.0000,E1 0.0000"));

  const std::string& install = file(p, "INSTALL.txt").text;
  EXPECT_THAT(install, HasSubstr("C:\\KRC\\ROBOTER\\Config\\User\\Common\\SensorInterface"));
  EXPECT_THAT(install, HasSubstr("KRC:\\R1\\Program"));
  EXPECT_THAT(install, HasSubstr("handguide-cli serve --robot rsi:192.168.1.10:49153\n"));
  EXPECT_EQ(p.serve_command, "handguide-cli serve --robot rsi:192.168.1.10:49153");
}

TEST(KukaPackage, Rsi3WritesTheThreeContextFilesAnd12MsUsesIpo) {
  const auto& kr5 = test::kr5();
  const KukaPackage p = generateKukaPackage(kr5.kinematics, settingsFor(kr5, 3, 12));
  std::vector<std::string> names;
  for (const auto& f : p.files) names.push_back(f.name);
  EXPECT_THAT(names, ElementsAre("handguide_rsi_ethernet.xml", "handguide_rsi.rsi",
                                 "handguide_rsi.rsi.xml", "handguide_rsi.rsi.diagram",
                                 "handguide_rsi.src", "handguide_rsi.dat", "INSTALL.txt"));
  expectWellFormed(p);
  const Eigen::VectorXd home = homePose(kr5.model, kr5.kinematics).q;
  expectLimits(contextParameters(file(p, "handguide_rsi.rsi.xml").text), kr5.kinematics, home);
  // The RSIVisual model holds the same values (rSIParameter name/value).
  tinyxml2::XMLDocument model;
  ASSERT_EQ(model.Parse(file(p, "handguide_rsi.rsi").text.c_str()), tinyxml2::XML_SUCCESS);
  int limits = 0;
  for (const auto* element =
           model.RootElement()->FirstChildElement("rSIObjects")->FirstChildElement();
       element; element = element->NextSiblingElement())
    for (const auto* param = element->FirstChildElement("rSIParameters")->FirstChildElement();
         param; param = param->NextSiblingElement())
      if (std::string(param->Attribute("name")) == "UpperLimA2") {
        EXPECT_NEAR(std::stod(param->Attribute("value")), 155.0, 1e-9);
        ++limits;
      }
  EXPECT_EQ(limits, 1);
  const std::string& src = file(p, "handguide_rsi.src").text;
  EXPECT_THAT(src, HasSubstr("RET = RSI_ON(#ABSOLUTE,#IPO)\r\n"));
  EXPECT_THAT(checkKrlProgram({{"handguide_rsi.src", src},
                               {"handguide_rsi.dat", file(p, "handguide_rsi.dat").text}}),
              ElementsAre());
  EXPECT_EQ(p.serve_command, "handguide-cli serve --robot rsi:192.168.1.10:49153 --cycle-ms 12");
}

TEST(KukaPackage, AnotherArmsLimitsRelativeToItsHomeAndToAGivenStart) {
  const auto& arm = otherArm();
  ASSERT_EQ(arm.kinematics.dof(), 6);
  KukaPackageSettings s = settingsFor(arm, 4);
  // Its home: no SRDF beside it, so zeros clamped into the limits (all inside here).
  const KukaPackage home = generateKukaPackage(arm.kinematics, s);
  expectLimits(contextParameters(file(home, "handguide_rsi.rsix").text), arm.kinematics,
               Eigen::VectorXd::Zero(6));
  // A given start pose.
  Eigen::VectorXd start(6);
  start << 0.5, -1.0, 1.2, -2.0, 0.3, 4.0;
  s.start = start;
  s.model_file = "arm.urdf";
  const KukaPackage p = generateKukaPackage(arm.kinematics, s);
  expectWellFormed(p);
  expectLimits(contextParameters(file(p, "handguide_rsi.rsix").text), arm.kinematics, start);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(p.start_deg[i], start[i] * kDeg, 1e-12);
  EXPECT_THAT(checkKrlProgram({{"handguide_rsi.src", file(p, "handguide_rsi.src").text},
                               {"handguide_rsi.dat", file(p, "handguide_rsi.dat").text}}),
              ElementsAre());
  EXPECT_EQ(p.serve_command, "handguide-cli serve arm.urdf --robot rsi:192.168.1.10:49153");
}

TEST(KukaPackage, ValidationNamesTheSetting) {
  const auto& kr5 = test::kr5();
  KukaPackageSettings s = settingsFor(kr5, 4);
  EXPECT_EQ(test::errorText(validateKukaPackage(test::sevenDof().kinematics, s)),
            "the model has 7 joints; KUKA RSI axis correction needs 6 (A1..A6)");
  s.pc_address = "192.168.1";
  EXPECT_EQ(test::errorText(validateKukaPackage(kr5.kinematics, s)),
            "pc_address = '192.168.1' must be an IPv4 address (the PC's RSI address)");
  s = settingsFor(kr5, 5);
  EXPECT_EQ(test::errorText(validateKukaPackage(kr5.kinematics, s)),
            "rsi_version = 5 must be 3 or 4");
  s = settingsFor(kr5, 4, 8);
  EXPECT_EQ(test::errorText(validateKukaPackage(kr5.kinematics, s)),
            "cycle_ms = 8 must be 4 (#IPO_FAST) or 12 (#IPO)");
  s = settingsFor(kr5, 4);
  s.start = Eigen::VectorXd::Zero(6);
  s.start[1] = 2.0;  // beyond A2's 65°
  EXPECT_THAT(test::errorText(validateKukaPackage(kr5.kinematics, s)),
              HasSubstr("start[joint_a2] = 114.5916 deg must lie inside the joint's limits"));
  EXPECT_THROW(generateKukaPackage(kr5.kinematics, s), LoadError);
}

TEST(KukaPackage, WritesEveryFileIntoTheFolderOrNamesTheFolder) {
  const KukaPackage package =
      generateKukaPackage(test::kr5().kinematics, settingsFor(test::kr5(), 4));
  const std::filesystem::path folder =
      test::writeTemp("kuka_write/.keep", "").parent_path() / "a/b";
  std::filesystem::remove_all(folder);
  const std::vector<std::filesystem::path> written = writeKukaPackage(package, folder);
  ASSERT_EQ(written.size(), package.files.size());
  for (std::size_t i = 0; i < written.size(); ++i) {
    EXPECT_EQ(written[i], folder / package.files[i].name);
    EXPECT_EQ(test::readText(written[i]), package.files[i].text) << package.files[i].name;
  }
  // Below a regular file no folder can be made: the error names it, and nothing is written.
  const std::filesystem::path blocker = test::writeTemp("kuka_write/blocker", "x");
  try {
    writeKukaPackage(package, blocker / "kuka");
    ADD_FAILURE() << "wrote below a file";
  } catch (const LoadError& e) {
    EXPECT_THAT(e.what(), testing::StartsWith((blocker / "kuka").string() +
                                              ": folder: cannot create the folder: "));
  }
}

TEST(KukaPackage, TheKrlCheckCatchesABrokenRsiProgram) {
  const auto& kr5 = test::kr5();
  const KukaPackage p = generateKukaPackage(kr5.kinematics, settingsFor(kr5, 4));
  const auto broken = [&](const std::string& from, const std::string& to) {
    std::string src = file(p, "handguide_rsi.src").text;
    const auto at = src.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    src.replace(at, from.size(), to);
    return checkKrlProgram(
        {{"handguide_rsi.src", src}, {"handguide_rsi.dat", file(p, "handguide_rsi.dat").text}});
  };
  EXPECT_THAT(broken("DECL INT RET\r\n", ""),
              testing::Contains(HasSubstr("variable RET is not declared (DECL INT)")));
  EXPECT_THAT(broken("ENDIF\r\n", ""), testing::Contains(HasSubstr("IF without ENDIF")));
  EXPECT_THAT(broken("RSI_ON(#ABSOLUTE)", "RSI_ON(#ABS)"),
              testing::Contains(HasSubstr("unexpected statement: RET = RSI_ON(#ABS)")));
  EXPECT_THAT(broken("PTP XHG_START", "PTP XHG_HOME"),
              testing::Contains(HasSubstr("point XHG_HOME is not declared")));
}

TEST(RsiEthernetConfig, ASimulatedPacketFromTheLayoutParsesAndAnswersAreChecked) {
  const RsiEthernetConfig config = handGuideEthernetConfig("127.0.0.1", 49152);
  const auto layout = sentElements(config);
  rsi::RobotPacket packet;
  packet.actual_deg = {1, -90, 90, 0, 90, 0.5};
  packet.setpoint_deg = packet.actual_deg;
  packet.ist = {815, 0, 1000, 0, 90, 0};
  packet.sol = packet.ist;
  packet.has_actual = packet.has_setpoint = packet.has_ist = packet.has_sol = true;
  packet.delay = 7;
  packet.ipoc = 123456;
  std::array<char, rsi::kMaxDatagramBytes> out{};
  const std::size_t size = formatConfiguredRobotPacket(packet, layout, out);
  ASSERT_GT(size, 0u);
  const rsi::RobotPacketParse parsed = rsi::parseRobotPacket(std::string_view(out.data(), size));
  ASSERT_EQ(parsed.status, rsi::ParseStatus::Ok);
  EXPECT_TRUE(parsed.packet.has_actual && parsed.packet.has_setpoint && parsed.packet.has_ist &&
              parsed.packet.has_sol && parsed.packet.has_delay);
  EXPECT_EQ(parsed.packet.delay, 7u);
  EXPECT_EQ(parsed.packet.ipoc, 123456u);
  EXPECT_DOUBLE_EQ(parsed.packet.actual_deg[5], 0.5);

  rsi::SensorAnswer answer;
  answer.ipoc = 123456;
  std::array<char, rsi::kMaxAnswerBytes> text{};
  const std::size_t n = rsi::formatSensorAnswer(answer, text);
  const std::string_view sent(text.data(), n);
  EXPECT_TRUE(answerCarries(sent, receivedElements(config)));
  RsiEthernetConfig cartesian = config;
  cartesian.receive.push_back({"RKorr.X", "DOUBLE", "7", 1});
  EXPECT_FALSE(answerCarries(sent, receivedElements(cartesian)));
}

TEST(RsiEthernetConfig, ErrorsNameTheFileElementAndValue) {
  const std::string good = formatRsiEthernetConfig(handGuideEthernetConfig("10.0.0.2", 49152));
  EXPECT_EQ(parseRsiEthernetConfig(good, "a.xml").ip_number, "10.0.0.2");
  std::string bad = good;
  bad.replace(bad.find("49152"), 5, "70000");
  try {
    parseRsiEthernetConfig(bad, "a.xml");
    FAIL() << "accepted port 70000";
  } catch (const LoadError& e) {
    EXPECT_STREQ(e.what(), "a.xml:4: PORT: '70000' must be a port in 1..65535");
  }
  bad = good;
  bad.replace(bad.find("10.0.0.2"), 8, "pc.local");
  EXPECT_THROW(parseRsiEthernetConfig(bad, "a.xml"), LoadError);
}

}  // namespace
}  // namespace hg
