// MotionController on the KR 5: the TCP speed cap measured by finite differences of FK and by
// the Jacobian, target rejection, status, defaults and the no-allocation contract.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>

#include "core/common/error.hpp"
#include "core/motion/motion_controller.hpp"
#include "tests/core/motion/motion_checks.hpp"
#include "tests/support/heap_counter.hpp"
#include "tests/support/robots.hpp"

namespace hg {
namespace {

JointVector toJoints(const Eigen::VectorXd& q) { return q; }

/// Tip-origin position by forward kinematics (an independent KinematicData).
Eigen::Vector3d tcp(const KinematicModel& model, KinematicData& data, const JointVector& q) {
  return tipPose(model, data, Eigen::VectorXd(q)).translation();
}

struct TcpRun {
  double max_fk_mps = 0.0;          ///< max |Δp|/cycle over consecutive setpoints
  double max_jacobian_mps = 0.0;    ///< max |J_v q̇| at the setpoints
  double max_reported_error = 0.0;  ///< max |tcpSpeed() − |J_v q̇||
  long steps = 0, reached = 0;
};

/// Random targets across the workspace with random holds, occasional stops and speed changes.
TcpRun runTcp(const test::TestRobot& robot, double cap_mps, double cycle_s, int sequences,
              int targets, std::uint32_t seed) {
  const KinematicModel& model = robot.kinematics;
  MotionSettings settings;
  settings.cycle_s = cycle_s;
  settings.tcp_speed_cap_mps = cap_mps;
  const MotionLimits limits = MotionLimits::fromModel(model, settings);
  MotionController controller(model, limits, settings);
  KinematicData data(model);
  test::LimitChecker checker(limits, cycle_s);
  std::mt19937 rng(seed);
  TcpRun run;
  for (int s = 0; s < sequences; ++s) {
    controller.reset(toJoints(test::randomJoints(model, rng)));
    controller.setVelocityScale(1.0);
    checker.restart();
    Eigen::Vector3d previous = tcp(model, data, controller.position());
    auto step = [&]() {
      const MotionStatus status = controller.step();
      ++run.steps;
      EXPECT_TRUE(
          checker.check(controller.position(), controller.velocity(), controller.acceleration()))
          << checker.failure();
      const Eigen::Vector3d p = tcp(model, data, controller.position());
      run.max_fk_mps = std::max(run.max_fk_mps, (p - previous).norm() / cycle_s);
      previous = p;
      computeJacobian(model, data);
      const double speed =
          (data.jacobian.topRows<3>() * Eigen::VectorXd(controller.velocity())).norm();
      run.max_jacobian_mps = std::max(run.max_jacobian_mps, speed);
      run.max_reported_error =
          std::max(run.max_reported_error, std::abs(controller.tcpSpeed() - speed));
      return status;
    };
    for (int t = 0; t < targets && !checker.failed(); ++t) {
      const double event = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
      if (event < 0.05) controller.setVelocityScale(0.2 + 0.8 * event / 0.05);
      if (event > 0.97) {
        controller.requestStop();
        for (int k = 0; k < 400 && step() != MotionStatus::Stopped; ++k) {
        }
      }
      EXPECT_TRUE(controller.setTarget(toJoints(test::randomJoints(model, rng, 0.01))));
      if (std::uniform_real_distribution<double>(0.0, 1.0)(rng) < 0.25) {
        for (int k = 0; k < 20000 && step() != MotionStatus::Reached; ++k) {
        }
        ++run.reached;
      } else {
        for (int k = std::uniform_int_distribution<int>(1, 60)(rng); k > 0; --k) step();
      }
    }
  }
  return run;
}

TEST(MotionController, TcpSpeedNeverExceedsTheCapOnTheKr5) {
  const double cap = 0.25;
  const int sequences = test::caseCount(40);
  for (double cycle_s : {0.004, 0.012}) {
    const TcpRun run = runTcp(test::kr5(), cap, cycle_s, sequences, 30, 11);
    std::printf(
        "[ stats    ] KR 5, cycle %.3f s, cap %.2f m/s: %ld cycles, %ld moves reached; "
        "max TCP speed %.4f m/s (FK), %.4f m/s (Jacobian)\n",
        cycle_s, cap, run.steps, run.reached, run.max_fk_mps, run.max_jacobian_mps);
    // Guaranteed: ≤ cap·(1 − 1e-4) in exact arithmetic; rounding is ~1e-12.
    EXPECT_LE(run.max_fk_mps, cap * (1.0 + 1e-6));
    EXPECT_LE(run.max_jacobian_mps, cap * (1.0 + 1e-6));
    EXPECT_GT(run.max_jacobian_mps, 0.5 * cap);  // the cap is used, not just respected
    EXPECT_LT(run.max_reported_error, 1e-9);
  }
}

TEST(MotionController, TcpSpeedStaysUnderTheCapOnTheSevenDofArm) {
  const double cap = 0.1;
  const TcpRun run = runTcp(test::sevenDof(), cap, 0.004, test::caseCount(20), 30, 12);
  EXPECT_LE(run.max_fk_mps, cap * (1.0 + 1e-6));
  EXPECT_LE(run.max_jacobian_mps, cap * (1.0 + 1e-6));
}

TEST(MotionController, WithoutTheCapTheSameMotionsAreFaster) {
  const TcpRun run = runTcp(test::kr5(), 0.0, 0.004, test::caseCount(40) / 4 + 1, 30, 11);
  std::printf("[ stats    ] KR 5 without cap: max TCP speed %.3f m/s\n", run.max_fk_mps);
  EXPECT_GT(run.max_fk_mps, 4.0 * 0.25);
}

TEST(MotionController, LoweringTheCapWhileMovingBrakesUnderTheNewCap) {
  const KinematicModel& model = test::kr5().kinematics;
  MotionSettings settings;
  settings.tcp_speed_cap_mps = 0.0;
  const MotionLimits limits = MotionLimits::fromModel(model, settings);
  MotionController controller(model, limits, settings);
  test::LimitChecker checker(limits, settings.cycle_s);
  std::mt19937 rng(13);
  for (int c = 0; c < test::caseCount(40); ++c) {
    controller.setTcpSpeedCap(0.0);
    controller.reset(toJoints(test::randomJoints(model, rng, 0.01)));
    checker.restart();
    ASSERT_TRUE(controller.setTarget(toJoints(test::randomJoints(model, rng, 0.01))));
    for (int k = 0; k < 60; ++k) controller.step();
    controller.setTcpSpeedCap(0.25);
    // A full stop from the joint limits takes at most max(3a/j + v/a) = 0.4 s.
    for (int k = 0; k < 1500 && controller.step() != MotionStatus::Reached; ++k) {
      ASSERT_TRUE(
          checker.check(controller.position(), controller.velocity(), controller.acceleration()))
          << checker.failure();
      if (k * settings.cycle_s > 0.45) {
        ASSERT_LE(controller.tcpSpeed(), 0.25) << "case " << c;
      }
    }
  }
}

TEST(MotionController, RejectsInvalidTargetsKeepingThePreviousOne) {
  const KinematicModel& model = test::kr5().kinematics;
  const MotionSettings settings;
  MotionController controller(model, MotionLimits::fromModel(model, settings), settings);
  JointVector good = JointVector::Zero(6);
  good[1] = -1.0;
  ASSERT_TRUE(controller.setTarget(good));
  JointVector nan = good;
  nan[3] = std::numeric_limits<double>::quiet_NaN();
  JointVector outside = good;
  outside[2] = model.upper[2] + 1e-6;
  JointVector infinite = good;
  infinite[0] = -std::numeric_limits<double>::infinity();
  const JointVector short_target = JointVector::Zero(5);
  const JointVector long_target = JointVector::Zero(7);
  EXPECT_FALSE(controller.setTarget(nan));
  EXPECT_FALSE(controller.setTarget(outside));
  EXPECT_FALSE(controller.setTarget(infinite));
  EXPECT_FALSE(controller.setTarget(short_target));
  EXPECT_FALSE(controller.setTarget(long_target));
  EXPECT_EQ(controller.rejectedTargets(), 5u);
  EXPECT_EQ(controller.target(), good);
  // On a limit is valid.
  JointVector on_limit = good;
  on_limit[4] = model.lower[4];
  EXPECT_TRUE(controller.setTarget(on_limit));
  EXPECT_EQ(controller.rejectedTargets(), 5u);
  EXPECT_EQ(controller.target(), on_limit);
}

TEST(MotionController, StatusFollowsMoveStopAndResume) {
  const KinematicModel& model = test::kr5().kinematics;
  const MotionSettings settings;
  MotionController controller(model, MotionLimits::fromModel(model, settings), settings);
  EXPECT_EQ(controller.step(), MotionStatus::Reached);
  JointVector target = JointVector::Zero(6);
  target[0] = 1.0;
  target[2] = 0.5;
  ASSERT_TRUE(controller.setTarget(target));
  EXPECT_EQ(controller.step(), MotionStatus::Moving);
  for (int k = 0; k < 100; ++k) ASSERT_EQ(controller.step(), MotionStatus::Moving);
  controller.requestStop();
  MotionStatus status = controller.step();
  EXPECT_EQ(status, MotionStatus::Stopping);
  int cycles = 0;
  while ((status = controller.step()) == MotionStatus::Stopping) ASSERT_LT(++cycles, 1000);
  EXPECT_EQ(status, MotionStatus::Stopped);
  EXPECT_TRUE(controller.velocity().isZero(0.0));
  const JointVector stopped_at = controller.position();
  for (int k = 0; k < 50; ++k) ASSERT_EQ(controller.step(), MotionStatus::Stopped);
  EXPECT_EQ(controller.position(), stopped_at);
  // The same target again resumes.
  ASSERT_TRUE(controller.setTarget(target));
  EXPECT_EQ(controller.step(), MotionStatus::Moving);
  cycles = 0;
  while (controller.step() != MotionStatus::Reached) ASSERT_LT(++cycles, 20000);
  EXPECT_EQ(controller.position(), target);
  EXPECT_TRUE(controller.velocity().isZero(0.0));
}

TEST(MotionController, DefaultLimitsAreAFractionOfTheUrdf) {
  const KinematicModel& model = test::kr5().kinematics;
  MotionSettings settings;
  const MotionLimits limits = MotionLimits::fromModel(model, settings);
  ASSERT_EQ(limits.dof(), 6);
  for (int i = 0; i < 6; ++i) {
    EXPECT_DOUBLE_EQ(limits.max_velocity[i], 0.5 * model.velocity_limit[i]);
    EXPECT_DOUBLE_EQ(limits.max_acceleration[i], 4.0 * limits.max_velocity[i]);
    EXPECT_DOUBLE_EQ(limits.max_jerk[i], 20.0 * limits.max_acceleration[i]);
    EXPECT_EQ(limits.lower[i], model.lower[i]);
    EXPECT_EQ(limits.upper[i], model.upper[i]);
  }
  settings.cycle_s = 0.0;
  try {
    MotionLimits::fromModel(model, settings);
    FAIL() << "accepted a zero cycle";
  } catch (const LoadError& error) {
    EXPECT_STREQ(error.what(), "<input>: motion settings: cycle_s = 0 must be positive");
  }
}

TEST(MotionController, StepDoesNotAllocate) {
  if (!test::heapCounting()) GTEST_SKIP() << "sanitizer build: allocations are not counted";
  const KinematicModel& model = test::kr5().kinematics;
  {
    const long probe = test::heapAllocations();
    const Eigen::VectorXd heap = Eigen::VectorXd::Zero(100);
    ASSERT_GT(test::heapAllocations(), probe) << "the allocation counter is not hooked up";
  }
  for (double cap : {0.25, 0.0}) {
    MotionSettings settings;
    settings.tcp_speed_cap_mps = cap;
    MotionController controller(model, MotionLimits::fromModel(model, settings), settings);
    std::mt19937 rng(5);
    std::vector<JointVector> targets;
    for (int k = 0; k < 64; ++k) targets.push_back(toJoints(test::randomJoints(model, rng)));
    JointVector bad = targets[0];
    bad[0] = std::numeric_limits<double>::quiet_NaN();
    const long before = test::heapAllocations();
    for (int k = 0; k < 20000; ++k) {
      if (k % 97 == 0) controller.setTarget(targets[(k / 97) % targets.size()]);
      if (k % 31 == 0) controller.setTarget(bad);
      if (k % 1000 == 500) controller.setVelocityScale(0.3);
      if (k % 1000 == 900) controller.setVelocityScale(1.0);
      if (k % 2000 == 1500) controller.requestStop();
      if (k % 5000 == 4999) controller.setTcpSpeedCap(cap > 0.0 ? 0.1 : 0.0);
      controller.step();
      (void)controller.tcpSpeed();
    }
    EXPECT_EQ(test::heapAllocations() - before, 0) << "cap " << cap;
  }
}

}  // namespace
}  // namespace hg
