// Inverse kinematics: round trips on random reachable poses, the closed-form solver against the
// numeric one, and the least-total-change rule.
#include <gtest/gtest.h>

#include "core/kinematics/ik.hpp"
#include "tests/support/robots.hpp"

namespace hg {
namespace {

OpwSolver kr5Opw() {
  const auto& robot = test::kr5();
  EXPECT_TRUE(robot.model.opw.has_value());
  auto solver = OpwSolver::create(robot.kinematics, *robot.model.opw);
  EXPECT_TRUE(solver.has_value());
  return *solver;
}

TEST(OpwIk, ParametersFromTheModelMatchItsForwardKinematics) {
  const auto& kin = test::kr5().kinematics;
  const OpwSolver opw = kr5Opw();
  KinematicData data(kin);
  std::mt19937 rng(11);
  for (int c = 0; c < 1000; ++c) {
    const Eigen::VectorXd q = test::randomJoints(kin, rng);
    const auto [position, orientation] = poseError(opw.forward(q), tipPose(kin, data, q));
    EXPECT_LT(position, 1e-12);
    EXPECT_LT(orientation, 1e-12);
  }
}

TEST(OpwIk, WrongParametersAreRejected) {
  OpwParameters wrong = *test::kr5().model.opw;
  wrong.c3 = 0.5;
  EXPECT_FALSE(OpwSolver::create(test::kr5().kinematics, wrong).has_value());
  EXPECT_FALSE(OpwSolver::create(test::sevenDof().kinematics, wrong).has_value());
}

TEST(OpwIk, RoundTripsOnRandomReachablePoses) {
  const auto& kin = test::kr5().kinematics;
  const OpwSolver opw = kr5Opw();
  KinematicData data(kin);
  std::mt19937 rng(12);
  std::vector<Eigen::VectorXd> all;
  const int cases = test::caseCount(5000);
  for (int c = 0; c < cases; ++c) {
    const Eigen::VectorXd truth = test::randomJoints(kin, rng);
    const Eigen::Isometry3d target = tipPose(kin, data, truth);
    const Eigen::VectorXd seed = test::randomJoints(kin, rng);
    const IkResult result = opw.solve(target, seed);
    ASSERT_EQ(result.status, IkStatus::Success) << "case " << c;
    EXPECT_TRUE(kin.withinLimits(result.q, 1e-9));
    const auto [position, orientation] = poseError(tipPose(kin, data, result.q), target);
    EXPECT_LT(position, 1e-9);
    EXPECT_LT(orientation, 1e-9);

    // Least total joint change: no other valid solution is nearer the seed.
    opw.solveAll(target, all);
    ASSERT_FALSE(all.empty());
    bool truth_found = false;
    for (const auto& other : all) {
      EXPECT_GE((other - seed).lpNorm<1>(), (result.q - seed).lpNorm<1>() - 1e-9);
      if ((other - truth).norm() < 1e-6) truth_found = true;
    }
    // The configuration that produced the pose is one of the enumerated solutions
    // (away from the wrist singularity, where θ4/θ6 are not unique).
    if (std::abs(std::sin(truth[4])) > 1e-3) {
      EXPECT_TRUE(truth_found) << "case " << c;
    }
  }
}

TEST(OpwIk, SeedAtTheSolutionReturnsItExactly) {
  const auto& kin = test::kr5().kinematics;
  const OpwSolver opw = kr5Opw();
  KinematicData data(kin);
  std::mt19937 rng(13);
  for (int c = 0; c < 500; ++c) {
    const Eigen::VectorXd truth = test::randomJoints(kin, rng, 0.05);
    if (std::abs(std::sin(truth[4])) < 1e-3) continue;
    const IkResult result = opw.solve(tipPose(kin, data, truth), truth);
    EXPECT_LT((result.q - truth).norm(), 1e-8) << "case " << c;
  }
}

TEST(OpwIk, UnreachableTargetIsReported) {
  const OpwSolver opw = kr5Opw();
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(3.0, 0, 0.5);
  const IkResult result = opw.solve(far, Eigen::VectorXd::Zero(6));
  EXPECT_EQ(result.status, IkStatus::NotReached);
  Eigen::Isometry3d nan = far;
  nan.translation().x() = std::nan("");
  EXPECT_EQ(opw.solve(nan, Eigen::VectorXd::Zero(6)).status, IkStatus::InvalidInput);
}

TEST(NumericIk, RoundTripsOnBothRobots) {
  for (const test::TestRobot* robot : {&test::kr5(), &test::sevenDof()}) {
    const auto& kin = robot->kinematics;
    KinematicData data(kin);
    std::mt19937 rng(21);
    const int cases = test::caseCount(1000);
    int reached = 0;
    for (int c = 0; c < cases; ++c) {
      const Eigen::VectorXd truth = test::randomJoints(kin, rng);
      const Eigen::Isometry3d target = tipPose(kin, data, truth);
      // Seeds near the truth, as when dragging the end effector.
      Eigen::VectorXd seed = truth;
      for (int i = 0; i < kin.dof(); ++i) seed[i] += std::normal_distribution<double>(0, 0.2)(rng);
      const IkResult result = solveIkNumeric(kin, data, target, kin.clampToLimits(seed));
      if (result.status != IkStatus::Success) continue;
      ++reached;
      EXPECT_TRUE(kin.withinLimits(result.q, 1e-12));
      const auto [position, orientation] = poseError(tipPose(kin, data, result.q), target);
      EXPECT_LT(position, 1e-8);
      EXPECT_LT(orientation, 1e-8);
    }
    EXPECT_GE(reached, cases * 99 / 100) << robot->model.name;
  }
}

TEST(NumericIk, AgreesWithTheClosedFormSolverOnTheKr5) {
  const auto& kin = test::kr5().kinematics;
  const OpwSolver opw = kr5Opw();
  KinematicData data(kin);
  std::mt19937 rng(22);
  int compared = 0, identical = 0;
  for (int c = 0; c < 500; ++c) {
    const Eigen::VectorXd truth = test::randomJoints(kin, rng, 0.1);
    if (std::abs(std::sin(truth[4])) < 0.05) continue;  // keep away from the wrist singularity
    const Eigen::Isometry3d target = tipPose(kin, data, truth);
    Eigen::VectorXd seed = truth;
    for (int i = 0; i < 6; ++i) seed[i] += std::normal_distribution<double>(0, 0.05)(rng);
    const IkResult numeric = solveIkNumeric(kin, data, target, seed);
    const IkResult closed = opw.solve(target, seed);
    ASSERT_EQ(closed.status, IkStatus::Success);
    if (numeric.status != IkStatus::Success) continue;
    ++compared;
    // Both are exact; near the stretched-elbow singularity two solutions lie close together and
    // the numeric descent may settle on the other one. The closed form is never farther away.
    EXPECT_LT(poseError(tipPose(kin, data, numeric.q), target).first, 1e-8);
    EXPECT_LE((closed.q - seed).lpNorm<1>(), (numeric.q - seed).lpNorm<1>() + 1e-6) << "case " << c;
    if ((numeric.q - closed.q).norm() < 1e-6) ++identical;
  }
  EXPECT_GT(identical, compared * 95 / 100);
  EXPECT_GT(compared, 400);
}

TEST(NumericIk, UnreachableTargetReturnsBestEffort) {
  const auto& kin = test::sevenDof().kinematics;
  KinematicData data(kin);
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(5.0, 0, 0.5);
  NumericIkSettings settings;
  settings.random_restarts = 2;
  const IkResult result = solveIkNumeric(kin, data, far, Eigen::VectorXd::Zero(7), settings);
  EXPECT_EQ(result.status, IkStatus::NotReached);
  EXPECT_TRUE(kin.withinLimits(result.q));
  EXPECT_GT(result.position_error_m, 3.0);
  EXPECT_LT(result.position_error_m, 5.0);
}

TEST(NumericIk, WrongSeedSizeIsInvalidInput) {
  const auto& kin = test::kr5().kinematics;
  KinematicData data(kin);
  EXPECT_EQ(
      solveIkNumeric(kin, data, Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(3)).status,
      IkStatus::InvalidInput);
}

}  // namespace
}  // namespace hg
