#include "app/gui/gui_options.hpp"

#include <charconv>
#include <set>

namespace hg::gui {
namespace {

/// Qt's own command-line options that take a value / take none (QGuiApplication docs).
const std::set<std::string> kQtValueOptions = {
    "-platform",    "-platformpluginpath", "-platformtheme", "-plugin",     "-qwindowgeometry",
    "-qwindowicon", "-qwindowtitle",       "-style",         "-stylesheet", "-display",
    "-geometry"};
const std::set<std::string> kQtFlagOptions = {"-reverse", "-nograb", "-dograb", "-sync",
                                              "-widgetcount"};

std::optional<int> parsePort(const std::string& text) {
  int port = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), port);
  if (ec != std::errc() || end != text.data() + text.size() || port < 1 || port > 65535)
    return std::nullopt;
  return port;
}

}  // namespace

GuiOptionsResult parseGuiOptions(const std::vector<std::string>& args) {
  GuiOptionsResult result;
  GuiOptions& o = result.options;
  std::vector<std::string> positionals;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    auto value = [&](std::string& out) {
      if (i + 1 >= args.size() || args[i + 1].empty()) {
        result.error = arg + " needs a value";
        return false;
      }
      out = args[++i];
      return true;
    };
    std::string v;
    if (arg == "-h" || arg == "--help") {
      o.help = true;
    } else if (arg == "--version") {
      o.version = true;
    } else if (arg == "--package-path") {
      if (!value(v)) return result;
      o.package_paths.push_back(v);
    } else if (arg == "--robot") {
      if (!value(v)) return result;
      if (v == "sim") {
        o.robot = GuiOptions::Robot::Simulated;
      } else if (v.rfind("rsi:", 0) == 0) {
        const std::string rest = v.substr(4);
        const auto colon = rest.rfind(':');
        const auto port =
            colon == std::string::npos ? std::nullopt : parsePort(rest.substr(colon + 1));
        if (colon == std::string::npos || colon == 0 || !port) {
          result.error = "--robot rsi needs rsi:HOST:PORT with a port in 1..65535, got '" + v + "'";
          return result;
        }
        o.robot = GuiOptions::Robot::Rsi;
        o.rsi_host = rest.substr(0, colon);
        o.rsi_port = *port;
      } else {
        result.error = "--robot must be sim or rsi:HOST:PORT, got '" + v + "'";
        return result;
      }
    } else if (arg == "--scan") {
      if (!value(o.scan)) return result;
    } else if (arg == "--headset") {
      if (!value(v)) return result;
      o.headset_port = parsePort(v);
      if (!o.headset_port) {
        result.error = "--headset needs a port in 1..65535, got '" + v + "'";
        return result;
      }
    } else if (arg == "--screenshot") {
      if (!value(o.screenshot)) return result;
    } else if (arg == "--language") {
      if (!value(o.language)) return result;
      if (o.language != "en" && o.language != "de") {
        result.error = "--language must be en or de, got '" + o.language + "'";
        return result;
      }
    } else if (kQtValueOptions.count(arg)) {
      ++i;  // QApplication handles it
    } else if (kQtFlagOptions.count(arg)) {
    } else if (!arg.empty() && arg[0] == '-') {
      result.error = "unknown option '" + arg + "' (see --help)";
      return result;
    } else {
      positionals.push_back(arg);
    }
  }
  if (positionals.size() > 1) {
    result.error =
        "expected at most one MODEL, got '" + positionals[0] + "' and '" + positionals[1] + "'";
    return result;
  }
  if (!positionals.empty()) {
    const std::string& file = positionals[0];
    const std::string cell_ext = ".hgcell";
    const bool is_cell =
        file.size() > cell_ext.size() &&
        file.compare(file.size() - cell_ext.size(), cell_ext.size(), cell_ext) == 0;
    (is_cell ? o.cell : o.model) = file;
  }
  if (!o.cell.empty() && (!o.package_paths.empty() || !o.scan.empty())) {
    result.error =
        "a cell file holds the package paths and the scan: drop --package-path and --scan";
    return result;
  }
  return result;
}

std::string guiUsage() {
  return "Usage: handguide [MODEL | CELLFILE] [options]\n"
         "HandGuide desktop app: sensorless hand guidance of industrial robots.\n"
         "Opens the bundled KUKA KR 5 arc on the simulated robot with the demo scan.\n\n"
         "  MODEL                   robot description (.urdf or .xacro)\n"
         "  CELLFILE                a cell file (.hgcell, File > Save Cell): model, robot link,\n"
         "                          headset, registration, scan and trajectories\n"
         "  --package-path DIR      where package:// and $(find) look (repeatable)\n"
         "  --robot sim|rsi:HOST:PORT  robot link (default: sim, the simulated robot)\n"
         "  --scan FILE             spatial scan to show (.ply, .pcd, .obj, .stl)\n"
         "  --headset PORT          the headset server's port on 127.0.0.1 at launch (default\n"
         "                          8765; the web headset client at http://127.0.0.1:PORT/)\n"
         "  --screenshot FILE       render the main window to a PNG and exit\n"
         "  --language en|de        the interface language (default: the setting, else the\n"
         "                          locale)\n"
         "  --version               print the version\n"
         "  -h, --help              print this help\n";
}

}  // namespace hg::gui
