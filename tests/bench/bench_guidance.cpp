// Guidance benchmarks: link push/pull per frame (KR 5 and the 7-joint arm, FK included),
// end-effector drag per step, and the hit test of every active zone.
// Run: build/<preset>/tests/bench/hg_bench_guidance
#include <benchmark/benchmark.h>

#include <random>

#include "core/guidance/active_zones.hpp"
#include "core/guidance/end_effector_drag.hpp"
#include "core/guidance/link_push_pull.hpp"
#include "tests/support/robots.hpp"

namespace {

struct Frames {
  std::vector<hg::JointVector> q;
  std::vector<Eigen::Vector3d> h0, h1;
  std::vector<int> link;
};

Frames makeFrames(const hg::KinematicModel& kin) {
  Frames f;
  hg::KinematicData data(kin);
  std::mt19937 rng(4);
  std::normal_distribution<double> step(0.0, 0.01);
  for (int i = 0; i < 256; ++i) {
    f.q.push_back(hg::test::randomJoints(kin, rng, 0.2));
    hg::forwardKinematics(kin, data, f.q.back());
    const int link = kin.joint_frames[kin.dof() - 1];  // the tip-most link: the longest walk
    f.link.push_back(link);
    f.h0.push_back(data.T_base_link[link] * Eigen::Vector3d(0.05, 0.03, 0.02));
    f.h1.push_back(f.h0.back() + Eigen::Vector3d(step(rng), step(rng), step(rng)));
  }
  return f;
}

void pushPull(benchmark::State& state, const hg::test::TestRobot& robot) {
  const auto& kin = robot.kinematics;
  hg::KinematicData data(kin);
  const Frames f = makeFrames(kin);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 255;
    hg::JointVector q = f.q[k];
    hg::forwardKinematics(kin, data, q);  // the engine's per-frame FK of the incoming joints
    benchmark::DoNotOptimize(hg::applyLinkPushPull(kin, data, f.link[k], f.h0[k], f.h1[k], q));
  }
}

void BM_PushPull_Kr5(benchmark::State& state) { pushPull(state, hg::test::kr5()); }
BENCHMARK(BM_PushPull_Kr5);
void BM_PushPull_SevenDof(benchmark::State& state) { pushPull(state, hg::test::sevenDof()); }
BENCHMARK(BM_PushPull_SevenDof);

void drag(benchmark::State& state, bool closed_form) {
  const auto& robot = hg::test::kr5();
  const auto& kin = robot.kinematics;
  const hg::EndEffectorDrag dragger(
      kin, closed_form ? hg::OpwSolver::create(kin, *robot.model.opw) : std::nullopt);
  hg::KinematicData data(kin);
  std::mt19937 rng(6);
  std::vector<hg::JointVector> starts;
  std::vector<Eigen::Isometry3d> targets;
  for (int i = 0; i < 256; ++i) {
    const Eigen::VectorXd q = hg::test::randomJoints(kin, rng, 0.3);
    starts.push_back(q);
    Eigen::Isometry3d T = hg::tipPose(kin, data, q);
    T.translation() += Eigen::Vector3d(0.004, -0.003, 0.002);  // one frame of dragging
    targets.push_back(T);
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 255;
    hg::JointVector q = starts[k];
    benchmark::DoNotOptimize(dragger.step(data, targets[k], q));
  }
}

void BM_EndEffectorDrag_ClosedForm(benchmark::State& state) { drag(state, true); }
BENCHMARK(BM_EndEffectorDrag_ClosedForm);
void BM_EndEffectorDrag_Numeric(benchmark::State& state) { drag(state, false); }
BENCHMARK(BM_EndEffectorDrag_Numeric);

void BM_HitTest_AllZones_Kr5(benchmark::State& state) {
  const auto& robot = hg::test::kr5();
  const hg::ActiveZones zones(robot.model, robot.kinematics, 1.2);
  hg::KinematicData data(robot.kinematics);
  std::mt19937 rng(8);
  hg::forwardKinematics(robot.kinematics, data, hg::test::randomJoints(robot.kinematics, rng));
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> hands;
  for (int i = 0; i < 256; ++i) hands.emplace_back(u(rng), u(rng), 0.5 + u(rng));
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(zones.hitTest(data, hands[i++ & 255]));
  std::size_t planes = 0;
  for (const auto& z : zones.zones()) planes += z.planes.size();
  state.counters["planes"] = static_cast<double>(planes);
}
BENCHMARK(BM_HitTest_AllZones_Kr5);

}  // namespace

BENCHMARK_MAIN();
