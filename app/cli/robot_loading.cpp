#include "app/cli/robot_loading.hpp"

#include <cctype>
#include <cstdlib>

#include "core/common/install_paths.hpp"
#include "core/kinematics/home_pose.hpp"
#include "core/model/model_loader.hpp"

namespace hg::cli {
namespace fs = std::filesystem;

std::set<std::string> robotOptions() { return {"package-path", "arg", "base", "tip", "srdf"}; }

std::string robotOptionsHelp() {
  return "  --package-path DIR   where package:// and $(find) look (repeatable; also\n"
         "                       $ROS_PACKAGE_PATH and the model's own package)\n"
         "  --arg NAME:=VALUE    xacro argument (repeatable)\n"
         "  --base LINK          chain base (default: the root link)\n"
         "  --tip LINK           chain tip (default: the deepest leaf)\n"
         "  --srdf FILE          named poses, \"home\" among them (default: ROBOT.srdf\n"
         "                       beside the model or in ../config); a joint option\n"
         "                       (--joints, --start, --target, --seed) takes a pose's name\n";
}

fs::path bundledKr5() {
  const fs::path relative = "robots/kr5_arc/urdf/kr5_arc.urdf";
  if (const char* dir = std::getenv("HANDGUIDE_RESOURCE_DIR")) return fs::path(dir) / relative;
  std::error_code ec;
  if (const fs::path prefix = installedDataDir();
      !prefix.empty() && fs::exists(prefix / relative, ec))
    return prefix / relative;
  const fs::path installed = fs::path(HG_INSTALLED_RESOURCE_DIR) / relative;
  const fs::path source = fs::path(HG_RESOURCE_DIR) / relative;
  return fs::exists(source, ec) ? source : installed;
}

fs::path modelFile(const Arguments& args) {
  return args.positionals().empty() ? bundledKr5() : fs::path(args.positionals()[0]);
}

ModelLoadSettings modelLoadSettings(const Arguments& args, bool load_meshes) {
  ModelLoadSettings settings;
  settings.load_meshes = load_meshes;
  if (const auto srdf = args.value("srdf")) settings.srdf_file = *srdf;
  for (const auto& dir : args.values("package-path"))
    settings.packages.package_paths.emplace_back(dir);
  for (const auto& arg : args.values("arg")) {
    const auto sep = arg.find(":=");
    if (sep == std::string::npos || sep == 0)
      throw UsageError("--arg needs NAME:=VALUE, got '" + arg + "'");
    settings.xacro_args[arg.substr(0, sep)] = arg.substr(sep + 2);
  }
  return settings;
}

LoadedRobot loadRobot(const Arguments& args, bool load_meshes) {
  LoadedRobot robot;
  robot.model = loadRobotModel(modelFile(args), modelLoadSettings(args, load_meshes));
  robot.chain =
      findChain(robot.model, args.value("base").value_or(""), args.value("tip").value_or(""));
  robot.kinematics = KinematicModel::build(robot.model, robot.chain);
  return robot;
}

Eigen::VectorXd jointsValue(const std::string& text, const std::string& option,
                            const RobotModel& model, const KinematicModel& kinematics) {
  if (!text.empty() && std::isalpha(static_cast<unsigned char>(text[0]))) {
    Eigen::VectorXd q;
    if (namedJoints(model, kinematics, text, q)) return q;
    std::string known;
    for (const NamedPose& pose : model.named_poses)
      known += (known.empty() ? "" : ", ") + pose.name;
    throw UsageError("--" + option + ": the robot has no named pose '" + text + "' (" +
                     (model.semantic_file.empty()
                          ? std::string("it has no SRDF: give --srdf FILE or the joint values")
                          : model.semantic_file.filename().string() + " names " +
                                (known.empty() ? std::string("none") : known)) +
                     ")");
  }
  return parseOptionNumbers(text, option, kinematics.dof());
}

Eigen::VectorXd jointsOption(const Arguments& args, const std::string& name,
                             const RobotModel& model, const KinematicModel& kinematics) {
  return jointsValue(args.require(name), name, model, kinematics);
}

}  // namespace hg::cli
