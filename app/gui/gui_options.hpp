#pragma once
/// The `handguide` command line as a plain options struct: parsed without Qt (so `--help`
/// works without a display) and validated separately against what this build can do.

#include <optional>
#include <string>
#include <vector>

namespace hg::gui {

struct GuiOptions {
  std::string model;                       ///< MODEL (.urdf or .xacro); empty: the bundled KR 5 arc
  std::vector<std::string> package_paths;  ///< --package-path DIR (repeatable)
  enum class Robot { Simulated, Rsi } robot = Robot::Simulated;  ///< --robot sim|rsi:HOST:PORT
  std::string rsi_host;
  int rsi_port = 0;
  std::string scan;                 ///< --scan FILE; empty: the demo scan
  std::optional<int> headset_port;  ///< --headset PORT
  std::string screenshot;           ///< --screenshot FILE: render the window to a PNG and exit
  std::string cell;                 ///< CELLFILE (*.hgcell): the cell to open instead of MODEL
  std::string language;             ///< --language de|en; empty: settings, else the locale
  bool help = false;
  bool version = false;
};

struct GuiOptionsResult {
  GuiOptions options;
  std::string error;  ///< empty when the command line parsed
};

/// Parses the arguments after the program name. Qt's own options (-platform NAME, -style NAME,
/// ...) are skipped and left to QApplication.
GuiOptionsResult parseGuiOptions(const std::vector<std::string>& args);
/// The --help text.
std::string guiUsage();

}  // namespace hg::gui
