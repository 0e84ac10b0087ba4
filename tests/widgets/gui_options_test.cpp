// The handguide command line → GuiOptions (parse and validate), without Qt widgets.
#include <QTest>

#include "app/gui/gui_options.hpp"

using hg::gui::GuiOptions;
using hg::gui::parseGuiOptions;

namespace {

/// Parses and expects an error that contains `expected`.
void expectError(const std::vector<std::string>& args, const std::string& expected) {
  const auto result = parseGuiOptions(args);
  QVERIFY2(result.error.find(expected) != std::string::npos,
           ("error was '" + result.error + "', expected it to contain '" + expected + "'").c_str());
}

}  // namespace

class GuiOptionsTest : public QObject {
  Q_OBJECT

 private slots:
  void defaultsAreTheEmbeddedDefault() {
    const auto result = parseGuiOptions({});
    QVERIFY(result.error.empty());
    QVERIFY(result.options.model.empty());
    QVERIFY(result.options.robot == GuiOptions::Robot::Simulated);
    QVERIFY(result.options.scan.empty());
    QVERIFY(!result.options.headset_port);
    QVERIFY(result.options.screenshot.empty());
  }

  void parsesEveryOption() {
    const auto result =
        parseGuiOptions({"robot.xacro", "--package-path", "/a", "--package-path", "/b", "--robot",
                         "sim", "--scan", "cell.ply", "--screenshot", "out.png"});
    QVERIFY2(result.error.empty(), result.error.c_str());
    const GuiOptions& o = result.options;
    QCOMPARE(o.model, std::string("robot.xacro"));
    QCOMPARE(o.package_paths, (std::vector<std::string>{"/a", "/b"}));
    QCOMPARE(o.scan, std::string("cell.ply"));
    QCOMPARE(o.screenshot, std::string("out.png"));
  }

  void parsesRsiHostAndPort() {
    const auto result = parseGuiOptions({"--robot", "rsi:192.168.1.20:49152"});
    QVERIFY(result.error.empty());
    QVERIFY(result.options.robot == GuiOptions::Robot::Rsi);
    QCOMPARE(result.options.rsi_host, std::string("192.168.1.20"));
    QCOMPARE(result.options.rsi_port, 49152);
  }

  void rejectsBadValues() {
    expectError({"--robot", "ros"}, "--robot must be sim or rsi:HOST:PORT, got 'ros'");
    expectError({"--robot", "rsi:host"}, "--robot rsi needs rsi:HOST:PORT");
    expectError({"--robot", "rsi:host:99999"}, "port in 1..65535, got 'rsi:host:99999'");
    expectError({"--headset", "x"}, "--headset needs a port in 1..65535, got 'x'");
    expectError({"--scan"}, "--scan needs a value");
    expectError({"--frobnicate"}, "unknown option '--frobnicate'");
    expectError({"a.urdf", "b.urdf"}, "expected at most one MODEL, got 'a.urdf' and 'b.urdf'");
  }

  void leavesQtOptionsToQApplication() {
    const auto result = parseGuiOptions({"-platform", "offscreen", "-reverse", "m.urdf"});
    QVERIFY(result.error.empty());
    QCOMPARE(result.options.model, std::string("m.urdf"));
  }

  void parsesTheHeadsetPort() {
    const auto result = parseGuiOptions({"--headset", "9000"});
    QVERIFY(result.error.empty());
    QCOMPARE(*result.options.headset_port, 9000);
  }

  void aCellFileInsteadOfAModel() {
    auto result = parseGuiOptions({"line3/welding.hgcell", "--language", "de"});
    QVERIFY(result.error.empty());
    QCOMPARE(result.options.cell, std::string("line3/welding.hgcell"));
    QVERIFY(result.options.model.empty());
    QCOMPARE(result.options.language, std::string("de"));
    QVERIFY(parseGuiOptions({"robot.urdf"}).options.cell.empty());
    expectError({"c.hgcell", "--scan", "s.ply"},
                "a cell file holds the package paths and the scan: drop --package-path and --scan");
    expectError({"--language", "fr"}, "--language must be en or de, got 'fr'");
    QVERIFY(hg::gui::guiUsage().find("CELLFILE") != std::string::npos);
  }

  void helpAndVersion() {
    QVERIFY(parseGuiOptions({"--help"}).options.help);
    QVERIFY(parseGuiOptions({"-h"}).options.help);
    QVERIFY(parseGuiOptions({"--version"}).options.version);
    QVERIFY(hg::gui::guiUsage().find("--screenshot FILE") != std::string::npos);
  }
};

QTEST_APPLESS_MAIN(GuiOptionsTest)
#include "gui_options_test.moc"
