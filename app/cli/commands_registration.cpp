// handguide-cli scene / register: synthetic headset scans with ground truth, and referencing (the
// robot model registered to a scan).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

#include "app/cli/command.hpp"
#include "app/cli/json_output.hpp"
#include "app/cli/robot_loading.hpp"
#include "core/common/error.hpp"
#include "core/registration/robot_registration.hpp"
#include "core/registration/scan_io.hpp"
#include "synthetic/synthetic_scene.hpp"

namespace hg::cli {
namespace {

std::string lowerExtension(const std::string& file) {
  std::string ext = std::filesystem::path(file).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::size_t countOption(const Arguments& args, const std::string& name, std::size_t fallback) {
  const auto value = args.number(name);
  if (!value) return fallback;
  if (*value < 1 || *value > 1e8 || std::floor(*value) != *value)
    throw UsageError("--" + name + " needs a whole number between 1 and 100000000");
  return static_cast<std::size_t>(*value);
}

nlohmann::json point(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

int scene(const std::vector<std::string>& argv) {
  auto options = robotOptions();
  options.insert({"joints", "out", "seed", "points", "noise-mm", "outliers", "views", "table-gap",
                  "variant", "warp-mm", "voxel-mm"});
  const Arguments args(argv, options, {"mesh", "ascii", "no-table", "no-wall", "no-clutter"});
  const LoadedRobot robot = loadRobot(args, /*load_meshes=*/true);
  const Eigen::VectorXd q = jointsOption(args, "joints", robot.model, robot.kinematics);
  if (!robot.kinematics.withinLimits(q)) throw UsageError("--joints lies outside the joint limits");
  const std::string out = args.require("out");
  const std::string ext = lowerExtension(out);
  if (ext != ".ply" && ext != ".pcd" && ext != ".obj" && ext != ".stl")
    throw UsageError("--out must end in .ply, .pcd (clouds) or .ply, .obj, .stl (meshes)");

  const std::string variant = args.value("variant").value_or("ideal");
  if (variant != "ideal" && variant != "realistic")
    throw UsageError("--variant must be ideal or realistic");
  const std::uint64_t seed = countOption(args, "seed", 1);
  SyntheticSceneSettings settings =
      variant == "realistic" ? realisticSceneSettings(seed) : SyntheticSceneSettings{};
  settings.seed = seed;
  settings.points = countOption(args, "points", settings.points);
  settings.mesh = settings.mesh || args.flag("mesh") || ext == ".obj" || ext == ".stl";
  if (settings.fusion_voxel_m > 0.0 && ext == ".pcd")
    throw UsageError("the realistic variant is a mesh: write it as .ply, .obj or .stl");
  if (const auto warp = args.number("warp-mm")) {
    if (variant != "realistic") throw UsageError("--warp-mm needs --variant realistic");
    if (*warp < 0.0 || *warp > 100.0) throw UsageError("--warp-mm must lie in [0, 100]");
    settings.warp_m = *warp / 1000.0;
  }
  if (const auto voxel = args.number("voxel-mm")) {
    if (variant != "realistic") throw UsageError("--voxel-mm needs --variant realistic");
    if (*voxel < 10.0 || *voxel > 100.0) throw UsageError("--voxel-mm must lie in [10, 100]");
    settings.fusion_voxel_m = *voxel / 1000.0;
  }
  if (settings.mesh && ext == ".pcd") throw UsageError("a .pcd file holds a cloud, not a mesh");
  if (const auto noise = args.number("noise-mm")) {
    if (*noise < 0.0 || *noise > 500.0) throw UsageError("--noise-mm must lie in [0, 500]");
    settings.noise_m = *noise / 1000.0;
  }
  if (const auto outliers = args.number("outliers")) {
    if (*outliers < 0.0 || *outliers > 0.9) throw UsageError("--outliers must lie in [0, 0.9]");
    settings.outlier_fraction = *outliers;
  }
  if (const auto views = args.number("views")) {
    if (*views != 1.0 && *views != 2.0) throw UsageError("--views must be 1 or 2");
    settings.viewpoints = static_cast<int>(*views);
  }
  if (const auto gap = args.numbers("table-gap", 2)) {
    if ((*gap)[0] < 0.0 || (*gap)[1] < (*gap)[0])
      throw UsageError("--table-gap needs MIN,MAX metres with 0 <= MIN <= MAX");
    settings.table_gap_min_m = (*gap)[0];
    settings.table_gap_max_m = (*gap)[1];
  }
  settings.table = !args.flag("no-table");
  settings.wall = !args.flag("no-wall");
  settings.clutter = !args.flag("no-clutter");

  const SyntheticScene made = makeSyntheticScene(robot.model, robot.kinematics, q, settings);
  ScanSaveSettings save;
  save.binary = !args.flag("ascii");
  if (settings.mesh)
    saveMesh(out, made.mesh, save);
  else
    saveCloud(out, made.cloud, save);

  nlohmann::json views = nlohmann::json::array();
  for (const auto& v : made.viewpoints) views.push_back(point(v));
  nlohmann::json report = {{"T_world_base", rowMajor(made.T_world_base)},
                           {"file", out},
                           {"head", point(made.viewpoints.front())},
                           {"viewpoints", views},
                           {"floor_z_m", made.floor_z_m},
                           {"table_gap_m", made.table_gap_m},
                           {"robot_points", made.robot_points},
                           {"variant", variant},
                           {"outlier_fraction", made.outlier_fraction},
                           {"warp_mm", 1000.0 * made.warp_m},
                           {"T_world_base_warped", rowMajor(made.T_world_base_warped)}};
  if (settings.mesh) {
    report["vertices"] = made.mesh.vertices.size();
    report["triangles"] = made.mesh.triangles.size();
  } else {
    report["points"] = made.cloud.size();
  }
  printJson(report);
  return 0;
}

Eigen::Isometry3d readGuessFile(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw LoadError(file, 0, "guess", "cannot read the file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  std::vector<double> values;
  const auto json = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (json.is_object() && json.contains("T_world_base")) {
    for (const auto& v : json["T_world_base"])
      values.push_back(v.is_number() ? v.get<double>() : std::nan(""));
  } else {
    for (char& c : text)
      if (c == ',' || c == '[' || c == ']' || c == ';') c = ' ';
    std::istringstream tokens(text);
    for (std::string token; tokens >> token;) {
      try {
        values.push_back(parseNumber(token, "value"));
      } catch (const UsageError&) {
        throw LoadError(file, 0, "guess", "'" + token + "' is not a number");
      }
    }
  }
  if (values.size() != 16)
    throw LoadError(
        file, 0, "guess",
        "needs 16 numbers (a 4x4 T_world_base, row-major), found " + std::to_string(values.size()));
  Eigen::Isometry3d T;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T.matrix()(r, c) = values[static_cast<std::size_t>(4 * r + c)];
  if (!T.matrix().allFinite()) throw LoadError(file, 0, "guess", "the matrix is not finite");
  if (!T.matrix().row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1), 1e-9))
    throw LoadError(file, 0, "guess", "the last row must be 0 0 0 1");
  const Eigen::Matrix3d R = T.linear();
  if (!(R.transpose() * R).isIdentity(1e-4) || R.determinant() < 0)
    throw LoadError(file, 0, "guess", "the rotation part is not orthonormal");
  return T;
}

int registerCommand(const std::vector<std::string>& argv) {
  auto options = robotOptions();
  options.insert({"joints", "scene", "guess", "guess-file", "method", "points", "crop-radius",
                  "mls-radius", "head", "seed", "voxel", "geometry", "model-points", "min-fitness",
                  "max-rms-mm", "max-ambiguity", "min-explained", "search-extent", "yaw-step"});
  const Arguments args(argv, options, {"poisson", "all-surfaces", "candidates"});
  if (args.has("guess") == args.has("guess-file"))
    throw UsageError("give exactly one of --guess x,y,z,yaw_deg and --guess-file FILE");
  Eigen::Isometry3d guess;
  if (args.has("guess")) {
    const Eigen::VectorXd g = *args.numbers("guess", 4);
    guess = seedPose(g.head<3>(), g[3] * M_PI / 180.0);
  } else {
    guess = readGuessFile(args.require("guess-file"));
  }
  RegistrationSettings settings;
  if (const auto method = args.value("method")) {
    if (*method == "ours")
      settings.method = RegistrationMethod::Ours;
    else if (*method == "paper")
      settings.method = RegistrationMethod::Paper;
    else
      throw UsageError("--method must be 'ours' or 'paper', got '" + *method + "'");
  }
  settings.scene_points = countOption(args, "points", settings.scene_points);
  settings.model_points = countOption(args, "model-points", settings.model_points);
  settings.seed = countOption(args, "seed", settings.seed);
  auto positive = [&](const char* name, double& field) {
    if (const auto value = args.number(name)) {
      if (*value < 0.0) throw UsageError(std::string("--") + name + " must not be negative");
      field = *value;
    }
  };
  positive("crop-radius", settings.crop_radius_m);
  positive("mls-radius", settings.mls_radius_m);
  positive("voxel", settings.voxel_m);
  positive("search-extent", settings.search_extent_m);
  positive("yaw-step", settings.yaw_step_deg);
  positive("min-fitness", settings.min_fitness);
  positive("max-rms-mm", settings.max_rms_mm);
  positive("max-ambiguity", settings.max_ambiguity);
  positive("min-explained", settings.min_explained);
  if (const auto head = args.numbers("head", 3)) settings.head_world = *head;
  if (const auto geometry = args.value("geometry")) {
    if (*geometry == "visual")
      settings.geometry = RobotGeometry::Visual;
    else if (*geometry == "collision")
      settings.geometry = RobotGeometry::Collision;
    else
      throw UsageError("--geometry must be 'visual' or 'collision'");
  }
  settings.poisson_disk = args.flag("poisson");
  settings.visible_only = !args.flag("all-surfaces");

  const LoadedRobot robot = loadRobot(args, /*load_meshes=*/true);
  const Eigen::VectorXd q = jointsOption(args, "joints", robot.model, robot.kinematics);
  if (!robot.kinematics.withinLimits(q)) throw UsageError("--joints lies outside the joint limits");
  const Scan scan = loadScan(args.require("scene"));

  const RegistrationResult result =
      registerRobot(scan, robot.model, robot.kinematics, q, guess, settings);
  if (result.status != RegistrationStatus::Ok) throw std::runtime_error(result.message);

  nlohmann::json times = nlohmann::json::object();
  for (const auto& stage : result.time_ms) times[stage.stage] = stage.ms;
  times["total"] = result.total_ms;
  nlohmann::json report = {
      {"T_world_base", rowMajor(result.T_world_base)},
      {"rms_mm", result.rms_mm},
      {"fitness", result.fitness},
      {"overlap", result.overlap},
      {"explained", result.explained},
      {"converged", result.converged},
      {"hit_max_iterations", result.hit_max_iterations},
      {"iterations", result.iterations},
      {"ambiguity", finiteOrNull(result.ambiguity)},
      {"hypotheses", result.hypotheses},
      {"floor_found", result.floor_found},
      {"sigma_mm", result.sigma_translation_mm},
      {"sigma_deg", result.sigma_rotation_deg},
      {"bound_mm", result.bound_mm},
      {"bound_deg", result.bound_deg},
      {"accepted", result.gate.accepted},
      {"advice", result.advice.empty() ? nlohmann::json(nullptr) : nlohmann::json(result.advice)},
      {"gate",
       {{"accepted", result.gate.accepted},
        {"failed",
         result.gate.failed.empty() ? nlohmann::json(nullptr) : nlohmann::json(result.gate.failed)},
        {"reason", result.gate.reason},
        {"min_fitness", settings.min_fitness},
        {"max_rms_mm", settings.max_rms_mm},
        {"min_explained", settings.min_explained},
        {"max_ambiguity", settings.max_ambiguity}}},
      {"method", methodName(settings.method)},
      {"scene_points", result.scene_points},
      {"model_points", result.model_points},
      {"inlier_distance_m", result.inlier_distance_m},
      {"time_ms", times}};
  if (args.flag("candidates")) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& c : result.candidates) {
      const Eigen::Vector3d x = c.T_world_base.linear().col(0);
      list.push_back({{"xyz", point(c.T_world_base.translation())},
                      {"yaw_deg", std::atan2(x.y(), x.x()) * 180.0 / M_PI},
                      {"search_score", c.search_score},
                      {"score", c.score},
                      {"finalist", c.finalist}});
    }
    report["candidates"] = list;
  }
  printJson(report);
  if (!result.gate.accepted) {
    std::cerr << "handguide-cli register: rejected by the quality gate: " << result.gate.reason
              << (result.advice.empty() ? "" : "; " + result.advice) << '\n';
    return 3;
  }
  return 0;
}

std::vector<Command> registrationCommands() {
  return {
      {"scene", "synthetic headset scan of a robot cell, with ground truth",
       "usage: handguide-cli scene [MODEL] --joints q --out FILE [options]\n\n"
       "Builds a robot cell around the robot posed at q (radians): floor, a table close to the\n"
       "base, a wall behind it and clutter; keeps what one or two headset viewpoints 1.5-2.5 m\n"
       "away can see; adds Gaussian noise and outliers; writes FILE (.ply/.pcd: a cloud;\n"
       ".obj/.stl or --mesh: a spatial mesh). Prints {T_world_base:[16 row-major], head,\n"
       "viewpoints, ...}; the world frame is z up.\n\n"
       "Options:\n"
       "  --seed N             random seed (default 1): same seed, same scene\n"
       "  --points N           points in the scan (default 16000)\n"
       "  --noise-mm S         Gaussian noise per axis, mm (default 8)\n"
       "  --outliers F         share of outliers (default 0.02)\n"
       "  --views 1|2          headset viewpoints (default: random)\n"
       "  --table-gap MIN,MAX  gap between the robot's foot and the table, m (default 0.15,0.3)\n"
       "  --no-table, --no-wall, --no-clutter   leave parts of the cell out\n"
       "  --variant ideal|realistic  ideal (default): the model's own surface, the base level\n"
       "                       on the floor; realistic: a headset-like mesh (the visible surface\n"
       "                       fused into a 2-5 cm TSDF, holes at grazing views, a 0-2 cm warp,\n"
       "                       re-tessellating the visual surface, a dress pack on odd seeds, the\n"
       "                       base tilted\n"
       "                       0-2 deg or on a plinth, 2-15 % floating fragments)\n"
       "  --warp-mm A, --voxel-mm V   realistic: the warp amplitude and the TSDF voxel\n"
       "  --mesh               write a triangle mesh instead of a cloud\n"
       "  --ascii              ASCII instead of binary files\n" +
           robotOptionsHelp(),
       scene, 60},
      {"register", "register the robot model to a headset scan (referencing)",
       "usage: handguide-cli register [MODEL] --joints q --scene FILE\n"
       "                              (--guess x,y,z,yaw_deg | --guess-file FILE) [options]\n\n"
       "Refines the guess (the robot base origin in the world frame and its yaw about world z;\n"
       "or a 4x4 T_world_base, row-major text) by registering the robot posed at q (radians)\n"
       "to the scan (.ply, .obj, .stl, .pcd). Prints {T_world_base:[16], rms_mm, fitness,\n"
       "overlap, explained, converged, iterations, ambiguity, accepted, gate:{failed, reason},\n"
       "time_ms:{stage: ms, total}}. The gate accepts when fitness, RMS, explained and\n"
       "ambiguity all pass; failed names the first that did not. advice (null when none): on a\n"
       "rejected scan of one side of the robot, the side to scan it from as well.\n"
       "Exit status 3 (with the JSON still printed) when the quality gate rejects the result.\n\n"
       "Options:\n"
       "  --method ours|paper  our pipeline (default) or the paper's (PCL MLS + PCL ICP)\n"
       "  --points N           samples drawn from mesh scans (default 16000)\n"
       "  --crop-radius M      scan kept around the seed, m (default: auto; paper 2.5)\n"
       "  --mls-radius M       MLS smoothing radius, m (0: none; default ours none, paper 0.05)\n"
       "  --head x,y,z         headset position while scanning, world frame (default: 2 m in\n"
       "                       front of the robot, 1.6 m above its base)\n"
       "  --seed N             random seed (default 1)\n"
       "  --voxel M            finest voxel, m (default 0.012)\n"
       "  --search-extent M    translation searched around the seed, +-m per axis (default 0.6)\n"
       "  --yaw-step DEG       step of the yaw ring searched over the full circle (default 10)\n"
       "  --geometry visual|collision   model surface to register (default visual)\n"
       "  --model-points N     samples of the robot surface (default 20000)\n"
       "  --all-surfaces       use the whole robot surface, not only what the headset saw\n"
       "  --poisson            Poisson-disk instead of uniform sampling of mesh scans\n"
       "  --candidates         list every hypothesis the search refined (diagnostics)\n"
       "  --min-fitness F      gate: least inlier share of the visible model (default 0.35)\n"
       "  --max-rms-mm R       gate: largest closest-point RMS (default 12)\n"
       "  --min-explained E    gate: least share of the scan near the robot that lies on it\n"
       "                       (default 0.88)\n"
       "  --max-ambiguity A    gate: largest runner-up/best support ratio (default 0.85)\n" +
           robotOptionsHelp(),
       registerCommand, 61}};
}

const CommandRegistrar registrar(registrationCommands());

}  // namespace
}  // namespace hg::cli
