// Clearance query speed: the KR 5 against the 30,000-point demo scan (registered at its true
// pose), FCL (CollisionWorld::query(): every link against the scan plus the self pairs) against
// the brute-force distance of the posed collision meshes to the same points, in the same run.
//   hg_bench_collision --benchmark_min_time=0.5
#include <benchmark/benchmark.h>

#include <random>

#include "core/collision/collision_world.hpp"
#include "core/registration/robot_surface.hpp"
#include "core/registration/scan_io.hpp"
#include "tests/support/demo_cell.hpp"
#include "tests/support/registration_truth.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/test_paths.hpp"

namespace {

using namespace hg;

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
    made->setScan(test::demoCell().points, test::homePose());
    return made;
  }();
  return *w;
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
