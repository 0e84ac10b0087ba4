#include "core/model/xacro.hpp"

#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <sstream>

#include "core/common/error.hpp"
#include "tests/support/test_paths.hpp"

namespace hg {
namespace {

namespace fs = std::filesystem;

const char* const kHeader = R"(<?xml version="1.0"?>
)";

/// A folder of its own for every test, so fixture files never collide.
std::string testFolder() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return std::string("xacro/") + info->test_suite_name() + "_" + info->name() + "/";
}

fs::path writeXacro(const std::string& text, const std::string& name = "robot.xacro") {
  return test::writeTemp(testFolder() + name, text);
}

PackageResolver fakeResolver() {
  PackagePathSettings settings;
  settings.package_paths = {test::dataDir() / "xacro"};
  settings.use_ros_package_path = false;
  return PackageResolver(settings, {});
}

std::string expandFile(const fs::path& file, const XacroSettings& settings = {}) {
  return expandXacro(file, fakeResolver(), settings);
}

std::string expandText(const std::string& text, const XacroSettings& settings = {}) {
  return expandFile(writeXacro(text), settings);
}

/// The root element printed compactly: whitespace between tags and indentation do not matter.
std::string canonical(const std::string& xml) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str()) != tinyxml2::XML_SUCCESS || !doc.RootElement())
    return std::string("unparsable XML (") + doc.ErrorStr() + "):\n" + xml;
  tinyxml2::XMLPrinter printer(nullptr, /*compact=*/true);
  doc.RootElement()->Accept(&printer);
  return printer.CStr();
}

/// Expands `body` inside <robot> and compares with `expected_body` inside <robot>.
void expectExpansion(const std::string& body, const std::string& expected_body,
                     const XacroSettings& settings = {}) {
  const std::string source = std::string(kHeader) +
                             "<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n" +
                             body + "\n</robot>\n";
  EXPECT_EQ(canonical(expandText(source, settings)),
            canonical("<robot name=\"r\">" + expected_body + "</robot>"))
      << "source:\n"
      << source;
}

/// The value of `${expr}` as xacro prints it.
std::string valueOf(const std::string& expr, const std::string& properties = "") {
  const std::string out =
      expandText(std::string(kHeader) + "<robot xmlns:xacro=\"http://www.ros.org/wiki/xacro\">" +
                 properties + "<v x=\"${" + expr + "}\"/></robot>");
  tinyxml2::XMLDocument doc;
  doc.Parse(out.c_str());
  const tinyxml2::XMLElement* v =
      doc.RootElement() ? doc.RootElement()->FirstChildElement("v") : nullptr;
  return v && v->Attribute("x") ? v->Attribute("x") : "<no output>";
}

std::string errorOf(const fs::path& file, const XacroSettings& settings = {}) {
  try {
    expandFile(file, settings);
  } catch (const LoadError& error) {
    return error.what();
  }
  return "<no error>";
}

/// Writes `text` (line 1 is the XML declaration) and expects "<file>:<line>: <rest>".
void expectError(const std::string& text, int line, const std::string& rest) {
  const fs::path file = writeXacro(text);
  EXPECT_EQ(errorOf(file), file.string() + ":" + std::to_string(line) + ": " + rest);
}

// ---------------------------------------------------------------------------------------------
// Properties

TEST(XacroProperty, SubstitutesInAttributesAndText) {
  expectExpansion(R"(
    <xacro:property name="width" value="0.25"/>
    <xacro:property name="label" value="arm"/>
    <link name="${label}_base"><note>width ${width} m</note></link>)",
                  R"(<link name="arm_base"><note>width 0.25 m</note></link>)");
}

TEST(XacroProperty, IsEvaluatedLazilySoLaterDefinitionsCount) {
  expectExpansion(R"(
    <xacro:property name="double_length" value="${length * 2}"/>
    <xacro:property name="length" value="3"/>
    <v x="${double_length}"/>)",
                  R"(<v x="6"/>)");
}

TEST(XacroProperty, NumbersPrintAsPythonDoes) {
  EXPECT_EQ(valueOf("0.5*2"), "1.0");
  EXPECT_EQ(valueOf("1+2"), "3");
  EXPECT_EQ(valueOf("7/2"), "3.5");
  EXPECT_EQ(valueOf("10/5"), "2.0");
  EXPECT_EQ(valueOf("pi"), "3.141592653589793");
  EXPECT_EQ(valueOf("0.1+0.2"), "0.30000000000000004");
  EXPECT_EQ(valueOf("1e-5"), "1e-05");
  EXPECT_EQ(valueOf("0.0001"), "0.0001");
  EXPECT_EQ(valueOf("1e16"), "1e+16");
  EXPECT_EQ(valueOf("1e15"), "1000000000000000.0");
  EXPECT_EQ(valueOf("-1.5e-7"), "-1.5e-07");
  EXPECT_EQ(valueOf("-0.0"), "-0.0");
  EXPECT_EQ(valueOf("2**10"), "1024");
  EXPECT_EQ(valueOf("x", R"(<xacro:property name="x" value="0.10"/>)"), "0.1");
  EXPECT_EQ(valueOf("x", R"(<xacro:property name="x" value="+5"/>)"), "5");
  EXPECT_EQ(valueOf("x", R"(<xacro:property name="x" value="1 2 3"/>)"), "1 2 3");
  EXPECT_EQ(valueOf("x", R"(<xacro:property name="x" value="'quoted'"/>)"), "quoted");
  EXPECT_EQ(valueOf("x", R"(<xacro:property name="x" value="true"/>)"), "True");
}

TEST(XacroProperty, PrintedFloatsParseBackExactly) {
  // Seeded property test: any double survives ${x} unchanged, and the text is Python's repr
  // (fixed notation between 1e-4 and 1e16).
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> mantissa(-10.0, 10.0);
  std::uniform_int_distribution<int> exponent(-12, 20);
  std::vector<double> values;
  std::string body;
  for (int k = 0; k < 300; ++k) {
    const double x = mantissa(rng) * std::pow(10.0, exponent(rng));
    values.push_back(x);
    char text[40];
    std::snprintf(text, sizeof(text), "%.17e", x);  // never reads as an int
    body += "<xacro:property name=\"p" + std::to_string(k) + "\" value=\"" + text +
            "\"/><v x=\"${p" + std::to_string(k) + "}\"/>";
  }
  const std::string out =
      expandText(std::string(kHeader) + "<robot xmlns:xacro=\"http://www.ros.org/wiki/xacro\">" +
                 body + "</robot>");
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(out.c_str()), tinyxml2::XML_SUCCESS);
  size_t k = 0;
  for (const auto* v = doc.RootElement()->FirstChildElement("v"); v;
       v = v->NextSiblingElement("v"), ++k) {
    ASSERT_LT(k, values.size());
    const std::string text = v->Attribute("x");
    std::istringstream stream(text);
    stream.imbue(std::locale::classic());
    double parsed = 0.0;
    stream >> parsed;
    EXPECT_EQ(parsed, values[k]) << text;
    const double magnitude = std::fabs(values[k]);
    const bool fixed = magnitude >= 1e-4 && magnitude < 1e16;
    EXPECT_EQ(text.find('e') == std::string::npos, fixed) << text;
    if (fixed) {
      EXPECT_NE(text.find('.'), std::string::npos) << text;
    }
  }
  EXPECT_EQ(k, values.size());
}

TEST(XacroProperty, SeveralPartsConcatenate) {
  expectExpansion(R"(
    <xacro:property name="prefix" value="left_"/>
    <xacro:property name="n" value="3"/>
    <link name="${prefix}link_${n}" xyz="${n/2} 0 ${n*0.5}"/>)",
                  R"(<link name="left_link_3" xyz="1.5 0 1.5"/>)");
}

TEST(XacroProperty, DoubleDollarIsALiteral) {
  expectExpansion(R"xml(
    <xacro:property name="x" value="1"/>
    <v a="$${x}" b="$$(find fake_robot_support)" c="cost: $5" d="$$$${x}"/>)xml",
                  R"xml(<v a="${x}" b="$(find fake_robot_support)" c="cost: $5" d="$$${x}"/>)xml");
}

TEST(XacroProperty, BlockPropertyIsInsertedWhereUsed) {
  expectExpansion(R"(
    <xacro:property name="z" value="0.1"/>
    <xacro:property name="tool_origin">
      <origin xyz="0 0 ${z}" rpy="0 0 0"/>
      <!-- flange -->
    </xacro:property>
    <joint name="a"><xacro:insert_block name="tool_origin"/></joint>
    <joint name="b"><xacro:insert_block name="tool_origin"/></joint>)",
                  R"(<joint name="a"><origin xyz="0 0 0.1" rpy="0 0 0"/><!-- flange --></joint>
                     <joint name="b"><origin xyz="0 0 0.1" rpy="0 0 0"/><!-- flange --></joint>)");
}

TEST(XacroProperty, DefaultOnlyAppliesWhenUndefined) {
  expectExpansion(R"(
    <xacro:property name="a" value="1"/>
    <xacro:property name="a" default="2"/>
    <xacro:property name="b" default="3"/>
    <v a="${a}" b="${b}"/>)",
                  R"(<v a="1" b="3"/>)");
}

TEST(XacroProperty, MacroLocalPropertiesStayLocalUnlessScopedOut) {
  expectExpansion(R"(
    <xacro:property name="x" value="global"/>
    <xacro:macro name="m">
      <xacro:property name="x" value="local"/>
      <xacro:property name="y" value="${x}_y" scope="parent"/>
      <xacro:property name="z" value="zz" scope="global"/>
      <inside x="${x}"/>
    </xacro:macro>
    <xacro:m/>
    <after x="${x}" y="${y}" z="${z}"/>)",
                  R"(<inside x="local"/><after x="global" y="local_y" z="zz"/>)");
}

// ---------------------------------------------------------------------------------------------
// Expressions

TEST(XacroExpression, ArithmeticFollowsPythonPrecedenceAndSemantics) {
  EXPECT_EQ(valueOf("2+3*4"), "14");
  EXPECT_EQ(valueOf("(2+3)*4"), "20");
  EXPECT_EQ(valueOf("-2**2"), "-4");
  EXPECT_EQ(valueOf("2**-1"), "0.5");
  EXPECT_EQ(valueOf("2**3**2"), "512");
  EXPECT_EQ(valueOf("7//2"), "3");
  EXPECT_EQ(valueOf("-7//2"), "-4");
  EXPECT_EQ(valueOf("-7%3"), "2");
  EXPECT_EQ(valueOf("7.5%2"), "1.5");
  EXPECT_EQ(valueOf("- -1"), "1");
  EXPECT_EQ(valueOf("1 - 2 - 3"), "-4");
  EXPECT_EQ(valueOf("12 / 4 / 3"), "1.0");
  EXPECT_EQ(valueOf("True + 1"), "2");
}

TEST(XacroExpression, ComparisonsAndLogic) {
  EXPECT_EQ(valueOf("1 < 2 and 2 < 3"), "True");
  EXPECT_EQ(valueOf("1 < 2 < 3"), "True");
  EXPECT_EQ(valueOf("3 > 2 > 2"), "False");
  EXPECT_EQ(valueOf("not 1 == 1"), "False");
  EXPECT_EQ(valueOf("1 != 1.0"), "False");
  EXPECT_EQ(valueOf("2 >= 2 and 1 <= 0"), "False");
  EXPECT_EQ(valueOf("0 or 'x'"), "x");
  EXPECT_EQ(valueOf("1 and 0.0"), "0.0");
  EXPECT_EQ(valueOf("'a' < 'b'"), "True");
  EXPECT_EQ(valueOf("'1' == 1"), "False");
  EXPECT_EQ(valueOf("true and not false"), "True");
  EXPECT_EQ(valueOf("True or undefined_name"), "True");  // short-circuit
}

TEST(XacroExpression, ConditionalEvaluatesOnlyTheChosenBranch) {
  const std::string zero = R"(<xacro:property name="x" value="0"/>)";
  EXPECT_EQ(valueOf("1/x if x != 0 else -1", zero), "-1");
  EXPECT_EQ(valueOf("'pos' if x > 0 else 'neg' if x < 0 else 'zero'", zero), "zero");
  EXPECT_EQ(valueOf("(1 if x else 2) * 10", zero), "20");
}

TEST(XacroExpression, MathFunctionsAndConstants) {
  EXPECT_EQ(valueOf("radians(90)"), "1.5707963267948966");
  EXPECT_EQ(valueOf("radians(-170)"), "-2.9670597283903604");
  EXPECT_EQ(valueOf("degrees(pi)"), "180.0");
  EXPECT_EQ(valueOf("sqrt(2)"), "1.4142135623730951");
  EXPECT_EQ(valueOf("atan2(1, 1)"), "0.7853981633974483");
  EXPECT_EQ(valueOf("sin(0)"), "0.0");
  EXPECT_EQ(valueOf("cos(0)"), "1.0");
  EXPECT_EQ(valueOf("tan(0)"), "0.0");
  EXPECT_EQ(valueOf("asin(1)"), "1.5707963267948966");
  EXPECT_EQ(valueOf("acos(1)"), "0.0");
  EXPECT_EQ(valueOf("atan(0)"), "0.0");
  EXPECT_EQ(valueOf("floor(2.7)"), "2");
  EXPECT_EQ(valueOf("ceil(2.1)"), "3");
  EXPECT_EQ(valueOf("floor(-2.5)"), "-3");
  EXPECT_EQ(valueOf("abs(-3)"), "3");
  EXPECT_EQ(valueOf("abs(-0.5)"), "0.5");
  EXPECT_EQ(valueOf("pow(2, 3)"), "8.0");
  EXPECT_EQ(valueOf("exp(0)"), "1.0");
  EXPECT_EQ(valueOf("log(e)"), "1.0");
  EXPECT_EQ(valueOf("log(8, 2)"), "3.0");
  EXPECT_EQ(valueOf("min(3, 1, 2)"), "1");
  EXPECT_EQ(valueOf("max(1, 2.5)"), "2.5");
  EXPECT_EQ(valueOf("math.pi / 2"), "1.5707963267948966");
  EXPECT_EQ(valueOf("int('42') + float('0.5')"), "42.5");
  EXPECT_EQ(valueOf("'link_' + str(3)"), "link_3");
}

TEST(XacroExpression, StringsAndBooleans) {
  EXPECT_EQ(valueOf("'a' + &quot;b&quot;"), "ab");
  EXPECT_EQ(valueOf("'ab' * 2"), "abab");
  EXPECT_EQ(valueOf("True"), "True");
  EXPECT_EQ(valueOf("false"), "False");
  EXPECT_EQ(valueOf("name == 'kr5'", R"(<xacro:property name="name" value="kr5"/>)"), "True");
}

// ---------------------------------------------------------------------------------------------
// Conditionals

TEST(XacroConditional, IfAndUnlessAcceptBooleansNumbersAndExpressions) {
  expectExpansion(R"(
    <xacro:property name="n" value="2"/>
    <xacro:if value="true"><a/></xacro:if>
    <xacro:if value="false"><b/></xacro:if>
    <xacro:if value="1"><c/></xacro:if>
    <xacro:if value="0"><d/></xacro:if>
    <xacro:if value="${n > 1}"><e/></xacro:if>
    <xacro:unless value="${n > 1}"><f/></xacro:unless>
    <xacro:unless value="False"><g/></xacro:unless>
    <xacro:if value="${n}"><h/></xacro:if>)",
                  "<a/><c/><e/><g/><h/>");
}

// ---------------------------------------------------------------------------------------------
// Macros

TEST(XacroMacro, ParametersAndDefaults) {
  expectExpansion(R"(
    <xacro:macro name="box_link" params="name size:=0.5 axis:='0 0 1' rgba:=${default_rgba}">
      <link name="${name}" size="${size * 2}" axis="${axis}" rgba="${rgba}"/>
    </xacro:macro>
    <xacro:property name="default_rgba" value="1 0 0 1"/>
    <xacro:box_link name="a"/>
    <xacro:box_link name="b" size="1" axis="1 0 0" rgba="0 0 1 1"/>)",
                  R"(<link name="a" size="1.0" axis="0 0 1" rgba="1 0 0 1"/>
                     <link name="b" size="2" axis="1 0 0" rgba="0 0 1 1"/>)");
}

TEST(XacroMacro, CaretForwardsFromTheOuterScope) {
  expectExpansion(R"(
    <xacro:macro name="inner" params="prefix:=^ scale:=^|10">
      <link name="${prefix}link" scale="${scale}"/>
    </xacro:macro>
    <xacro:macro name="outer" params="prefix scale">
      <xacro:inner/>
    </xacro:macro>
    <xacro:property name="prefix" value="global_"/>
    <xacro:inner/>
    <xacro:outer prefix="arm_" scale="2"/>)",
                  R"(<link name="global_link" scale="10"/><link name="arm_link" scale="2"/>)");
}

TEST(XacroMacro, BlockParametersBindChildrenInOrder) {
  expectExpansion(R"(
    <xacro:macro name="joint" params="name *origin *axis **extras">
      <joint name="${name}">
        <xacro:insert_block name="axis"/>
        <xacro:insert_block name="origin"/>
        <xacro:insert_block name="extras"/>
      </joint>
    </xacro:macro>
    <xacro:property name="h" value="0.4"/>
    <xacro:joint name="j1">
      <origin xyz="0 0 ${h}"/>
      <axis xyz="0 0 1"/>
      <extras><limit lower="-1"/><dynamics damping="0.1"/></extras>
    </xacro:joint>)",
                  R"(<joint name="j1"><axis xyz="0 0 1"/><origin xyz="0 0 0.4"/>
                     <limit lower="-1"/><dynamics damping="0.1"/></joint>)");
}

TEST(XacroMacro, BlocksAreEvaluatedInTheCallersScope) {
  expectExpansion(R"(
    <xacro:macro name="wrap" params="x *content">
      <wrapped x="${x}"><xacro:insert_block name="content"/></wrapped>
    </xacro:macro>
    <xacro:property name="x" value="outer"/>
    <xacro:wrap x="param"><inner x="${x}"/></xacro:wrap>)",
                  R"(<wrapped x="param"><inner x="outer"/></wrapped>)");
}

TEST(XacroMacro, MacrosCallMacrosAndPassBlocksOn) {
  expectExpansion(R"(
    <xacro:macro name="leaf" params="name *origin">
      <joint name="${name}"><xacro:insert_block name="origin"/></joint>
    </xacro:macro>
    <xacro:macro name="branch" params="prefix *origin">
      <xacro:leaf name="${prefix}joint"><xacro:insert_block name="origin"/></xacro:leaf>
    </xacro:macro>
    <xacro:branch prefix="left_"><origin xyz="1 2 3"/></xacro:branch>)",
                  R"(<joint name="left_joint"><origin xyz="1 2 3"/></joint>)");
}

TEST(XacroMacro, ParametersShadowGlobalsAndCallersAreVisible) {
  // xacro scopes dynamically: a macro body sees its parameters, then its caller's names.
  expectExpansion(R"(
    <xacro:property name="prefix" value="global_"/>
    <xacro:macro name="uses_prefix"><link name="${prefix}x"/></xacro:macro>
    <xacro:macro name="arm" params="prefix"><xacro:uses_prefix/></xacro:macro>
    <xacro:uses_prefix/>
    <xacro:arm prefix="arm_"/>)",
                  R"(<link name="global_x"/><link name="arm_x"/>)");
}

TEST(XacroMacro, RecursionTerminatedByIf) {
  expectExpansion(R"(
    <xacro:macro name="chain" params="n">
      <link name="link_${n}"/>
      <xacro:if value="${n > 1}"><xacro:chain n="${n - 1}"/></xacro:if>
    </xacro:macro>
    <xacro:chain n="3"/>)",
                  R"(<link name="link_3"/><link name="link_2"/><link name="link_1"/>)");
}

TEST(XacroMacro, AnyPrefixBoundToTheXacroNamespaceWorks) {
  const std::string out = expandText(std::string(kHeader) + R"(
<robot name="r" xmlns:x="http://wiki.ros.org/xacro">
  <x:property name="w" value="2"/>
  <x:macro name="thing" params="n"><thing n="${n * w}"/></x:macro>
  <x:thing n="3"/>
</robot>)");
  EXPECT_EQ(canonical(out), canonical(R"(<robot name="r"><thing n="6"/></robot>)"));
}

TEST(XacroMacro, CallElementAndAttribute) {
  expectExpansion(R"(
    <xacro:macro name="red"><color rgba="1 0 0 1"/></xacro:macro>
    <xacro:property name="which" value="red"/>
    <xacro:call macro="${which}"/>
    <xacro:element xacro:name="${which}_link" size="1">
      <xacro:attribute name="mass" value="${2 * 1.5}"/>
    </xacro:element>)",
                  R"(<color rgba="1 0 0 1"/><red_link size="1" mass="3.0"/>)");
}

// ---------------------------------------------------------------------------------------------
// Includes, args and substitutions

TEST(XacroInclude, FakeRosIndustrialPackageMatchesHandWrittenUrdf) {
  const fs::path top = test::dataDir() / "xacro/fake_robot_support/urdf/fake_arm.xacro";
  const std::string expected = test::readText(test::dataDir() / "xacro/fake_arm_expected.urdf");
  EXPECT_EQ(canonical(expandFile(top)), canonical(expected));
}

TEST(XacroInclude, ArgOverridesTheDefault) {
  const fs::path top = test::dataDir() / "xacro/fake_robot_support/urdf/fake_arm.xacro";
  XacroSettings settings;
  settings.args["prefix"] = "left_";
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(expandFile(top, settings).c_str()), tinyxml2::XML_SUCCESS);
  std::vector<std::string> links;
  for (auto* e = doc.RootElement()->FirstChildElement("link"); e; e = e->NextSiblingElement("link"))
    links.push_back(e->Attribute("name"));
  EXPECT_EQ(links, (std::vector<std::string>{"left_base_link", "left_link_1", "left_link_2",
                                             "left_tool0", "left_base"}));
  const auto* joint = doc.RootElement()->FirstChildElement("joint");
  ASSERT_NE(joint, nullptr);
  EXPECT_STREQ(joint->FirstChildElement("parent")->Attribute("link"), "left_base_link");
}

TEST(XacroInclude, OutputHasNoXacroLeft) {
  const fs::path top = test::dataDir() / "xacro/fake_robot_support/urdf/fake_arm.xacro";
  const std::string out = expandFile(top);
  EXPECT_EQ(out.find("xacro"), std::string::npos) << out;
  EXPECT_EQ(out.find("${"), std::string::npos) << out;
  EXPECT_EQ(out.find("$("), std::string::npos) << out;
}

TEST(XacroInclude, RelativePathsAreRelativeToTheIncludingFile) {
  writeXacro(R"(<?xml version="1.0"?>
<robot xmlns:xacro="http://wiki.ros.org/xacro">
  <xacro:include filename="../shared/colors.xacro"/>
  <xacro:property name="part_size" value="${color_count * 2}"/>
  <xacro:macro name="part"><part size="${part_size}"/></xacro:macro>
</robot>)",
             "parts/part.xacro");
  writeXacro(R"(<?xml version="1.0"?>
<robot xmlns:xacro="http://wiki.ros.org/xacro">
  <xacro:property name="color_count" value="3"/>
</robot>)",
             "shared/colors.xacro");
  const fs::path top = writeXacro(R"(<?xml version="1.0"?>
<robot name="r" xmlns:xacro="http://wiki.ros.org/xacro">
  <xacro:include filename="parts/part.xacro"/>
  <xacro:part/>
</robot>)");
  EXPECT_EQ(canonical(expandFile(top)), canonical(R"(<robot name="r"><part size="6"/></robot>)"));
}

TEST(XacroInclude, NamespacedIncludeGivesDottedNames) {
  // Inside the namespace's own macros, its properties need no prefix.
  writeXacro(R"(<?xml version="1.0"?>
<robot xmlns:xacro="http://wiki.ros.org/xacro">
  <xacro:property name="width" value="0.08"/>
  <xacro:macro name="gripper" params="prefix">
    <link name="${prefix}finger" width="${width}"/>
  </xacro:macro>
</robot>)",
             "gripper.xacro");
  const fs::path top = writeXacro(R"(<?xml version="1.0"?>
<robot name="r" xmlns:xacro="http://wiki.ros.org/xacro">
  <xacro:include filename="gripper.xacro" ns="tool"/>
  <xacro:tool.gripper prefix="left_"/>
  <v w="${tool.width * 2}"/>
</robot>)");
  EXPECT_EQ(
      canonical(expandFile(top)),
      canonical(R"(<robot name="r"><link name="left_finger" width="0.08"/><v w="0.16"/></robot>)"));
}

TEST(XacroInclude, FindResolvesThroughThePackageResolver) {
  const std::string package =
      (test::dataDir() / "xacro/fake_robot_support").lexically_normal().string();
  expectExpansion(
      R"(<v dir="$(find fake_robot_support)/meshes" e="${'$(find fake_robot_support)'}"/>)",
      "<v dir=\"" + package + "/meshes\" e=\"" + package + "\"/>");
}

TEST(XacroInclude, ArgsDefaultsOverridesAndConditions) {
  XacroSettings settings;
  settings.args["use_tool"] = "true";
  expectExpansion(R"xml(
    <xacro:arg name="use_tool" default="false"/>
    <xacro:arg name="name" default="kr5"/>
    <xacro:arg name="scale" default="2"/>
    <xacro:property name="scale" value="$(arg scale)"/>
    <xacro:if value="$(arg use_tool)"><tool/></xacro:if>
    <v name="$(arg name)_arc" scale="${scale * 2}" eval="$(eval 1 + 2)" s="$(eval name + '!')"/>
  )xml",
                  R"(<tool/><v name="kr5_arc" scale="4" eval="3" s="kr5!"/>)", settings);
}

TEST(XacroInclude, EnvironmentAndDirname) {
  ::setenv("HG_XACRO_TEST_VARIABLE", "from_env", 1);
  ::unsetenv("HG_XACRO_TEST_UNSET");
  const fs::path file = writeXacro(std::string(kHeader) + R"xml(
<robot xmlns:xacro="http://wiki.ros.org/xacro">
  <v a="$(env HG_XACRO_TEST_VARIABLE)" b="$(optenv HG_XACRO_TEST_UNSET fall back)" c="$(dirname)"/>
</robot>)xml");
  const std::string dir = fs::absolute(file).lexically_normal().parent_path().string();
  EXPECT_EQ(canonical(expandFile(file)),
            canonical("<robot><v a=\"from_env\" b=\"fall back\" c=\"" + dir + "\"/></robot>"));
}

TEST(XacroOutput, CommentsStayAndTheXacroNamespaceGoes) {
  const std::string out = expandText(std::string(kHeader) + R"(
<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro" xmlns:other="urn:x">
  <!-- kept -->
  <link name="a"><![CDATA[raw ${text}]]></link>
</robot>)");
  EXPECT_EQ(
      canonical(out),
      canonical(
          R"(<robot name="r" xmlns:other="urn:x"><!-- kept --><link name="a"><![CDATA[raw ${text}]]></link></robot>)"));
  EXPECT_EQ(out.rfind("<?xml", 0), 0u);
}

// ---------------------------------------------------------------------------------------------
// Errors: every message names the file and the line.

const char* const kOpen = R"(<?xml version="1.0"?>
<robot name="r" xmlns:xacro="http://wiki.ros.org/xacro">
)";

TEST(XacroError, UnknownMacro) {
  expectError(std::string(kOpen) + "  <xacro:foo/>\n</robot>\n", 3,
              "xacro:foo: unknown macro 'foo'");
}

TEST(XacroError, UndefinedProperty) {
  expectError(std::string(kOpen) + "  <link name=\"a\"/>\n  <link name=\"${nope}\"/>\n</robot>\n",
              4, "link: attribute 'name': in '${nope}': undefined property 'nope'");
}

TEST(XacroError, UndefinedPropertyInText) {
  // A text node's line is that of its first non-blank character.
  expectError(std::string(kOpen) + "  <note>\n    value ${missing}</note>\n</robot>\n", 4,
              "note: in '${missing}': undefined property 'missing'");
}

TEST(XacroError, DottedNameWithoutNamespace) {
  expectError(std::string(kOpen) +
                  "  <xacro:property name=\"a\" value=\"1\"/>\n  <v x=\"${a.b}\"/>\n</robot>\n",
              4, "v: attribute 'x': in '${a.b}': undefined property 'a.b'");
}

TEST(XacroError, MissingMacroParameter) {
  expectError(std::string(kOpen) +
                  "  <xacro:macro name=\"m\" params=\"a b c:=1 d\"/>\n"
                  "  <xacro:m a=\"1\"/>\n</robot>\n",
              4, "xacro:m: macro 'm' is missing parameters 'b', 'd'");
}

TEST(XacroError, UnknownMacroParameter) {
  expectError(std::string(kOpen) +
                  "  <xacro:macro name=\"m\" params=\"a\"/>\n"
                  "  <xacro:m a=\"1\" b=\"2\"/>\n</robot>\n",
              4, "xacro:m: attribute 'b': macro 'm' has no parameter 'b'");
}

TEST(XacroError, CaretWithoutOuterProperty) {
  expectError(std::string(kOpen) +
                  "  <xacro:macro name=\"m\" params=\"prefix:=^\"/>\n"
                  "  <xacro:m/>\n</robot>\n",
              4,
              "xacro:m: macro 'm' forwards parameter 'prefix' (^) from the outer scope, but no "
              "property 'prefix' is defined there");
}

TEST(XacroError, MissingAndUnusedBlocks) {
  const std::string macro = "  <xacro:macro name=\"m\" params=\"*origin\"/>\n";
  expectError(std::string(kOpen) + macro + "  <xacro:m/>\n</robot>\n", 4,
              "xacro:m: macro 'm' needs a block for parameter '*origin'");
  expectError(std::string(kOpen) + macro + "  <xacro:m><origin/><axis/></xacro:m>\n</robot>\n", 4,
              "xacro:m: macro 'm' got an unused block <axis>");
}

TEST(XacroError, UndefinedBlock) {
  expectError(std::string(kOpen) + "  <xacro:insert_block name=\"origin\"/>\n</robot>\n", 3,
              "xacro:insert_block: attribute 'name': undefined block 'origin'");
}

TEST(XacroError, MalformedExpressions) {
  expectError(std::string(kOpen) + "  <v x=\"${1 +}\"/>\n</robot>\n", 3,
              "v: attribute 'x': in '${1 +}': unexpected end of expression");
  expectError(std::string(kOpen) + "  <v x=\"${(1 + 2}\"/>\n</robot>\n", 3,
              "v: attribute 'x': in '${(1 + 2}': unexpected end of expression");
  expectError(std::string(kOpen) + "  <v x=\"${1 2}\"/>\n</robot>\n", 3,
              "v: attribute 'x': in '${1 2}': unexpected '2'");
  expectError(std::string(kOpen) + "  <v x=\"${[1, 2]}\"/>\n</robot>\n", 3,
              "v: attribute 'x': in '${[1, 2]}': unsupported character '['");
  expectError(std::string(kOpen) + "  <v x=\"a ${1 + 2\"/>\n</robot>\n", 3,
              "v: attribute 'x': unterminated '${' in 'a ${1 + 2'");
  expectError(std::string(kOpen) + "  <v x=\"${'a' - 1}\"/>\n</robot>\n", 3,
              "v: attribute 'x': in '${'a' - 1}': unsupported operand types for -: 'str' and "
              "'int'");
}

TEST(XacroError, DivisionByZero) {
  expectError(std::string(kOpen) +
                  "  <xacro:property name=\"zero\" value=\"0\"/>\n"
                  "  <v x=\"${1 / zero}\"/>\n</robot>\n",
              4, "v: attribute 'x': in '${1 / zero}': division by zero");
  expectError(std::string(kOpen) + "  <v x=\"${5 % 0}\"/>\n</robot>\n", 3,
              "v: attribute 'x': in '${5 % 0}': division by zero");
}

TEST(XacroError, MathDomain) {
  expectError(std::string(kOpen) + "  <v x=\"${sqrt(-1)}\"/>\n</robot>\n", 3,
              "v: attribute 'x': in '${sqrt(-1)}': math domain error");
}

TEST(XacroError, UnsupportedFunction) {
  expectError(std::string(kOpen) + "  <v x=\"${xacro.load_yaml('a.yaml')}\"/>\n</robot>\n", 3,
              "v: attribute 'x': in '${xacro.load_yaml('a.yaml')}': unsupported function "
              "'xacro.load_yaml'");
}

TEST(XacroError, LazyPropertyErrorNamesTheDefinition) {
  expectError(std::string(kOpen) +
                  "  <xacro:property name=\"b\" value=\"${c * 2}\"/>\n"
                  "  <v x=\"${b}\"/>\n</robot>\n",
              3, "xacro:property: attribute 'value': in '${c * 2}': undefined property 'c'");
}

TEST(XacroError, CircularProperty) {
  expectError(std::string(kOpen) +
                  "  <xacro:property name=\"a\" value=\"${b}\"/>\n"
                  "  <xacro:property name=\"b\" value=\"${a}\"/>\n"
                  "  <v x=\"${a}\"/>\n</robot>\n",
              3, "xacro:property: attribute 'value': circular property definition: a -> b -> a");
}

TEST(XacroError, PropertyLocalToAMacroIsNotVisibleOutside) {
  expectError(std::string(kOpen) +
                  "  <xacro:macro name=\"m\"><xacro:property name=\"inner\" value=\"1\"/>"
                  "</xacro:macro>\n"
                  "  <xacro:m/>\n  <v x=\"${inner}\"/>\n</robot>\n",
              5, "v: attribute 'x': in '${inner}': undefined property 'inner'");
}

TEST(XacroError, ErrorInAMacroBodyNamesTheBodyLineAndTheCall) {
  const fs::path file = writeXacro(std::string(kOpen) +
                                   "  <xacro:macro name=\"leaf\" params=\"n\">\n"
                                   "    <link name=\"${n / 0}\"/>\n"
                                   "  </xacro:macro>\n"
                                   "  <xacro:macro name=\"arm\">\n"
                                   "    <xacro:leaf n=\"1\"/>\n"
                                   "  </xacro:macro>\n"
                                   "  <xacro:arm/>\n"
                                   "</robot>\n");
  const std::string f = file.string();
  EXPECT_EQ(errorOf(file), f +
                               ":4: link: attribute 'name': in '${n / 0}': division by zero "
                               "(in macro 'leaf' called at " +
                               f + ":7, in macro 'arm' called at " + f + ":9)");
}

TEST(XacroError, EndlessRecursionIsBounded) {
  const fs::path file = writeXacro(std::string(kOpen) +
                                   "  <xacro:macro name=\"loop\">\n"
                                   "    <xacro:loop/>\n"
                                   "  </xacro:macro>\n"
                                   "  <xacro:loop/>\n"
                                   "</robot>\n");
  const std::string f = file.string();
  const std::string frame = "in macro 'loop' called at " + f + ":4";
  EXPECT_EQ(errorOf(file), f +
                               ":4: xacro:loop: macro 'loop' nested deeper than 100 levels "
                               "(endless recursion?) (" +
                               frame + ", " + frame + ", " + frame + ", " + frame + ", ...)");
}

TEST(XacroError, SelfIncludeIsBounded) {
  const fs::path file =
      writeXacro(std::string(kOpen) + "  <xacro:include filename=\"robot.xacro\"/>\n</robot>\n");
  const std::string f = file.string();
  EXPECT_EQ(errorOf(file), f + ":3: xacro:include: include of " + f +
                               " nested deeper than 100 levels (endless recursion?)");
}

TEST(XacroError, MissingIncludeFile) {
  const fs::path file = writeXacro(std::string(kOpen) +
                                   "  <xacro:include filename=\"nowhere/missing.xacro\"/>\n"
                                   "</robot>\n");
  const std::string missing = (file.parent_path() / "nowhere/missing.xacro").string();
  EXPECT_EQ(errorOf(file), file.string() +
                               ":3: xacro:include: attribute 'filename': included "
                               "file not found: " +
                               missing);
}

TEST(XacroError, ErrorInIncludedFileNamesThatFile) {
  const fs::path part =
      writeXacro(std::string(kOpen) + "\n  <xacro:bogus/>\n</robot>\n", "part.xacro");
  const fs::path top =
      writeXacro(std::string(kOpen) + "  <xacro:include filename=\"part.xacro\"/>\n</robot>\n");
  EXPECT_EQ(errorOf(top), part.string() + ":4: xacro:bogus: unknown macro 'bogus'");
}

TEST(XacroError, XmlSyntaxError) {
  // The line is that of the element left unclosed.
  expectError(std::string(kOpen) + "\n  <link name=\"a\">\n  </joint>\n</robot>\n", 4,
              "XML syntax error: <link> has a mismatched closing tag");
  expectError(std::string(kOpen) + "  <link name=\"a/>\n</robot>\n", 3,
              "XML syntax error: malformed attribute");
}

TEST(XacroError, XmlSyntaxErrorInIncludedFile) {
  const fs::path part = writeXacro("<robot>\n  <a>\n</robot>\n", "broken.xacro");
  const fs::path top =
      writeXacro(std::string(kOpen) + "  <xacro:include filename=\"broken.xacro\"/>\n</robot>\n");
  EXPECT_EQ(errorOf(top), part.string() + ":2: XML syntax error: <a> has a mismatched closing tag");
}

TEST(XacroError, MissingTopFile) {
  const fs::path file = fs::temp_directory_path() / "hg_no_such_dir/robot.xacro";
  EXPECT_EQ(errorOf(file), file.string() + ": cannot open file");
}

TEST(XacroError, UndefinedArg) {
  expectError(std::string(kOpen) + "  <v x=\"$(arg robot_name)\"/>\n</robot>\n", 3,
              "v: attribute 'x': $(arg robot_name): undefined argument 'robot_name' (declare it "
              "with xacro:arg)");
}

TEST(XacroError, UnknownPackage) {
  const std::string root = (test::dataDir() / "xacro").string();
  expectError(
      std::string(kOpen) +
          "  <xacro:include filename=\"$(find no_such_pkg)/a.xacro\"/>\n"
          "</robot>\n",
      3, "xacro:include: attribute 'filename': package 'no_such_pkg' not found; searched: " + root);
}

TEST(XacroError, UnsupportedSubstitution) {
  expectError(std::string(kOpen) + "  <v x=\"$(anon node)\"/>\n</robot>\n", 3,
              "v: attribute 'x': unsupported substitution '$(anon node)'");
  expectError(std::string(kOpen) + "  <v x=\"$(eval 1 +)\"/>\n</robot>\n", 3,
              "v: attribute 'x': in '$(eval 1 +)': unexpected end of expression");
}

TEST(XacroError, UnsetEnvironmentVariable) {
  ::unsetenv("HG_XACRO_TEST_UNSET");
  expectError(std::string(kOpen) + "  <v x=\"$(env HG_XACRO_TEST_UNSET)\"/>\n</robot>\n", 3,
              "v: attribute 'x': $(env HG_XACRO_TEST_UNSET): environment variable "
              "'HG_XACRO_TEST_UNSET' is not set");
}

TEST(XacroError, ConditionThatIsNotBoolean) {
  expectError(std::string(kOpen) + "  <xacro:if value=\"maybe\"><a/></xacro:if>\n</robot>\n", 3,
              "xacro:if: attribute 'value': 'maybe' evaluated to 'maybe', which is not a boolean");
}

TEST(XacroError, MissingRequiredAttributes) {
  expectError(std::string(kOpen) + "  <xacro:property value=\"1\"/>\n</robot>\n", 3,
              "xacro:property: missing attribute 'name'");
  expectError(std::string(kOpen) + "  <xacro:if><a/></xacro:if>\n</robot>\n", 3,
              "xacro:if: missing attribute 'value'");
  expectError(std::string(kOpen) + "  <xacro:include/>\n</robot>\n", 3,
              "xacro:include: missing attribute 'filename'");
}

TEST(XacroError, BadMacroParams) {
  expectError(std::string(kOpen) + "  <xacro:macro name=\"m\" params=\"a a\"/>\n</robot>\n", 3,
              "xacro:macro: attribute 'params': duplicate parameter 'a'");
  expectError(std::string(kOpen) + "  <xacro:macro name=\"m\" params=\"*o:=1\"/>\n</robot>\n", 3,
              "xacro:macro: attribute 'params': block parameter '*o' cannot have a default");
}

TEST(XacroError, UnsupportedXacroAttributeOnPlainElement) {
  expectError(std::string(kOpen) + "  <link xacro:foo=\"1\"/>\n</robot>\n", 3,
              "link: attribute 'xacro:foo': unsupported xacro attribute");
}

}  // namespace
}  // namespace hg

// ---------------------------------------------------------------------------------------------
// Limits that keep hostile input from exhausting the stack or memory (found by tests/fuzz).

namespace hg {
namespace {

TEST(XacroLimit, DeepExpressionsAreRefusedWithTheLimit) {
  const std::string limit = "nested deeper than 200 levels";
  for (const std::string& expr :
       {std::string(300, '(') + "1" + std::string(300, ')'), std::string(300, '-') + "1",
        [] {
          std::string e;
          for (int i = 0; i < 300; ++i) e += "not ";
          return e + "1";
        }(),
        [] {
          std::string e = "1";
          for (int i = 0; i < 300; ++i) e += "**1";
          return e;
        }(),
        [] {
          std::string e = "1";
          for (int i = 0; i < 300; ++i) e += "+1";
          return e;
        }()}) {
    expectError(std::string(kOpen) + "  <v x=\"${" + expr + "}\"/>\n</robot>\n", 3,
                "v: attribute 'x': in '${" + expr + "}': " + limit);
  }
  // Just below the limit still evaluates, as Python does.
  EXPECT_EQ(valueOf(std::string(150, '(') + "2" + std::string(150, ')')), "2");
  std::string sum = "1";
  for (int i = 0; i < 150; ++i) sum += "+1";
  EXPECT_EQ(valueOf(sum), "151");
}

TEST(XacroLimit, NestedSubstitutionsAreRefused) {
  std::string text = "x";
  for (int i = 0; i < 150; ++i) text = "$(optenv HG_UNSET_FOR_TEST " + text + ")";
  const fs::path file = writeXacro(std::string(kOpen) + "  <v x=\"" + text + "\"/>\n</robot>\n");
  const std::string error = errorOf(file);
  EXPECT_NE(error.find("$(...) substitutions nested deeper than 100 levels (endless recursion?)"),
            std::string::npos)
      << error;
}

TEST(XacroLimit, IncludingAFolderOrAPipeIsRefusedWithoutReadingIt) {
  const fs::path folder = writeXacro("", "sub/placeholder").parent_path();
  const fs::path fifo = folder / "pipe.xacro";
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const fs::path& target : {folder, fifo}) {
    const fs::path file = writeXacro(std::string(kOpen) + "  <xacro:include filename=\"" +
                                     target.string() + "\"/>\n</robot>\n");
    EXPECT_EQ(errorOf(file), file.string() +
                                 ":3: xacro:include: attribute 'filename': included file not "
                                 "found: " +
                                 target.string());
  }
}

}  // namespace
}  // namespace hg
