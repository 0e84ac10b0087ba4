// Clearance query speed: the KR 5 against the 30,000-point demo scan (registered at its true
// pose), FCL (CollisionWorld::query(): every link against the scan plus the self pairs) against
// the brute-force distance of the posed collision meshes to the same points, in the same run;
// and the check on every controller cycle (the scan's distance field, scan_cycle_check.hpp) on
// the same poses, with its distance error against FCL and its build time.
//   hg_bench_collision --benchmark_min_time=0.5
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <random>

#include "core/collision/collision_world.hpp"
#include "core/collision/scan_cycle_check.hpp"
#include "core/registration/robot_surface.hpp"
#include "core/registration/scan_io.hpp"
#include "tests/support/demo_cell.hpp"
#include "tests/support/registration_truth.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/test_paths.hpp"

namespace {

using namespace hg;

/// Wall time of setScan() (FCL's BVH; the distance field is built beside it), s.
double& setScanSeconds() {
  static double seconds = 0.0;
  return seconds;
}

/// Configurations over the table, some near it (the slow-down zone).
std::vector<Eigen::VectorXd> configurations() {
  std::vector<Eigen::VectorXd> out;
  std::mt19937 rng(3);
  for (int i = 0; i < 16; ++i) {
    Eigen::VectorXd q = test::homePose();
    q[0] = -M_PI / 2 + std::uniform_real_distribution<double>(-0.3, 0.3)(rng);
    q[1] = std::uniform_real_distribution<double>(-1.6, -1.05)(rng);
    q[3] = std::uniform_real_distribution<double>(-1.0, 1.0)(rng);
    out.push_back(q);
  }
  return out;
}

/// The world with every scan point off the robot (no outlier removal: the same points as the
/// brute force).
CollisionWorld& world() {
  static const std::unique_ptr<CollisionWorld> w = [] {
    CollisionWorldSettings settings;
    settings.outlier_min_neighbours = 0;
    auto made =
        std::make_unique<CollisionWorld>(test::kr5().model, test::kr5().kinematics, settings);
    const auto start = std::chrono::steady_clock::now();
    made->setScan(test::demoCell().points, test::homePose());
    setScanSeconds() =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return made;
  }();
  return *w;
}

/// The world's check on every cycle, at the default 1 cm (built beside the world, as the
/// collision scene builds it).
ScanCycleCheck& cycleCheck() {
  static const std::shared_ptr<ScanCycleCheck> check =
      buildScanCycleCheck(world(), test::kr5().kinematics);
  return *check;
}

/// The points the world kept, for the brute force.
const std::vector<test::V3>& keptPoints() {
  static const std::vector<test::V3> kept = [] {
    const test::BruteMesh home = test::bruteMesh(posedRobotMesh(
        test::kr5().model, test::kr5().kinematics, test::homePose(), RobotGeometry::Collision));
    std::vector<test::V3> out;
    for (const auto& p : test::demoCell().points)
      if (test::pointsDistance({p.cast<double>()}, home) >
          CollisionWorldSettings{}.own_points_margin_m)
        out.push_back(p.cast<double>());
    return out;
  }();
  return kept;
}

void BM_ClearanceQuery_Fcl(benchmark::State& state) {
  CollisionWorld& w = world();
  const auto qs = configurations();
  std::size_t i = 0;
  double scene = 0;
  for (auto _ : state) {
    const ClearanceReport report = w.query(qs[i++ % qs.size()]);
    scene += report.scene_m;
    benchmark::DoNotOptimize(report);
  }
  state.counters["scan_points"] = static_cast<double>(w.scanPoints());
  state.counters["pairs"] = static_cast<double>(w.linkObjects() + w.selfPairs().size());
  state.counters["mean_scene_m"] = scene / static_cast<double>(state.iterations());
}
BENCHMARK(BM_ClearanceQuery_Fcl)->Unit(benchmark::kMillisecond);

/// The check on every controller cycle on the same poses: each moving link's distance to the
/// scan from the distance field at its sample points, with its gradient. Counters: the field's
/// error against FCL over the link–scan pairs FCL finds within the slow-down distance (FCL −
/// field: ≥ 0 is conservative) and within the field's exact band (where the robot stops), and
/// the build.
void BM_ClearanceQuery_DistanceField(benchmark::State& state) {
  CollisionWorld& w = world();
  ScanCycleCheck& check = cycleCheck();
  const auto qs = configurations();
  CycleClearance cycle;
  std::vector<double> below, band;  // FCL − field per pair: all, and those within the exact band
  const double exact_band = check.field().settings().exact_band_m;
  for (const Eigen::VectorXd& q : qs) {
    check.measure(q, cycle);
    for (int k = 0; k < cycle.count; ++k) {
      const double fcl = w.distance(q, cycle.pairs[k].object_a, w.scanObject());
      if (fcl <= CollisionWorldSettings{}.clearance.slow_down_m)
        below.push_back(fcl - cycle.pairs[k].distance_m);
      if (fcl <= exact_band) band.push_back(fcl - cycle.pairs[k].distance_m);
    }
  }
  std::sort(below.begin(), below.end());
  std::sort(band.begin(), band.end());
  std::size_t i = 0, lookups = 0;
  for (auto _ : state) {
    const JointVector q = qs[i++ % qs.size()];
    check.measure(q, cycle);
    lookups += check.lookups();
    benchmark::DoNotOptimize(cycle);
  }
  const ScanDistanceField& field = check.field();
  state.counters["pairs_compared"] = static_cast<double>(below.size());
  if (!below.empty()) {
    state.counters["err_max_mm"] = 1e3 * std::max(std::abs(below.front()), below.back());
    state.counters["err_p95_mm"] = 1e3 * below[below.size() * 95 / 100];
    state.counters["min_fcl_minus_field_mm"] = 1e3 * below.front();
  }
  state.counters["band_pairs"] = static_cast<double>(band.size());
  if (!band.empty()) {
    state.counters["band_err_max_mm"] = 1e3 * std::max(std::abs(band.front()), band.back());
    state.counters["band_err_p95_mm"] = 1e3 * band[band.size() * 95 / 100];
  }
  state.counters["resolution_mm"] = 1e3 * field.settings().resolution_m;
  state.counters["reach_sphere_m"] = field.settings().region_radius_m - field.settings().range_m;
  state.counters["cells_M"] = 1e-6 * field.cells().cast<double>().prod();
  state.counters["exact_cells_M"] = 1e-6 * static_cast<double>(field.exactCells());
  state.counters["field_build_s"] = field.buildSeconds();
  state.counters["field_edt_s"] = field.edtSeconds();
  state.counters["setScan_s"] = setScanSeconds();
  state.counters["samples"] = static_cast<double>(check.samples());
  state.counters["lookups"] =
      static_cast<double>(lookups) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_ClearanceQuery_DistanceField)->Unit(benchmark::kMillisecond);

/// The field's build, once each: its grid cropped to the links' reach (as the check builds it,
/// arg 1) against the grid over every point within reach + range (arg 0), same points and
/// region, in the same run.
void BM_DistanceFieldBuild(benchmark::State& state) {
  ScanDistanceFieldSettings settings = cycleCheck().field().settings();
  if (state.range(0) == 0) settings.grid_radius_m = std::numeric_limits<double>::infinity();
  std::unique_ptr<ScanDistanceField> field;
  for (auto _ : state)
    field = std::make_unique<ScanDistanceField>(world().scanPointsBase(), settings);
  state.counters["cropped"] = static_cast<double>(state.range(0));
  state.counters["cells_M"] = 1e-6 * field->cells().cast<double>().prod();
  state.counters["exact_cells_M"] = 1e-6 * static_cast<double>(field->exactCells());
  state.counters["build_s"] = field->buildSeconds();
  state.counters["edt_s"] = field->edtSeconds();
}
BENCHMARK(BM_DistanceFieldBuild)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kSecond);

/// Baseline: scene distance only (no self pairs), every point against every posed triangle of
/// the moving links (pruned by bounding spheres and the mesh box).
void BM_ClearanceQuery_BruteForce(benchmark::State& state) {
  const auto qs = configurations();
  const auto& kept = keptPoints();
  std::size_t i = 0;
  double scene = 0;
  for (auto _ : state) {
    scene += test::pointsDistance(kept, test::posedMovingLinks(qs[i++ % qs.size()]));
  }
  state.counters["scan_points"] = static_cast<double>(kept.size());
  state.counters["mean_scene_m"] = scene / static_cast<double>(state.iterations());
}
BENCHMARK(BM_ClearanceQuery_BruteForce)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
