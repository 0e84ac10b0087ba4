// handguide-cli kuka-package: the controller-side files of a KUKA RSI connection, a thin wrapper
// over core/kuka/kuka_package.hpp.
#include <filesystem>
#include <system_error>

#include "app/cli/command.hpp"
#include "app/cli/json_output.hpp"
#include "app/cli/robot_loading.hpp"
#include "core/common/error.hpp"
#include "core/kinematics/home_pose.hpp"
#include "core/kuka/kuka_package.hpp"

namespace hg::cli {
namespace {

namespace fs = std::filesystem;

int wholeOption(const Arguments& args, const std::string& name, int fallback) {
  const double value = args.number(name).value_or(fallback);
  if (value != static_cast<int>(value)) throw UsageError("--" + name + " must be a whole number");
  return static_cast<int>(value);
}

nlohmann::json degrees(const std::array<double, 6>& values) {
  nlohmann::json out = nlohmann::json::array();
  for (const double value : values) out.push_back(value);
  return out;
}

int kukaPackage(const std::vector<std::string>& argv) {
  auto options = robotOptions();
  options.insert({"pc-address", "port", "rsi", "cycle", "start", "out", "timeout", "name"});
  const Arguments args(argv, options, {});
  const LoadedRobot robot = loadRobot(args, /*load_meshes=*/false);

  KukaPackageSettings settings;
  settings.pc_address = args.require("pc-address");
  if (!args.has("port")) throw UsageError("missing required option --port");
  settings.port = wholeOption(args, "port", 0);
  settings.rsi_version = wholeOption(args, "rsi", 4);
  if (settings.rsi_version != 3 && settings.rsi_version != 4)
    throw UsageError("--rsi must be 3 (RSI 3.x, KSS 8.2/8.3) or 4 (RSI 4.x, KSS 8.5+)");
  settings.cycle_ms = wholeOption(args, "cycle", 4);
  if (settings.cycle_ms != 4 && settings.cycle_ms != 12)
    throw UsageError("--cycle must be 4 (#IPO_FAST) or 12 (#IPO) ms");
  settings.timeout = wholeOption(args, "timeout", settings.timeout);
  if (const auto name = args.value("name")) settings.name = *name;
  settings.start = args.has("start") ? jointsOption(args, "start", robot.model, robot.kinematics)
                                     : homePose(robot.model, robot.kinematics).q;
  settings.robot_name = robot.model.name;
  if (!args.positionals().empty()) settings.model_file = args.positionals()[0];
  const fs::path out = args.require("out");
  if (const Result<void> problem = validateKukaPackage(robot.kinematics, settings); !problem)
    throw UsageError(problem.error().text());

  const KukaPackage package = generateKukaPackage(robot.kinematics, settings);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw LoadError(out.string(), 0, "--out", "cannot create the folder: " + ec.message());
  const std::vector<fs::path> written = writeKukaPackage(package, out);
  nlohmann::json files = nlohmann::json::array();
  for (std::size_t i = 0; i < package.files.size(); ++i) {
    const KukaPackageFile& file = package.files[i];
    files.push_back({{"name", file.name},
                     {"path", written[i].string()},
                     {"destination", file.destination.empty() ? nlohmann::json(nullptr)
                                                              : nlohmann::json(file.destination)}});
  }
  printJson({{"files", files},
             {"rsi_version", settings.rsi_version},
             {"cycle_ms", settings.cycle_ms},
             {"start_deg", degrees(package.start_deg)},
             {"axiscorr_lower_deg", degrees(package.lower_deg)},
             {"axiscorr_upper_deg", degrees(package.upper_deg)},
             {"axiscorrmon_deg", degrees(package.monitor_deg)},
             {"serve_command", package.serve_command},
             {"app_command", package.app_command}});
  return 0;
}

const CommandRegistrar registrar(
    {{"kuka-package", "write the KUKA controller's RSI files for a robot model (KR C4)",
      "usage: handguide-cli kuka-package [MODEL] --pc-address IP --port P --out DIR [options]\n\n"
      "Writes what a KR C4 needs to be guided by HandGuide over RSI (docs/kuka.md): the\n"
      "ETHERNET configuration (what our server parses and answers), the RSI context (RSI 3:\n"
      ".rsi, .rsi.xml, .rsi.diagram; RSI 4: .rsix) with AXISCORR limits from MODEL's joint\n"
      "limits relative to the start pose, the KRL program (.src, .dat) and INSTALL.txt (where\n"
      "each file goes, the network settings, the command line for this PC). Prints the files\n"
      "written as JSON. MODEL defaults to the bundled KR 5.\n\n"
      "Options:\n"
      "  --pc-address IP      this PC's address on the RSI network (IP_NUMBER)\n"
      "  --port P             the UDP port the server listens on (PORT)\n"
      "  --out DIR            the folder to write (created if missing)\n"
      "  --rsi 3|4            RSI 3.x (KSS 8.2/8.3) or 4.x (KSS 8.5+; default 4)\n"
      "  --cycle 4|12         RSI cycle in ms (default 4, #IPO_FAST)\n"
      "  --start q1,..,q6     start pose in rad (default: the robot's home pose, the\n"
      "                       group state \"home\" of its SRDF)\n"
      "  --timeout N          late answers before RSI stops (default 100)\n"
      "  --name NAME          file and program name (default handguide_rsi)\n" +
          robotOptionsHelp(),
      kukaPackage, 62}});

}  // namespace
}  // namespace hg::cli
