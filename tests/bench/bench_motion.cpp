// MotionController::step() on the KR 5 (6 joints), TCP cap on and off, beside the baseline of
// the same run: the forward kinematics + Jacobian that every step also does.
//   Steady:  a new far target every 250 cycles (most cycles follow the stored plan).
//   Stream:  a target that moves a little every cycle, as hand guidance sends it (replans
//            every cycle).
//   Jump:    a new random far target every cycle (replans every cycle, worst case).
// Run: build/<preset>/tests/bench/hg_bench_motion   (target: < 20 µs per step)
#include <benchmark/benchmark.h>

#include <random>

#include "core/motion/motion_controller.hpp"
#include "tests/support/robots.hpp"

namespace {

using hg::test::kr5;

/// A fixed set of random configurations so every benchmark sees the same inputs.
const std::vector<hg::JointVector>& targets() {
  static const std::vector<hg::JointVector> list = [] {
    std::mt19937 rng(77);
    std::vector<hg::JointVector> out;
    for (int i = 0; i < 256; ++i)
      out.push_back(hg::test::randomJoints(kr5().kinematics, rng, 0.05));
    return out;
  }();
  return list;
}

hg::MotionSettings settingsWithCap(bool cap) {
  hg::MotionSettings settings;
  settings.tcp_speed_cap_mps = cap ? 0.25 : 0.0;
  return settings;
}

void BM_Kinematics_Baseline(benchmark::State& state) {
  const auto& kin = kr5().kinematics;
  hg::KinematicData data(kin);
  std::size_t i = 0;
  for (auto _ : state) {
    hg::forwardKinematics(kin, data, targets()[i++ & 255]);
    hg::computeJacobian(kin, data);
    benchmark::DoNotOptimize(data.jacobian.data());
  }
}
BENCHMARK(BM_Kinematics_Baseline);

void BM_Step_Steady(benchmark::State& state) {
  const auto& kin = kr5().kinematics;
  const hg::MotionSettings settings = settingsWithCap(state.range(0) != 0);
  hg::MotionController controller(kin, hg::MotionLimits::fromModel(kin, settings), settings);
  std::size_t cycle = 0;
  for (auto _ : state) {
    if (cycle % 250 == 0) controller.setTarget(targets()[(cycle / 250) & 255]);
    ++cycle;
    benchmark::DoNotOptimize(controller.step());
  }
}
BENCHMARK(BM_Step_Steady)->ArgName("cap")->Arg(0)->Arg(1);

void BM_Step_Stream(benchmark::State& state) {
  const auto& kin = kr5().kinematics;
  const hg::MotionSettings settings = settingsWithCap(state.range(0) != 0);
  hg::MotionController controller(kin, hg::MotionLimits::fromModel(kin, settings), settings);
  // The target glides between random waypoints by 1/500 of the way per cycle.
  std::size_t cycle = 0;
  for (auto _ : state) {
    const std::size_t leg = cycle / 500;
    const double s = static_cast<double>(cycle % 500) / 500.0;
    const hg::JointVector target =
        (1.0 - s) * targets()[leg & 255] + s * targets()[(leg + 1) & 255];
    controller.setTarget(target);
    ++cycle;
    benchmark::DoNotOptimize(controller.step());
  }
}
BENCHMARK(BM_Step_Stream)->ArgName("cap")->Arg(0)->Arg(1);

void BM_Step_Jump(benchmark::State& state) {
  const auto& kin = kr5().kinematics;
  const hg::MotionSettings settings = settingsWithCap(state.range(0) != 0);
  hg::MotionController controller(kin, hg::MotionLimits::fromModel(kin, settings), settings);
  std::size_t cycle = 0;
  for (auto _ : state) {
    controller.setTarget(targets()[cycle++ & 255]);
    benchmark::DoNotOptimize(controller.step());
  }
}
BENCHMARK(BM_Step_Jump)->ArgName("cap")->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
