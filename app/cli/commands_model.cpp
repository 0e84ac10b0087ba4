// handguide-cli model info | fk | ik
#include <iostream>

#include "app/cli/command.hpp"
#include "app/cli/json_output.hpp"
#include "app/cli/robot_loading.hpp"
#include "core/kinematics/ik.hpp"

namespace hg::cli {
namespace {

std::string jointTypeName(JointType type) {
  switch (type) {
    case JointType::Revolute:
      return "revolute";
    case JointType::Continuous:
      return "continuous";
    case JointType::Prismatic:
      return "prismatic";
    case JointType::Fixed:
      return "fixed";
  }
  return "fixed";
}

int modelInfo(const std::vector<std::string>& argv) {
  const Arguments args(argv, robotOptions(), {});
  const LoadedRobot robot = loadRobot(args, /*load_meshes=*/true);
  const auto& model = robot.model;
  nlohmann::json joints = nlohmann::json::array();
  for (int j : robot.chain.movable_joints) {
    const Joint& joint = model.joints[j];
    joints.push_back({{"name", joint.name},
                      {"type", jointTypeName(joint.type)},
                      {"lower", finiteOrNull(joint.lower)},
                      {"upper", finiteOrNull(joint.upper)},
                      {"velocity", joint.velocity_limit}});
  }
  nlohmann::json links = nlohmann::json::array();
  std::size_t visual_triangles = 0, collision_triangles = 0;
  for (const auto& link : model.links) {
    links.push_back(link.name);
    for (const auto& g : link.visuals) visual_triangles += g.mesh.triangles.size();
    for (const auto& g : link.collisions) collision_triangles += g.mesh.triangles.size();
  }
  printJson({{"robot", model.name},
             {"dof", robot.kinematics.dof()},
             {"base", model.links[robot.chain.base_link].name},
             {"tip", model.links[robot.chain.tip_link].name},
             {"joints", joints},
             {"links", links},
             {"closed_form_ik",
              model.opw.has_value() && OpwSolver::create(robot.kinematics, *model.opw).has_value()},
             {"visual_triangles", visual_triangles},
             {"collision_triangles", collision_triangles},
             {"warnings", model.warnings}});
  return 0;
}

int fk(const std::vector<std::string>& argv) {
  auto options = robotOptions();
  options.insert({"joints", "link"});
  const Arguments args(argv, options, {});
  const LoadedRobot robot = loadRobot(args, false);
  const auto& kin = robot.kinematics;
  const Eigen::VectorXd q = jointsOption(args, "joints", robot.model, kin);
  const std::string link = args.value("link").value_or(kin.link_names[kin.tip_frame]);
  const int frame = kin.frameIndex(link);
  if (frame < 0) throw UsageError("--link: the model has no link named '" + link + "'");
  KinematicData data(kin);
  forwardKinematics(kin, data, q);
  printJson({{"link", link}, {"T", rowMajor(data.T_base_link[frame])}});
  return 0;
}

int ik(const std::vector<std::string>& argv) {
  auto options = robotOptions();
  options.insert({"target", "seed", "solver"});
  const Arguments args(argv, options, {});
  const LoadedRobot robot = loadRobot(args, false);
  const auto& kin = robot.kinematics;
  const auto target = args.numbers("target", 7);
  if (!target) throw UsageError("missing required option --target x,y,z,qw,qx,qy,qz");
  const Eigen::Quaterniond rotation((*target)[3], (*target)[4], (*target)[5], (*target)[6]);
  if (rotation.norm() < 1e-9) throw UsageError("--target: the quaternion has zero length");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation.normalized().toRotationMatrix();
  T.translation() = target->head<3>();
  const Eigen::VectorXd seed = args.has("seed")
                                   ? jointsOption(args, "seed", robot.model, kin)
                                   : kin.clampToLimits(Eigen::VectorXd::Zero(kin.dof()));
  const std::string solver_choice = args.value("solver").value_or("auto");
  if (solver_choice != "auto" && solver_choice != "opw" && solver_choice != "numeric")
    throw UsageError("--solver must be auto, opw or numeric, got '" + solver_choice + "'");

  std::optional<OpwSolver> opw;
  if (solver_choice != "numeric" && robot.model.opw) opw = OpwSolver::create(kin, *robot.model.opw);
  if (solver_choice == "opw" && !opw)
    throw UsageError("--solver opw: the model has no valid <handguide_opw> parameters");
  KinematicData data(kin);
  const IkResult result = opw ? opw->solve(T, seed) : solveIkNumeric(kin, data, T, seed);
  if (result.status == IkStatus::InvalidInput) throw UsageError("invalid --target or --seed");
  const bool reached = result.status == IkStatus::Success;
  printJson({{"joints", array(result.q)},
             {"position_error_m", finiteOrNull(result.position_error_m)},
             {"orientation_error_rad", finiteOrNull(result.orientation_error_rad)},
             {"reached", reached},
             {"solver", opw ? "opw" : "numeric"}});
  if (!reached) {
    std::cerr << "handguide-cli ik: target not reached (position error " << result.position_error_m
              << " m)\n";
    return 3;
  }
  return 0;
}

}  // namespace

namespace {

std::vector<Command> modelCommands() {
  const std::string model_help =
      "MODEL is a .urdf or .xacro file (default: the bundled KR 5 arc).\n\n"
      "Options:\n" +
      robotOptionsHelp();
  return {
      {"model info", "describe a robot model: joints, limits, links",
       "usage: handguide-cli model info [MODEL] [options]\n\nLoads and validates MODEL, meshes "
       "included, and prints {robot, dof, base, tip, joints, links, warnings}.\n" +
           model_help,
       modelInfo},
      {"fk", "forward kinematics of a link",
       "usage: handguide-cli fk [MODEL] --joints q1,..,qn [--link NAME] [options]\n\nPrints "
       "{link, T}: the link's pose in the base frame as 16 numbers, row-major (radians, "
       "metres).\n" +
           model_help,
       fk},
      {"ik", "inverse kinematics of the tip, nearest the seed",
       "usage: handguide-cli ik [MODEL] --target x,y,z,qw,qx,qy,qz [--seed q1,..,qn]\n"
       "                        [--solver auto|opw|numeric] [options]\n\nPrints {joints, "
       "position_error_m, orientation_error_rad, reached, solver}: the solution with the least\n"
       "total joint change from the seed (default: zeros). Exit status 3 when unreachable.\n" +
           model_help,
       ik},
  };
}

const CommandRegistrar registrar(modelCommands());

}  // namespace
}  // namespace hg::cli
