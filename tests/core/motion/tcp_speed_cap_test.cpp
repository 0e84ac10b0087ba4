// The TCP cap's certificate: the reach bounds and weights against the Jacobian on random
// configurations, the lemma behind the horizon (no axis-to-TCP distance changes faster than
// Σ_j>i ‖J_v,j‖·|q̇_j|), and the budget allocation.
#include <gtest/gtest.h>

#include <random>

#include "core/kinematics/kinematic_model.hpp"
#include "core/motion/tcp_speed_cap.hpp"
#include "tests/support/robots.hpp"

namespace hg {
namespace {

double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

/// ‖J_v,i‖ at q.
Eigen::VectorXd columnNorms(const KinematicModel& model, KinematicData& data,
                            const Eigen::VectorXd& q) {
  forwardKinematics(model, data, q);
  computeJacobian(model, data);
  return data.jacobian.topRows<3>().colwise().norm().transpose();
}

void expectBoundsHold(const test::TestRobot& robot, std::uint32_t seed) {
  const KinematicModel& model = robot.kinematics;
  KinematicData data(model);
  const JointVector reach = tcpReachBounds(model);
  std::mt19937 rng(seed);
  const int cases = test::caseCount(20000);
  for (int c = 0; c < cases; ++c) {
    const Eigen::VectorXd q = test::randomJoints(model, rng);
    const Eigen::VectorXd norms = columnNorms(model, data, q);
    const JointVector weight = tcpSpeedWeights(model, data.jacobian, reach, 0.25, 0.4);
    for (int i = 0; i < model.dof(); ++i) {
      ASSERT_LE(norms[i], reach[i] + 1e-12) << "joint " << i << " case " << c;
      ASSERT_GE(weight[i], norms[i] - 1e-12) << "joint " << i << " case " << c;
    }
    // The lemma: d‖J_v,i‖/dt ≤ Σ_{j>i} ‖J_v,j‖·|q̇_j| (joints up to i move the axis and the TCP
    // rigidly together).
    Eigen::VectorXd qdot(model.dof());
    for (int i = 0; i < model.dof(); ++i) qdot[i] = uniform(rng, -1.0, 1.0);
    const double h = 1e-7;
    const Eigen::VectorXd later = columnNorms(model, data, q + h * qdot);
    for (int i = 0; i < model.dof(); ++i) {
      double after = 0.0;
      for (int j = i + 1; j < model.dof(); ++j) after += norms[j] * std::abs(qdot[j]);
      ASSERT_LE(std::abs(later[i] - norms[i]) / h, after + 1e-5) << "joint " << i << " case " << c;
    }
  }
}

TEST(TcpSpeedCap, BoundsCoverTheJacobianOnTheKr5) { expectBoundsHold(test::kr5(), 21); }

TEST(TcpSpeedCap, BoundsCoverTheJacobianOnTheSevenDofArm) {
  expectBoundsHold(test::sevenDof(), 22);
}

TEST(TcpSpeedCap, Kr5ReachBoundsFollowTheLinkOffsets) {
  // kr5_arc.md: A2 0.18 m forward of A1, upper arm 0.6 m, forearm 0.62 m with a 0.12 m offset,
  // flange 0.115 m beyond the wrist centre, on A6's axis.
  const JointVector reach = tcpReachBounds(test::kr5().kinematics);
  ASSERT_EQ(reach.size(), 6);
  EXPECT_NEAR(reach[0], 0.18 + 0.6 + 0.12 + 0.62 + 0.115, 1e-12);
  EXPECT_NEAR(reach[1], 0.6 + 0.12 + 0.62 + 0.115, 1e-12);
  EXPECT_NEAR(reach[4], 0.115, 1e-12);
  EXPECT_NEAR(reach[5], 0.115, 1e-12);  // the bound; the true distance from A6's axis is 0
}

TEST(TcpSpeedCap, AllocationUsesTheBudgetAndNoMore) {
  std::mt19937 rng(23);
  const int cases = test::caseCount(20000);
  for (int c = 0; c < cases; ++c) {
    const int dof = std::uniform_int_distribution<int>(1, kMaxJoints)(rng);
    JointVector weight(dof), envelope(dof), direction(dof), max_velocity(dof);
    for (int i = 0; i < dof; ++i) {
      weight[i] = uniform(rng, 0.0, 1.0) < 0.1 ? 0.0 : uniform(rng, 0.0, 1.5);
      max_velocity[i] = uniform(rng, 0.5, 4.0);
      envelope[i] = uniform(rng, 0.0, 1.0) < 0.5 ? 0.0 : uniform(rng, 0.0, max_velocity[i]);
      direction[i] = uniform(rng, 0.0, 1.0) < 0.1 ? 0.0 : uniform(rng, 0.0, 3.0);
    }
    const double budget = uniform(rng, 0.05, 2.0);
    const TcpAllocation allocation =
        allocateTcpSpeed(weight, envelope, direction, max_velocity, budget);
    double committed = 0.0, used = 0.0;
    for (int i = 0; i < dof; ++i) {
      committed += weight[i] * envelope[i];
      used += weight[i] * std::max(envelope[i], allocation.velocity_limit[i]);
    }
    const std::string label = "case " + std::to_string(c);
    if (committed > budget) {
      EXPECT_FALSE(allocation.feasible) << label;
      continue;
    }
    ASSERT_TRUE(allocation.feasible) << label;
    EXPECT_LE(used, budget * (1.0 + 1e-12)) << label;
    for (int i = 0; i < dof; ++i) {
      EXPECT_LE(allocation.velocity_limit[i], max_velocity[i]) << label;
      EXPECT_GE(allocation.velocity_limit[i], 0.0) << label;
      if (weight[i] == 0.0) {
        EXPECT_EQ(allocation.velocity_limit[i], max_velocity[i]) << label;
      }
    }
    if (allocation.limited) {
      EXPECT_GT(used, budget * (1.0 - 1e-9)) << label;  // the whole budget is used
      // Synchronised: the limits of the capped joints follow the motion direction.
      double ratio = -1.0;
      for (int i = 0; i < dof; ++i) {
        if (weight[i] == 0.0 || direction[i] == 0.0 ||
            allocation.velocity_limit[i] >= max_velocity[i])
          continue;
        const double r = allocation.velocity_limit[i] / direction[i];
        if (ratio < 0.0) ratio = r;
        EXPECT_NEAR(r, ratio, 1e-12 * ratio) << label;
      }
    } else {
      for (int i = 0; i < dof; ++i) {
        if (weight[i] > 0.0 && direction[i] > 0.0) {
          EXPECT_EQ(allocation.velocity_limit[i], max_velocity[i]) << label;
        }
      }
    }
  }
}

}  // namespace
}  // namespace hg
