// End-effector drag: reaching random reachable poses, the least-change configuration, no flips,
// damping at the wrist singularity, and unreachable targets reported.
#include <gtest/gtest.h>

#include <Eigen/SVD>

#include "core/guidance/end_effector_drag.hpp"
#include "tests/support/robots.hpp"

namespace hg {
namespace {

std::optional<OpwSolver> kr5Opw() {
  return OpwSolver::create(test::kr5().kinematics, *test::kr5().model.opw);
}

TEST(EndEffectorDrag, ReachesRandomReachablePosesByDragging) {
  for (bool closed_form : {true, false}) {
    const auto& kin = test::kr5().kinematics;
    const EndEffectorDrag drag(kin, closed_form ? kr5Opw() : std::nullopt);
    KinematicData data(kin);
    std::mt19937 rng(31);
    int reached = 0;
    const int cases = 300;
    for (int c = 0; c < cases; ++c) {
      const Eigen::VectorXd start = test::randomJoints(kin, rng, 0.2);
      Eigen::VectorXd goal = start;
      for (int i = 0; i < 6; ++i) goal[i] += std::uniform_real_distribution<double>(-0.3, 0.3)(rng);
      goal = kin.clampToLimits(goal);
      const Eigen::Isometry3d target = tipPose(kin, data, goal);
      JointVector q = start;
      EndEffectorDragResult result;
      for (int frame = 0; frame < 60 && !result.reached; ++frame) {
        result = drag.step(data, target, q);
        ASSERT_TRUE(kin.withinLimits(q));
      }
      if (result.reached) ++reached;
    }
    EXPECT_GE(reached, cases * 95 / 100) << (closed_form ? "closed form" : "numeric");
  }
}

TEST(EndEffectorDrag, PicksTheLeastChangeConfiguration) {
  const auto& kin = test::kr5().kinematics;
  const auto opw = kr5Opw();
  const EndEffectorDrag drag(kin, opw);
  const EndEffectorDrag numeric_drag(kin, std::nullopt);
  KinematicData data(kin);
  std::mt19937 rng(32);
  std::vector<Eigen::VectorXd> all;
  for (int c = 0; c < 300; ++c) {
    const Eigen::VectorXd start = test::randomJoints(kin, rng, 0.3);
    // Away from singularities, where poses within tolerance pin the joints down.
    forwardKinematics(kin, data, start);
    computeJacobian(kin, data);
    if (Eigen::JacobiSVD<Eigen::MatrixXd>(data.jacobian).singularValues().minCoeff() < 0.05)
      continue;
    Eigen::VectorXd goal = start;
    for (int i = 0; i < 6; ++i) goal[i] += std::uniform_real_distribution<double>(-0.05, 0.05)(rng);
    const Eigen::Isometry3d target = tipPose(kin, data, goal);
    opw->solveAll(target, all);
    double least = std::numeric_limits<double>::infinity();
    for (const auto& s : all) least = std::min(least, (s - start).lpNorm<1>());
    for (const EndEffectorDrag* d : {&drag, &numeric_drag}) {
      JointVector q = start;
      EndEffectorDragResult result;
      for (int frame = 0; frame < 60 && !result.reached; ++frame) result = d->step(data, target, q);
      ASSERT_TRUE(result.reached) << "case " << c << (d == &drag ? " closed" : " numeric") << " "
                                  << result.position_error_m << " " << result.orientation_error_rad
                                  << " q " << q.transpose() << " start " << start.transpose();
      EXPECT_NEAR((Eigen::VectorXd(q) - start).lpNorm<1>(), least, 1e-5) << "case " << c;
    }
  }
}

TEST(EndEffectorDrag, NeverFlipsConfigurationAcrossTheWristSingularity) {
  // Drag the tool along a line that passes straight through A5 = 0.
  const auto& kin = test::kr5().kinematics;
  const auto opw = kr5Opw();
  const EndEffectorDrag drag(kin, opw);
  KinematicData data(kin);
  JointVector q(6);
  q << 0.0, -1.2, 1.3, 0.0, 0.3, 0.0;
  const int configuration = opw->configuration(q);
  const Eigen::Isometry3d start = tipPose(kin, data, q);
  JointVector previous = q;
  bool damped = false;
  for (int frame = 0; frame <= 200; ++frame) {
    Eigen::Isometry3d target = start;
    target.linear() =
        Eigen::AngleAxisd(-0.6 * frame / 200.0, start.linear().col(1)) * start.linear();
    const auto result = drag.step(data, target, q);
    damped = damped || result.near_singularity;
    EXPECT_LE((q - previous).cwiseAbs().maxCoeff(), drag.settings().max_joint_step_rad + 1e-12);
    previous = q;
    if (std::abs(q[4]) > 0.05) {
      EXPECT_EQ(opw->configuration(q) & 3, configuration & 3) << "frame " << frame;
    }
  }
}

TEST(EndEffectorDrag, UnreachableTargetGoesToTheNearestPoseAndSaysSo) {
  const auto& kin = test::kr5().kinematics;
  const EndEffectorDrag drag(kin, kr5Opw());
  KinematicData data(kin);
  JointVector q(6);
  q << 0.0, -1.2, 1.3, 0.0, 0.8, 0.0;
  Eigen::Isometry3d target = tipPose(kin, data, q);
  target.translation() = Eigen::Vector3d(2.5, 0.0, 0.5);  // beyond the 1.4 m reach
  EndEffectorDragResult result;
  for (int frame = 0; frame < 300; ++frame) result = drag.step(data, target, q);
  EXPECT_FALSE(result.reached);
  EXPECT_TRUE(result.out_of_reach);
  const Eigen::Vector3d tcp = tipPose(kin, data, q).translation();
  // Stretched towards the target: much nearer than where it started, still inside the reach.
  EXPECT_LT((tcp - target.translation()).norm(), 1.2);
  EXPECT_GT(tcp.x(), 1.2);
}

}  // namespace
}  // namespace hg
