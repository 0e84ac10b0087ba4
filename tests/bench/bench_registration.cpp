// Registration benchmarks: the paper's pipeline (PCL MLS + PCL ICP) and ours, side by side in one
// run, on the same synthetic scans and the same seeds.
//
//   hg_bench_registration                      Google Benchmark: loading, sampling, and one
//                                              registration per pipeline and scan size
//   hg_bench_registration --sweep [options]    the paper's seed sweeps against ground truth:
//                                              success, errors, per-stage times, a table
// Sweep options (defaults in brackets):
//   --variants ideal,realistic  scene variants (synthetic_scene.hpp): ideal = the model's own
//                           surface as a cloud, level base; realistic = a fused headset mesh
//                           (TSDF, warp, holes, cables, tilt/plinth, fragments, no viewpoint)
//   --sizes 16000,256000    scan sizes (realistic: samples drawn from the mesh)
//   --scenes N              scenes per size [3]
//   --methods ours,paper    pipelines             --noise-mm S      scan noise [8]
//   --yaw-step DEG [18]     yaw sweep step over the full circle
//   --grid-stride K [1]     ours: every K-th point of the 0.1 m grid in the 1 m cube (11³)
//   --paper-grid-stride K [5]  paper: every K-th grid point (both pipelines run these)
//   --head scan|default     pass the scan's headset position, or use the default [ideal: scan,
//                           realistic: default, the viewpoint unknown]
//   --table-gap MIN,MAX     table gap range, m [0.15,0.3]   --quiet  no per-failure lines
//   --second-view           realistic one-viewpoint scenes rejected with advice: the same cell
//                           scanned from the advised side as well, registered again
//   --oracle-dress-pack     a measurement: the scene's dress pack (the generator's hoses)
//                           added to the registration's model as a visual of the base link
//   --realistic-set K=V,... override the realistic variant (voxel, warp, outliers, tilt_deg,
//                           plinth, cables, collision, grazing_deg) to see what each costs
// Columns: success = under 10 mm and 1° from the truth (the paper's); fit = the error against
// the best rigid explanation of the warped robot (the truth when unwarped); rgt = right in issue
// #27's sense, within the variant's tolerance of the truth (kIdealTolerance 10 mm / 1°,
// kRealisticTolerance 20 mm / 2°): acc|rgt is the share of right results accepted, acc|wrg the
// wrong ones accepted / all wrong ones. b cover: the accepted results whose translation and
// rotation errors both lie within their 95 % bound (RegistrationResult::bound_mm, bound_deg);
// b/e mm, b/e °: the median over accepted results of bound / true error.
// w+c: wrong (against the truth) but stopped on the convergence test; w+max: wrong and stopped on
// the iteration limit (PCL's hasConverged() is true for both). Per variant and size: the gate on
// poses known to be wrong (the truth moved by 3–15 cm or turned by 4–180°) and the reasons of
// rejections. Times: wall time per registration (`ms`, the stages) and the calling thread's CPU
// time (`CPU`, also in the speed-up lines), which a loaded machine inflates less.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/model/mesh_io.hpp"
#include "core/registration/random.hpp"
#include "core/registration/registration_bound.hpp"
#include "core/registration/robot_registration.hpp"
#include "core/registration/scan_io.hpp"
#include "core/registration/surface_sampling.hpp"
#include "synthetic/synthetic_scene.hpp"
#include "tests/support/registration_truth.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/test_paths.hpp"

namespace {

using hg::RegistrationMethod;

using hg::test::homePose;
using hg::test::PoseError;
using hg::test::poseError;

/// The paper's success criterion: under 10 mm and 1°.
bool succeeded(const PoseError& e) { return e.mm < 10.0 && e.deg < 1.0; }

/// Issue #27's tolerance: a result is right within this of the truth. The ideal variant keeps
/// the paper's; a headset-quality mesh (2–5 cm, warped) can tell no better than 20 mm / 2°.
constexpr PoseError kIdealTolerance{10.0, 1.0};
constexpr PoseError kRealisticTolerance{20.0, 2.0};

bool within(const PoseError& e, const PoseError& tolerance) {
  return e.mm <= tolerance.mm && e.deg <= tolerance.deg;
}

/// A user-like seed: the true base origin off by 5 cm in a random direction, the yaw by ±10°,
/// no tilt (the seed cube is placed upright).
Eigen::Isometry3d userSeed(const Eigen::Isometry3d& truth, std::uint64_t seed) {
  hg::Rng rng(seed * 977 + 5);
  Eigen::Vector3d d(rng.normal(), rng.normal(), rng.normal());
  d = 0.05 * d.normalized();
  const Eigen::Vector3d x = truth.linear().col(0);
  const double yaw =
      std::atan2(x.y(), x.x()) + (rng.uniform() < 0.5 ? -1.0 : 1.0) * 10.0 * M_PI / 180.0;
  return hg::seedPose(truth.translation() + d, yaw);
}

struct Scene {
  hg::SyntheticScene made;
  hg::Scan scan;                                       ///< ideal: the cloud; realistic: the mesh
  double noise_m = 0.0, gap_min = 0.0, gap_max = 0.0;  ///< as made
};

/// --realistic-set NAME=VALUE,...: overrides of the realistic variant's settings (voxel, warp,
/// outliers, tilt_deg, plinth, cables 0|1, collision 0|1, grazing_deg), to see what each costs.
std::map<std::string, double> realistic_overrides;

void applyOverrides(hg::SyntheticSceneSettings& s) {
  for (const auto& [name, value] : realistic_overrides) {
    if (name == "voxel") s.fusion_voxel_m = value;
    if (name == "warp") s.warp_m = value;
    if (name == "outliers") s.outlier_fraction = value;
    if (name == "tilt_deg") s.base_tilt_rad = value * M_PI / 180.0;
    if (name == "plinth") s.plinth_height_m = value;
    if (name == "cables") s.cables = value != 0.0;
    if (name == "collision")
      s.scan_geometry = value != 0.0 ? hg::RobotGeometry::Collision : hg::RobotGeometry::Visual;
    if (name == "grazing_deg") s.grazing_deg = value;
  }
}

/// A scene of the ideal variant (a cloud of `points`) or the realistic one (a mesh; the
/// registration samples it).
Scene makeScene(bool realistic, std::size_t points, std::uint64_t seed, double noise_m,
                double gap_min, double gap_max, const std::vector<double>& azimuths_deg = {}) {
  const auto& robot = hg::test::kr5();
  hg::SyntheticSceneSettings settings =
      realistic ? hg::realisticSceneSettings(seed) : hg::SyntheticSceneSettings{};
  if (realistic) applyOverrides(settings);
  settings.seed = seed;
  settings.points = points;
  settings.noise_m = noise_m;
  settings.table_gap_min_m = gap_min;
  settings.table_gap_max_m = gap_max;
  settings.view_azimuths_deg = azimuths_deg;
  Scene scene;
  scene.made = hg::makeSyntheticScene(robot.model, robot.kinematics, homePose(), settings);
  scene.noise_m = noise_m;
  scene.gap_min = gap_min;
  scene.gap_max = gap_max;
  if (realistic)
    scene.scan.mesh = scene.made.mesh;
  else
    scene.scan.cloud = scene.made.cloud;
  return scene;
}

/// --oracle-dress-pack: the robot's model with the scene's dress pack (as the generator made it)
/// as one more visual of the base link, so the registration models the hoses it sees. A
/// measurement of what the unmodelled dress pack costs; the product's model is the URDF's.
hg::RobotModel withDressPack(const hg::RobotModel& model, const hg::KinematicModel& kinematics,
                             const hg::TriangleMesh& dress_pack) {
  hg::RobotModel out = model;
  const std::string& base = kinematics.link_names[static_cast<std::size_t>(kinematics.base_frame)];
  hg::LinkGeometry hoses;
  hoses.source = "dress pack";
  hoses.mesh = dress_pack;
  for (hg::Link& link : out.links)
    if (link.name == base) link.visuals.push_back(hoses);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Sweep mode

struct Run {
  std::string sweep;  ///< user, yaw, translation
  PoseError error;
  PoseError fit_error;  ///< against the best rigid explanation of the warped robot
  bool hit_max = false;
  bool accepted = false;
  bool ok = false;         ///< status Ok
  bool converged = false;  ///< the pipeline reported convergence
  double rms_mm = 0.0;
  double total_ms = 0.0;
  double cpu_ms =
      0.0;  ///< the calling thread's CPU time in registerRobot() (the machine's load aside)
  double bound_mm = 0.0;  ///< the result's 95 % bound (ours; 0 for the paper's)
  double bound_deg = 0.0;
  /// Ours, outside the warp fit's tolerance: the gate's explained share (evaluatePose) at the
  /// result and at the warp fit; NaN otherwise.
  double explained_at_result = std::nan("");
  double explained_at_fit = std::nan("");
  std::map<std::string, double> stages;
  std::string failed;
  std::string label;
};

/// The calling thread's CPU time, ms: registration runs on the calling thread, so this is what
/// it costs whatever else the machine runs.
double threadCpuMs() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return 1e3 * static_cast<double>(now.tv_sec) + 1e-6 * static_cast<double>(now.tv_nsec);
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double at = p * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(at));
  const auto hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (at - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

std::vector<double> splitNumbers(const std::string& text) {
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto comma = text.find(',', start);
    out.push_back(std::atof(text.substr(start, comma - start).c_str()));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

void summarise(const char* title, const std::vector<Run>& runs, const PoseError& tolerance) {
  if (runs.empty()) return;
  std::vector<double> mm, deg, total, fit_mm, fit_deg, ratio_mm, ratio_deg;
  int success = 0, explaining = 0, right = 0, right_accepted = 0, wrong_accepted = 0,
      wrong_converged = 0, wrong_max = 0, bounded = 0, covered = 0;
  std::map<std::string, std::vector<double>> stages;
  for (const auto& r : runs) {
    mm.push_back(r.error.mm);
    deg.push_back(r.error.deg);
    fit_mm.push_back(r.fit_error.mm);
    fit_deg.push_back(r.fit_error.deg);
    total.push_back(r.total_ms);
    success += succeeded(r.error);
    explaining += succeeded(r.fit_error);
    // Right and wrong in issue #27's sense: within the variant's tolerance of the truth.
    const bool is_right = within(r.error, tolerance);
    right += is_right;
    right_accepted += r.accepted && is_right;
    wrong_accepted += r.accepted && !is_right;
    wrong_converged += r.converged && !r.hit_max && !is_right;
    wrong_max += r.hit_max && !is_right;
    // The 95 % bound over accepted results: covered when both errors lie within it.
    if (r.accepted && r.bound_mm > 0.0) {
      ++bounded;
      covered += r.error.mm <= r.bound_mm && r.error.deg <= r.bound_deg;
      ratio_mm.push_back(r.bound_mm / std::max(r.error.mm, 1e-3));
      ratio_deg.push_back(r.bound_deg / std::max(r.error.deg, 1e-4));
    }
    for (const auto& [k, v] : r.stages) stages[k].push_back(v);
  }
  const double n = static_cast<double>(runs.size());
  char wrong[32];
  std::snprintf(wrong, sizeof wrong, "%d/%d", wrong_accepted, static_cast<int>(n) - right);
  std::printf(
      "| %-26s | %5zu | %6.1f%% | %6.1f%% | %6.1f%% | %7.2f | %7.2f | %6.3f | %6.3f | %6.2f | "
      "%6.3f | %6.1f%% | %7s | %6.1f%% | %5.2f | %5.2f | %4d | %5d | %8.1f | %8.1f |\n",
      title, runs.size(), 100.0 * success / n, 100.0 * explaining / n, 100.0 * right / n,
      percentile(mm, 0.5), percentile(mm, 0.95), percentile(deg, 0.5), percentile(deg, 0.95),
      percentile(fit_mm, 0.5), percentile(fit_deg, 0.5),
      right ? 100.0 * right_accepted / right : std::nan(""), wrong,
      bounded ? 100.0 * covered / bounded : std::nan(""), percentile(ratio_mm, 0.5),
      percentile(ratio_deg, 0.5), wrong_converged, wrong_max, percentile(total, 0.5),
      percentile(total, 0.95));
  std::vector<double> cpu;
  for (const auto& r : runs) cpu.push_back(r.cpu_ms);
  char cpu_text[48];
  std::snprintf(cpu_text, sizeof cpu_text,
                "|   CPU %.1f ms; stages (median ms):", percentile(cpu, 0.5));
  std::string line = cpu_text;
  for (const auto& [k, v] : stages) {
    char part[64];
    std::snprintf(part, sizeof part, " %s %.1f;", k.c_str(), percentile(v, 0.5));
    line += part;
  }
  std::map<std::string, int> reasons;
  for (const auto& r : runs)
    if (!r.accepted) ++reasons[r.failed + (within(r.error, tolerance) ? " (right)" : " (wrong)")];
  if (!reasons.empty()) line += " rejections:";
  for (const auto& [k, v] : reasons) line += " " + k + " " + std::to_string(v) + ";";
  std::printf("%s\n", line.c_str());
  // Whether the scan could tell a wrong result from the warp fit: how many results outside the
  // tolerance explain the scan at least as well as the fit does (within half a point).
  int judged = 0, as_well = 0;
  double worst_accepted_mm = 0.0, worst_accepted_deg = 0.0;
  for (const auto& r : runs) {
    if (!std::isnan(r.explained_at_result)) {
      ++judged;
      as_well += r.explained_at_result >= r.explained_at_fit - 0.005;
    }
    if (r.accepted && !within(r.error, tolerance)) {
      worst_accepted_mm = std::max(worst_accepted_mm, r.fit_error.mm);
      worst_accepted_deg = std::max(worst_accepted_deg, r.fit_error.deg);
    }
  }
  if (judged > 0)
    std::printf(
        "|   outside the warp fit's tolerance: %d, of which the scan is explained as well at the "
        "result as at the fit: %d; the wrong results accepted lie within %.1f mm and %.2f deg of "
        "the fit\n",
        judged, as_well, worst_accepted_mm, worst_accepted_deg);
}

/// Poses known to be wrong: the truth moved by 3–15 cm or turned by 4–180° about its z.
std::vector<Eigen::Isometry3d> wrongPoses(const Eigen::Isometry3d& truth) {
  std::vector<Eigen::Isometry3d> out;
  for (const double cm : {3.0, 5.0, 15.0})
    for (int axis = 0; axis < 3; ++axis) {
      Eigen::Isometry3d T = truth;
      T.translation() += 0.01 * cm * truth.linear().col(axis);
      out.push_back(T);
    }
  for (const double deg : {4.0, 10.0, -25.0, 90.0, 180.0}) {
    Eigen::Isometry3d T = truth;
    T.linear() = truth.linear() *
                 Eigen::AngleAxisd(deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    out.push_back(T);
  }
  return out;
}

/// --second-view: on the realistic one-viewpoint scenes, the user seed's result and, when it
/// was rejected with a side to scan from, the same cell scanned from there as well.
struct SecondViews {
  int scenes = 0, right = 0, accepted_right = 0, rejected = 0, advised = 0, advised_right = 0;
  int then_right = 0, then_accepted_right = 0, then_accepted_wrong = 0;
  void print() const {
    std::printf(
        "second view (one-viewpoint scenes, user seeds; right: within 20 mm / 2 deg of the truth): "
        "%d scenes, %d right, %d accepted and right; %d rejected, %d of them with advice (%d of "
        "those right); scanned again from the advised side: %d right, %d accepted and right, %d "
        "accepted and wrong\n",
        scenes, right, accepted_right, rejected, advised, advised_right, then_right,
        then_accepted_right, then_accepted_wrong);
  }
};

/// Right on a headset mesh: within 20 mm and 2° of the truth (issue 27's tolerance).
bool rightOnAMesh(const PoseError& e) { return e.mm < 20.0 && e.deg < 2.0; }

void secondView(const Scene& scene, int s, const Eigen::Isometry3d& seed,
                const hg::RegistrationSettings& settings, const hg::RegistrationResult& first,
                SecondViews& tally) {
  const auto& robot = hg::test::kr5();
  const Eigen::Isometry3d& truth = scene.made.T_world_base;
  const bool right = rightOnAMesh(poseError(truth, first.T_world_base));
  ++tally.scenes;
  tally.right += right;
  tally.accepted_right += right && first.gate.accepted;
  if (first.gate.accepted) return;
  ++tally.rejected;
  const std::optional<hg::RobotSide> side = hg::sideToScan(first.side_coverage);
  if (!side) return;
  ++tally.advised;
  tally.advised_right += right;
  // The viewpoint's azimuth about the base, and the advised side's (the wall stands behind the
  // robot: its back is scanned from beside it).
  const Eigen::Vector3d eye = truth.inverse() * scene.made.viewpoints.front();
  const double seen = std::atan2(eye.y(), eye.x()) * 180.0 / M_PI;
  const double from = *side == hg::RobotSide::Left    ? 90.0
                      : *side == hg::RobotSide::Right ? -90.0
                      : *side == hg::RobotSide::Front ? 0.0
                                                      : (seen > 0.0 ? -100.0 : 100.0);
  const Scene again = makeScene(true, 16000, 1000 + static_cast<std::uint64_t>(s), scene.noise_m,
                                scene.gap_min, scene.gap_max, {seen, from});
  const hg::RegistrationResult second =
      hg::registerRobot(again.scan, robot.model, robot.kinematics, homePose(), seed, settings);
  const PoseError e = poseError(again.made.T_world_base, second.T_world_base);
  tally.then_right += rightOnAMesh(e);
  tally.then_accepted_right += rightOnAMesh(e) && second.gate.accepted;
  tally.then_accepted_wrong += !rightOnAMesh(e) && second.gate.accepted;
  std::printf(
      "  [second view, scene %d] %s: scanned from %.0f and %.0f deg: err %.1f mm %.2f deg, %s\n", s,
      first.advice.c_str(), seen, from, e.mm, e.deg,
      second.gate.accepted ? "accepted" : second.gate.reason.c_str());
}

int sweep(int argc, char** argv) {
  std::vector<double> sizes = {16000, 256000};
  int scenes = 3, grid_stride = 1, paper_grid_stride = 5;
  double noise_mm = 8.0, yaw_step = 18.0, gap_min = 0.15, gap_max = 0.3;
  std::string head_mode = "auto";  // auto: ideal from the scan, realistic the default
  std::vector<bool> variants = {false, true};
  bool ours = true, paper = true, quiet = false, user_only = false, from_truth = false,
       print_all = false, second_view = false, oracle_dress_pack = false;
  double search_extent = -1.0;
  int first_scene = 0;
  double mls_radius = -1.0;
  int hypotheses = 0;
  bool level_floor = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
    if (a == "--sizes")
      sizes = splitNumbers(next());
    else if (a == "--scenes")
      scenes = std::atoi(next().c_str());
    else if (a == "--noise-mm")
      noise_mm = std::atof(next().c_str());
    else if (a == "--yaw-step")
      yaw_step = std::atof(next().c_str());
    else if (a == "--grid-stride")
      grid_stride = std::max(1, std::atoi(next().c_str()));
    else if (a == "--paper-grid-stride")
      paper_grid_stride = std::max(1, std::atoi(next().c_str()));
    else if (a == "--head")
      head_mode = next();
    else if (a == "--quiet")
      quiet = true;
    else if (a == "--hypotheses")
      hypotheses = std::atoi(next().c_str());
    else if (a == "--mls-radius")
      mls_radius = std::atof(next().c_str());
    else if (a == "--first-scene")
      first_scene = std::atoi(next().c_str());
    else if (a == "--user-only")
      user_only = true;
    else if (a == "--from-truth")
      from_truth = true;
    else if (a == "--print-all")
      print_all = true;
    else if (a == "--second-view")
      second_view = true;
    else if (a == "--oracle-dress-pack")
      oracle_dress_pack = true;
    else if (a == "--no-level-floor")
      level_floor = false;
    else if (a == "--search-extent")
      search_extent = std::atof(next().c_str());
    else if (a == "--table-gap") {
      const auto g = splitNumbers(next());
      gap_min = g.at(0);
      gap_max = g.at(1);
    } else if (a == "--realistic-set") {
      const std::string list = next();
      std::size_t start = 0;
      while (start < list.size()) {
        const auto comma = std::min(list.find(',', start), list.size());
        const std::string item = list.substr(start, comma - start);
        const auto eq = item.find('=');
        if (eq != std::string::npos)
          realistic_overrides[item.substr(0, eq)] = std::atof(item.substr(eq + 1).c_str());
        start = comma + 1;
      }
    } else if (a == "--variants") {
      const std::string v = next();
      variants.clear();
      if (v.find("ideal") != std::string::npos) variants.push_back(false);
      if (v.find("realistic") != std::string::npos) variants.push_back(true);
    } else if (a == "--methods") {
      const std::string m = next();
      ours = m.find("ours") != std::string::npos;
      paper = m.find("paper") != std::string::npos;
    }
  }
  const auto& robot = hg::test::kr5();
  const Eigen::VectorXd q = homePose();
  std::string home_deg;  // the SRDF's home, as the header says it
  for (Eigen::Index i = 0; i < q.size(); ++i)
    home_deg += (i ? "," : "") + std::to_string(static_cast<int>(std::lround(q[i] * 180 / M_PI)));
  std::printf(
      "# registration sweep: KR 5 arc at home (%s deg), noise %.1f mm, table gap "
      "%.2f-%.2f m, "
      "head %s, %d scenes per size\n",
      home_deg.c_str(), noise_mm, gap_min, gap_max,
      head_mode == "auto" ? "ideal: from the scan, realistic: default (unknown)"
                          : head_mode.c_str(),
      scenes);
  std::printf(
      "# yaw sweep: %.0f deg steps over the full circle; translation sweep: 0.1 m grid in a 1 m "
      "cube "
      "(11^3 = 1331 points), ours every %d-th, paper (and ours on the same) every %d-th\n",
      yaw_step, grid_stride, paper_grid_stride);
  std::printf(
      "# success: < 10 mm and < 1 deg from the truth; fit ok: < 10 mm and < 1 deg from the warp "
      "fit; rgt MM/DEG: right, within the variant's tolerance of the truth (ideal 10 mm / 1 deg, "
      "realistic 20 mm / 2 deg); acc|rgt: right results accepted; acc|wrg: wrong results "
      "accepted / wrong results; b cover: accepted results whose errors lie within their 95 %% "
      "bound; b/e: median bound / true error over accepted results; w+c: wrong, stopped on the "
      "convergence test; w+max: wrong, stopped on the iteration limit; fit: error against the "
      "best rigid explanation of the warped robot\n\n");
  std::map<std::uint64_t, Scene> realistic_scenes;  // the mesh does not depend on the size
  for (const bool realistic : variants)
    for (double size : sizes) {
      const bool scan_head = head_mode == "scan" || (head_mode == "auto" && !realistic);
      std::map<std::string, std::vector<Run>> table;    // "<method> <sweep>" → runs
      std::map<std::string, std::vector<Run>> by_kind;  // the user seeds by viewpoints and cables
      SecondViews second_views;  // --second-view: the one-viewpoint scenes scanned again
      int wrong_poses = 0, wrong_poses_accepted = 0;
      std::map<std::string, int> wrong_pose_reasons;
      for (int s = first_scene; s < first_scene + scenes; ++s) {
        const std::uint64_t scene_seed = 1000 + static_cast<std::uint64_t>(s);
        if (realistic && !realistic_scenes.count(scene_seed))
          realistic_scenes.emplace(
              scene_seed, makeScene(true, 16000, scene_seed, noise_mm / 1000.0, gap_min, gap_max));
        const Scene scene = realistic ? realistic_scenes.at(scene_seed)
                                      : makeScene(false, static_cast<std::size_t>(size), scene_seed,
                                                  noise_mm / 1000.0, gap_min, gap_max);
        const Eigen::Isometry3d& truth = scene.made.T_world_base;
        const hg::RobotModel model =
            oracle_dress_pack && !scene.made.dress_pack.empty()
                ? withDressPack(robot.model, robot.kinematics, scene.made.dress_pack)
                : robot.model;
        hg::SyntheticSceneSettings made = hg::realisticSceneSettings(scene_seed);
        applyOverrides(made);  // what the realistic scene was made with
        if (print_all && realistic) {
          std::printf(
              "  scene %d: tsdf %.1f cm, warp %.1f cm, outliers %.0f%%, tilt %.2f deg, plinth %.2f "
              "m, dress pack %d, %zu viewpoints; warp fit %.1f mm %.2f deg from the truth\n",
              s, 100 * made.fusion_voxel_m, 100 * made.warp_m, 100 * made.outlier_fraction,
              made.base_tilt_rad * 180 / M_PI, made.plinth_height_m, made.cables ? 1 : 0,
              scene.made.viewpoints.size(), poseError(truth, scene.made.T_world_base_warped).mm,
              poseError(truth, scene.made.T_world_base_warped).deg);
        }
        for (const auto& wrong : wrongPoses(truth)) {
          hg::RegistrationSettings settings;
          settings.scene_points = static_cast<std::size_t>(size);
          if (scan_head) settings.head_world = scene.made.viewpoints.front();
          const hg::RegistrationResult judged =
              hg::evaluatePose(scene.scan, model, robot.kinematics, q, wrong, settings);
          ++wrong_poses;
          wrong_poses_accepted += judged.gate.accepted;
          ++wrong_pose_reasons[judged.gate.accepted ? "accepted" : judged.gate.failed];
          if (print_all)
            std::printf(
                "  [wrong pose, scene %d] err %.0f mm %.0f deg: fitness %.2f rms %.1f expl %.3f "
                "%s\n",
                s, poseError(truth, wrong).mm, poseError(truth, wrong).deg, judged.fitness,
                judged.rms_mm, judged.explained, judged.gate.accepted ? "ACCEPTED" : "");
        }
        Eigen::Isometry3d base_seed = userSeed(truth, static_cast<std::uint64_t>(s));
        double explained_at_fit = std::nan("");          // evaluated once, when a result needs it
        std::optional<hg::RegistrationResult> at_truth;  // likewise: the gate's view of the truth
        if (from_truth) {
          const Eigen::Vector3d x = truth.linear().col(0);
          base_seed = hg::seedPose(truth.translation(), std::atan2(x.y(), x.x()));
        }
        struct Seed {
          std::string sweep;
          Eigen::Isometry3d T;
          bool paper;
          std::string label;
        };
        std::vector<Seed> seeds;
        seeds.push_back({"user", base_seed, true, "user"});
        const int yaws = user_only ? 0 : static_cast<int>(std::lround(360.0 / yaw_step));
        for (int k = 0; k < yaws; ++k) {
          Eigen::Isometry3d T = base_seed;
          T.linear() = base_seed.linear() *
                       Eigen::AngleAxisd(k * yaw_step * M_PI / 180.0, Eigen::Vector3d::UnitZ())
                           .toRotationMatrix();
          seeds.push_back(
              {"yaw", T, true, "yaw " + std::to_string(static_cast<int>(k * yaw_step))});
        }
        int index = 0;
        for (int i = user_only ? 6 : -5; i <= 5; ++i)
          for (int j = -5; j <= 5; ++j)
            for (int k = -5; k <= 5; ++k, ++index) {
              const bool for_paper = index % paper_grid_stride == 0;
              if (index % grid_stride != 0 && !for_paper) continue;
              Eigen::Isometry3d T = base_seed;
              T.translation() += 0.1 * Eigen::Vector3d(i, j, k);
              char label[64];
              std::snprintf(label, sizeof label, "offset %+.1f,%+.1f,%+.1f", 0.1 * i, 0.1 * j,
                            0.1 * k);
              seeds.push_back(
                  {for_paper ? "translation" : "translation-full", T, for_paper, label});
            }
        for (const auto& seed : seeds) {
          for (int m = 0; m < 2; ++m) {
            const RegistrationMethod method =
                m == 0 ? RegistrationMethod::Ours : RegistrationMethod::Paper;
            if ((method == RegistrationMethod::Ours && !ours) ||
                (method == RegistrationMethod::Paper && (!paper || !seed.paper)))
              continue;
            hg::RegistrationSettings settings;
            settings.method = method;
            settings.seed = 1;
            settings.scene_points = static_cast<std::size_t>(size);
            if (scan_head) settings.head_world = scene.made.viewpoints.front();
            if (search_extent >= 0.0) settings.search_extent_m = search_extent;
            settings.mls_radius_m = mls_radius;
            if (hypotheses > 0) settings.hypotheses = hypotheses;
            settings.level_floor = level_floor;
            if (from_truth) settings.yaw_step_deg = 360.0;
            const double cpu_before = threadCpuMs();
            const hg::RegistrationResult result =
                hg::registerRobot(scene.scan, model, robot.kinematics, q, seed.T, settings);
            const double cpu_ms = threadCpuMs() - cpu_before;
            Run run;
            run.cpu_ms = cpu_ms;
            run.sweep = seed.sweep;
            run.error = poseError(truth, result.T_world_base);
            run.fit_error = poseError(scene.made.T_world_base_warped, result.T_world_base);
            run.hit_max = result.hit_max_iterations;
            run.ok = result.status == hg::RegistrationStatus::Ok;
            run.converged = result.converged;
            run.accepted = result.gate.accepted;
            run.failed = result.gate.failed;
            run.rms_mm = result.rms_mm;
            run.total_ms = result.total_ms;
            run.bound_mm = result.bound_mm;
            run.bound_deg = result.bound_deg;
            if (method == RegistrationMethod::Ours && !succeeded(run.fit_error)) {
              if (std::isnan(explained_at_fit))
                explained_at_fit = hg::evaluatePose(scene.scan, model, robot.kinematics, q,
                                                    scene.made.T_world_base_warped, settings)
                                       .explained;
              run.explained_at_fit = explained_at_fit;
              run.explained_at_result = hg::evaluatePose(scene.scan, model, robot.kinematics, q,
                                                         result.T_world_base, settings)
                                            .explained;
            }
            for (const auto& st : result.time_ms) run.stages[st.stage] += st.ms;
            const std::string name = hg::methodName(method);
            table[name + " " + seed.sweep].push_back(run);
            if (realistic && seed.sweep == "user") {  // what the scene's kind costs
              const std::size_t views = scene.made.viewpoints.size();
              by_kind[name + " user, " + std::to_string(views) + (views == 1 ? " view" : " views") +
                      (made.cables ? ", dress pack" : ", no dress pack")]
                  .push_back(run);
            }
            if (seed.sweep == "translation") table[name + " translation-full"].push_back(run);
            if (second_view && realistic && seed.sweep == "user" &&
                method == RegistrationMethod::Ours && scene.made.viewpoints.size() == 1)
              secondView(scene, s, seed.T, settings, result, second_views);
            if (print_all) {
              const Eigen::Vector3d sx = seed.T.linear().col(0);
              std::printf("  seed %.4f,%.4f,%.4f,%.3f\n", seed.T.translation().x(),
                          seed.T.translation().y(), seed.T.translation().z(),
                          std::atan2(sx.y(), sx.x()) * 180.0 / M_PI);
              const Eigen::AngleAxisd rot(truth.linear().transpose() *
                                          result.T_world_base.linear());
              const Eigen::Vector3d rotvec = rot.axis() * rot.angle() * 180.0 / M_PI;
              const Eigen::Vector3d d = truth.linear().transpose() *
                                        (result.T_world_base.translation() - truth.translation());
              std::printf(
                  "  [%s scene %d %s] err %.2f mm %.3f deg (fit %.2f mm %.3f deg; base x %.1f y "
                  "%.1f z %.1f mm), fitness "
                  "%.2f rms %.1f amb %.2f floor %d %.0f ms expl %.3f cov %.2f rot %.3f %.3f %.3f "
                  "conv %d it %d sig %.3f mm %.4f deg bound %.2f mm %.3f deg res %.1f mm "
                  "inlier %.1f mm bend %.2f mm acc %d\n",
                  name.c_str(), s, seed.label.c_str(), run.error.mm, run.error.deg,
                  run.fit_error.mm, run.fit_error.deg, 1000 * d.x(), 1000 * d.y(), 1000 * d.z(),
                  result.fitness, result.rms_mm, result.ambiguity, result.floor_found,
                  result.total_ms, result.explained, result.overlap, rotvec.x(), rotvec.y(),
                  rotvec.z(), result.converged, result.iterations, result.sigma_translation_mm,
                  result.sigma_rotation_deg, result.bound_mm, result.bound_deg,
                  1000.0 * hg::meshResolution(scene.scan, result.T_world_base.translation(), 1.5),
                  1000.0 * result.inlier_distance_m, result.map_bend_mm, result.gate.accepted);
              if (!std::isnan(run.explained_at_result))
                std::printf(
                    "  [%s scene %d %s] explained at the result %.3f, at the warp fit %.3f\n",
                    name.c_str(), s, seed.label.c_str(), run.explained_at_result,
                    run.explained_at_fit);
              // A wrong result: does the truth explain the scan better (a search failure) or
              // not (a bias: the best-explaining pose itself is off)?
              if (!within(run.error, realistic ? kRealisticTolerance : kIdealTolerance)) {
                if (!at_truth)
                  at_truth =
                      hg::evaluatePose(scene.scan, model, robot.kinematics, q, truth, settings);
                std::printf(
                    "  [%s scene %d %s] wrong; at the truth: fitness %.2f expl %.3f acc %d\n",
                    name.c_str(), s, seed.label.c_str(), at_truth->fitness, at_truth->explained,
                    at_truth->gate.accepted);
              }
              const hg::SideCoverage& side = result.side_coverage;
              std::printf(
                  "  [%s scene %d %s] gate %s%s; advice %s; covered front %.2f back %.2f left "
                  "%.2f right %.2f\n",
                  name.c_str(), s, seed.label.c_str(),
                  run.accepted ? "accepted" : "rejected: ", result.gate.reason.c_str(),
                  result.advice.empty() ? "none" : result.advice.c_str(), side.front, side.back,
                  side.left, side.right);
            } else if (!quiet && (!succeeded(run.error) || !run.accepted) &&
                       method == RegistrationMethod::Ours)
              std::printf(
                  "  [%s scene %d %s] err %.1f mm %.2f deg, fitness %.2f rms %.1f amb %.2f, gate "
                  "%s%s\n",
                  name.c_str(), s, seed.label.c_str(), run.error.mm, run.error.deg, result.fitness,
                  result.rms_mm, result.ambiguity,
                  run.accepted ? "accepted" : "rejected: ", result.gate.reason.c_str());
          }
        }
        std::fflush(stdout);
      }
      const PoseError tolerance = realistic ? kRealisticTolerance : kIdealTolerance;
      std::printf("\n## %s variant, %.0f-point scans\n\n", realistic ? "realistic" : "ideal", size);
      char right_header[16];
      std::snprintf(right_header, sizeof right_header, "rgt %.0f/%.0f", tolerance.mm,
                    tolerance.deg);
      std::printf(
          "| %-26s | %5s | %7s | %7s | %7s | %7s | %7s | %6s | %6s | %6s | %6s | %7s | %7s | %7s | "
          "%5s | %5s | %4s | %5s | %8s | %8s |\n",
          "pipeline / sweep", "runs", "success", "fit ok", right_header, "med mm", "p95 mm",
          "med °", "p95 °", "fit mm", "fit °", "acc|rgt", "acc|wrg", "b cover", "b/e mm", "b/e °",
          "w+c", "w+max", "med ms", "p95 ms");
      std::printf("|%s|\n", std::string(217, '-').c_str());
      for (const char* sweep_name : {"user", "yaw", "translation", "translation-full"})
        for (const char* method : {"paper", "ours"}) {
          const std::string key = std::string(method) + " " + sweep_name;
          if (table.count(key)) summarise(key.c_str(), table[key], tolerance);
        }
      for (const auto& [kind, runs] : by_kind) summarise(kind.c_str(), runs, tolerance);
      if (second_view) second_views.print();
      std::printf("gate on %d poses known to be wrong: %d accepted;", wrong_poses,
                  wrong_poses_accepted);
      for (const auto& [k, v] : wrong_pose_reasons) std::printf(" %s %d;", k.c_str(), v);
      std::printf("\n");
      // Speed-up on identical seeds.
      for (const char* sweep_name : {"user", "yaw", "translation"}) {
        const auto a = table.find(std::string("paper ") + sweep_name);
        const auto b = table.find(std::string("ours ") + sweep_name);
        if (a == table.end() || b == table.end()) continue;
        std::vector<double> ta, tb, ca, cb;
        for (const auto& r : a->second) ta.push_back(r.total_ms);
        for (const auto& r : b->second) tb.push_back(r.total_ms);
        for (const auto& r : a->second) ca.push_back(r.cpu_ms);
        for (const auto& r : b->second) cb.push_back(r.cpu_ms);
        std::printf(
            "speed-up (median end to end, %s seeds): %.1fx (paper %.0f ms, ours %.0f ms); CPU time "
            "of the calling thread: %.1fx (paper %.0f ms, ours %.0f ms)\n",
            sweep_name, percentile(ta, 0.5) / percentile(tb, 0.5), percentile(ta, 0.5),
            percentile(tb, 0.5), percentile(ca, 0.5) / percentile(cb, 0.5), percentile(ca, 0.5),
            percentile(cb, 0.5));
      }
      std::printf("\n");
      std::fflush(stdout);
    }
  return 0;
}

// ---------------------------------------------------------------------------------------------
// Google Benchmark mode

/// A 1-million-triangle spatial-mesh-like file (a finely tessellated, rippled floor), binary PLY.
const std::filesystem::path& millionTriangleMesh() {
  static const std::filesystem::path file = [] {
    hg::TriangleMesh mesh;
    const int n = 708;  // 2 · 707² ≈ 1.0 M triangles
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        mesh.vertices.emplace_back(0.005f * i, 0.005f * j,
                                   0.01f * std::sin(0.05f * i) * std::cos(0.07f * j));
    for (int i = 0; i + 1 < n; ++i)
      for (int j = 0; j + 1 < n; ++j) {
        const auto a = static_cast<std::uint32_t>(i * n + j);
        mesh.triangles.emplace_back(a, a + n, a + 1);
        mesh.triangles.emplace_back(a + 1, a + n, a + n + 1);
      }
    const auto path = hg::test::writeTemp("bench/mesh_1m.ply", "");
    hg::saveMesh(path, mesh);
    hg::saveMesh(path.parent_path() / "mesh_1m.stl", mesh);
    return path;
  }();
  return file;
}

void BM_LoadMesh1M_Ply(benchmark::State& state) {
  const auto& file = millionTriangleMesh();
  for (auto _ : state) benchmark::DoNotOptimize(hg::loadScan(file).mesh.triangles.size());
}
BENCHMARK(BM_LoadMesh1M_Ply)->Unit(benchmark::kMillisecond);

void BM_LoadMesh1M_Stl(benchmark::State& state) {
  const auto file = millionTriangleMesh().parent_path() / "mesh_1m.stl";
  for (auto _ : state) benchmark::DoNotOptimize(hg::loadScan(file).mesh.triangles.size());
}
BENCHMARK(BM_LoadMesh1M_Stl)->Unit(benchmark::kMillisecond);

/// The baseline: the same files through assimp, as core/model's robot-mesh loader reads them
/// (triangulate, join identical vertices, drop normals/colours/UVs, sort by primitive type).
void BM_LoadMesh1M_Assimp(benchmark::State& state) {
  const auto file = state.range(0) == 0 ? millionTriangleMesh()
                                        : millionTriangleMesh().parent_path() / "mesh_1m.stl";
  hg::MeshLoadSettings settings;
  settings.use_cache = false;  // the parse itself (the cache came later; the baseline is unchanged)
  for (auto _ : state) benchmark::DoNotOptimize(hg::loadMesh(file, settings).triangles.size());
}
BENCHMARK(BM_LoadMesh1M_Assimp)->Arg(0)->Arg(1)->ArgName("stl")->Unit(benchmark::kMillisecond);

/// The like-for-like baseline: assimp without joining identical vertices, as our readers do
/// (they keep the file's vertices: an STL stays a triangle soup).
void BM_LoadMesh1M_AssimpNoJoin(benchmark::State& state) {
  const auto file = state.range(0) == 0 ? millionTriangleMesh()
                                        : millionTriangleMesh().parent_path() / "mesh_1m.stl";
  hg::MeshLoadSettings settings;
  settings.join_identical_vertices = false;
  settings.use_cache = false;
  for (auto _ : state) benchmark::DoNotOptimize(hg::loadMesh(file, settings).triangles.size());
}
BENCHMARK(BM_LoadMesh1M_AssimpNoJoin)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("stl")
    ->Unit(benchmark::kMillisecond);

/// A COLLADA file like a robot package's visual mesh (100,000 triangles, millimetres), written
/// as plain COLLADA 1.4 text.
const std::filesystem::path& colladaMesh() {
  static const std::filesystem::path file = [] {
    const int n = 224;  // 2 · 223² ≈ 100 k triangles
    std::string positions, indices;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        positions += std::to_string(5.0 * i) + " " + std::to_string(5.0 * j) + " " +
                     std::to_string(10.0 * std::sin(0.05 * i) * std::cos(0.07 * j)) + " ";
    for (int i = 0; i + 1 < n; ++i)
      for (int j = 0; j + 1 < n; ++j) {
        const int a = i * n + j;
        indices += std::to_string(a) + " " + std::to_string(a + n) + " " + std::to_string(a + 1) +
                   " " + std::to_string(a + 1) + " " + std::to_string(a + n) + " " +
                   std::to_string(a + n + 1) + " ";
      }
    const int triangles = 2 * (n - 1) * (n - 1);
    const std::string text =
        "<?xml version=\"1.0\"?>\n<COLLADA xmlns=\"http://www.collada.org/2005/11/"
        "COLLADASchema\" version=\"1.4.1\"><asset><unit name=\"millimeter\" "
        "meter=\"0.001\"/><up_axis>Z_UP</up_axis></asset><library_geometries><geometry "
        "id=\"g\"><mesh><source id=\"p\"><float_array id=\"pa\" count=\"" +
        std::to_string(3 * n * n) + "\">" + positions +
        "</float_array><technique_common><accessor source=\"#pa\" count=\"" +
        std::to_string(n * n) +
        "\" stride=\"3\"><param name=\"X\" type=\"float\"/><param name=\"Y\" "
        "type=\"float\"/><param name=\"Z\" type=\"float\"/></accessor></technique_common>"
        "</source><vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/></vertices>"
        "<triangles count=\"" +
        std::to_string(triangles) +
        "\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>" + indices +
        "</p></triangles></mesh></geometry></library_geometries><library_visual_scenes>"
        "<visual_scene id=\"s\"><node id=\"n\"><instance_geometry url=\"#g\"/></node>"
        "</visual_scene></library_visual_scenes><scene><instance_visual_scene url=\"#s\"/>"
        "</scene></COLLADA>\n";
    return hg::test::writeTemp("bench/visual_100k.dae", text);
  }();
  return file;
}

/// A robot's COLLADA mesh as the model loader reads it: parsed by assimp (cache off), and from
/// the mesh cache (core/model/mesh_cache) once it has been parsed.
void BM_LoadColladaMesh(benchmark::State& state) {
  const auto& file = colladaMesh();
  hg::MeshLoadSettings settings;
  settings.use_cache = state.range(0) == 1;
  if (settings.use_cache) hg::loadMesh(file, settings);  // the first start parses and stores
  for (auto _ : state) benchmark::DoNotOptimize(hg::loadMesh(file, settings).triangles.size());
}
BENCHMARK(BM_LoadColladaMesh)->Arg(0)->Arg(1)->ArgName("cached")->Unit(benchmark::kMillisecond);

void BM_Sample256kFrom1M(benchmark::State& state) {
  const hg::Scan scan = hg::loadScan(millionTriangleMesh());
  hg::SurfaceSamplingSettings settings;
  settings.samples = 256000;
  settings.poisson_disk = state.range(0) != 0;
  for (auto _ : state) benchmark::DoNotOptimize(hg::sampleSurface(scan.mesh, settings).size());
}
BENCHMARK(BM_Sample256kFrom1M)->Arg(0)->Arg(1)->ArgName("poisson")->Unit(benchmark::kMillisecond);

/// One registration from a user-like seed; counters: ground-truth error and per-stage times.
void BM_Register(benchmark::State& state) {
  const auto method = state.range(0) == 0 ? RegistrationMethod::Paper : RegistrationMethod::Ours;
  const auto points = static_cast<std::size_t>(state.range(1));
  static std::map<std::size_t, Scene> cache;
  if (!cache.count(points)) cache.emplace(points, makeScene(false, points, 1000, 0.008, 0.15, 0.3));
  const Scene& scene = cache.at(points);
  const auto& robot = hg::test::kr5();
  hg::RegistrationSettings settings;
  settings.method = method;
  settings.head_world = scene.made.viewpoints.front();
  const Eigen::Isometry3d seed = userSeed(scene.made.T_world_base, 0);
  hg::RegistrationResult result;
  for (auto _ : state)
    result =
        hg::registerRobot(scene.scan, robot.model, robot.kinematics, homePose(), seed, settings);
  const PoseError e = poseError(scene.made.T_world_base, result.T_world_base);
  state.counters["err_mm"] = e.mm;
  state.counters["err_deg"] = e.deg;
  state.counters["accepted"] = result.gate.accepted;
  for (const auto& st : result.time_ms) state.counters[st.stage + "_ms"] = st.ms;
}
BENCHMARK(BM_Register)
    ->ArgsProduct({{0, 1}, {16000, 256000}})
    ->ArgNames({"ours", "points"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--sweep") == 0) return sweep(argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
