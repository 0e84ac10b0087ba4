// Kinematics benchmarks, each beside its KDL baseline in the same run:
//   FK (every link frame) vs KDL ChainFkSolverPos_recursive (tip only),
//   Jacobian vs KDL ChainJntToJacSolver, IK (closed form, numeric) vs KDL ChainIkSolverPos_LMA.
// Run: build/<preset>/tests/bench/hg_bench_kinematics
#include <benchmark/benchmark.h>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "core/kinematics/ik.hpp"
#include "tests/support/kdl_reference.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/test_paths.hpp"

namespace {

using hg::test::kr5;

/// A fixed set of random configurations so every benchmark sees the same inputs.
const std::vector<Eigen::VectorXd>& configurations() {
  static const std::vector<Eigen::VectorXd> list = [] {
    std::mt19937 rng(99);
    std::vector<Eigen::VectorXd> out;
    for (int i = 0; i < 256; ++i) out.push_back(hg::test::randomJoints(kr5().kinematics, rng, 0.1));
    return out;
  }();
  return list;
}

const KDL::Chain& kdlKr5() {
  static const KDL::Chain chain = hg::test::kdlChain(hg::test::kr5Urdf(), "base_link", "tool0");
  return chain;
}

std::vector<KDL::JntArray> kdlConfigurations() {
  std::vector<KDL::JntArray> out;
  for (const auto& q : configurations()) {
    KDL::JntArray k(6);
    k.data = q;
    out.push_back(k);
  }
  return out;
}

void BM_Fk_HandGuide(benchmark::State& state) {
  const auto& kin = kr5().kinematics;
  hg::KinematicData data(kin);
  std::size_t i = 0;
  for (auto _ : state) {
    hg::forwardKinematics(kin, data, configurations()[i++ & 255]);
    benchmark::DoNotOptimize(data.T_base_link[kin.tip_frame]);
  }
}
BENCHMARK(BM_Fk_HandGuide);

void BM_Fk_Kdl(benchmark::State& state) {
  KDL::ChainFkSolverPos_recursive solver(kdlKr5());
  const auto qs = kdlConfigurations();
  KDL::Frame frame;
  std::size_t i = 0;
  for (auto _ : state) {
    solver.JntToCart(qs[i++ & 255], frame);
    benchmark::DoNotOptimize(frame);
  }
}
BENCHMARK(BM_Fk_Kdl);

void BM_Jacobian_HandGuide(benchmark::State& state) {
  const auto& kin = kr5().kinematics;
  hg::KinematicData data(kin);
  std::size_t i = 0;
  for (auto _ : state) {
    hg::forwardKinematics(kin, data, configurations()[i++ & 255]);
    hg::computeJacobian(kin, data);
    benchmark::DoNotOptimize(data.jacobian);
  }
}
BENCHMARK(BM_Jacobian_HandGuide);

void BM_Jacobian_Kdl(benchmark::State& state) {
  KDL::ChainJntToJacSolver solver(kdlKr5());
  const auto qs = kdlConfigurations();
  KDL::Jacobian J(6);
  std::size_t i = 0;
  for (auto _ : state) {
    solver.JntToJac(qs[i++ & 255], J);
    benchmark::DoNotOptimize(J.data);
  }
}
BENCHMARK(BM_Jacobian_Kdl);

/// Targets are the FK of the configurations; seeds are the next configuration's neighbours.
std::vector<Eigen::Isometry3d> targets() {
  const auto& kin = kr5().kinematics;
  hg::KinematicData data(kin);
  std::vector<Eigen::Isometry3d> out;
  for (const auto& q : configurations()) out.push_back(hg::tipPose(kin, data, q));
  return out;
}

Eigen::VectorXd nearbySeed(std::size_t i) {
  return configurations()[i] + Eigen::VectorXd::Constant(6, 0.05);
}

void BM_Ik_ClosedForm(benchmark::State& state) {
  const auto& robot = kr5();
  const auto solver = hg::OpwSolver::create(robot.kinematics, *robot.model.opw);
  const auto goals = targets();
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 255;
    benchmark::DoNotOptimize(solver->solve(goals[k], nearbySeed(k)));
  }
}
BENCHMARK(BM_Ik_ClosedForm);

void BM_Ik_NumericLm(benchmark::State& state) {
  const auto& kin = kr5().kinematics;
  hg::KinematicData data(kin);
  const auto goals = targets();
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 255;
    benchmark::DoNotOptimize(hg::solveIkNumeric(kin, data, goals[k], nearbySeed(k)));
  }
}
BENCHMARK(BM_Ik_NumericLm);

void BM_Ik_KdlLma(benchmark::State& state) {
  KDL::ChainIkSolverPos_LMA solver(kdlKr5(), 1e-9, 500, 1e-15);
  const auto goals = targets();
  std::vector<KDL::Frame> frames;
  for (const auto& T : goals) {
    KDL::Frame f;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) f.M(r, c) = T.matrix()(r, c);
      f.p[r] = T.matrix()(r, 3);
    }
    frames.push_back(f);
  }
  KDL::JntArray seed(6), out(6);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 255;
    seed.data = nearbySeed(k);
    benchmark::DoNotOptimize(solver.CartToJnt(seed, frames[k], out));
  }
}
BENCHMARK(BM_Ik_KdlLma);

}  // namespace

BENCHMARK_MAIN();
