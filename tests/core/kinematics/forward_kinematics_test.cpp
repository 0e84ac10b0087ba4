// Forward kinematics and the Jacobian against KDL (an independent implementation, parsing the
// URDF with kdl_parser rather than our loader) and against finite differences.
#include <gtest/gtest.h>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "core/kinematics/fast_sincos.hpp"
#include "core/kinematics/kinematic_model.hpp"
#include "tests/support/kdl_reference.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/test_paths.hpp"

namespace hg {
namespace {

void expectMatchesKdl(const test::TestRobot& robot, const std::filesystem::path& urdf) {
  const KinematicModel& kin = robot.kinematics;
  const std::string base = kin.link_names[kin.base_frame], tip = kin.link_names[kin.tip_frame];
  const KDL::Chain chain = test::kdlChain(urdf, base, tip);
  ASSERT_EQ(static_cast<int>(chain.getNrOfJoints()), kin.dof());
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac(chain);
  KinematicData data(kin);
  std::mt19937 rng(42);
  const int cases = test::caseCount(2000);
  for (int c = 0; c < cases; ++c) {
    const Eigen::VectorXd q = test::randomJoints(kin, rng);
    KDL::JntArray kq(kin.dof());
    kq.data = q;
    forwardKinematics(kin, data, q);
    computeJacobian(kin, data);

    // Every segment frame along the chain, not only the tip.
    for (unsigned s = 0; s < chain.getNrOfSegments(); ++s) {
      KDL::Frame frame;
      ASSERT_GE(fk.JntToCart(kq, frame, static_cast<int>(s) + 1), 0);
      const int f = kin.frameIndex(chain.getSegment(s).getName());
      ASSERT_GE(f, 0) << chain.getSegment(s).getName();
      EXPECT_LT((data.T_base_link[f].matrix() - test::toEigen(frame).matrix()).norm(), 1e-9)
          << "link " << kin.link_names[f] << " at case " << c;
    }
    KDL::Jacobian J(kin.dof());
    ASSERT_GE(jac.JntToJac(kq, J), 0);
    EXPECT_LT((data.jacobian - J.data).norm(), 1e-9) << "case " << c;
  }
}

TEST(ForwardKinematics, Kr5MatchesKdlOnRandomConfigurations) {
  expectMatchesKdl(test::kr5(), test::kr5Urdf());
}

TEST(ForwardKinematics, SevenDofMatchesKdlOnRandomConfigurations) {
  expectMatchesKdl(test::sevenDof(), test::dataDir() / "robots/seven_dof.urdf");
}

TEST(ForwardKinematics, Kr5ZeroPoseMatchesTheReferenceFigures) {
  // kr5_arc.md: A2 at 0.4 m height, 0.18 m forward; upper arm 0.6 m; forearm 0.62 m with a
  // 0.12 m offset; flange 0.115 m beyond the wrist centre.
  const auto& kin = test::kr5().kinematics;
  KinematicData data(kin);
  forwardKinematics(kin, data, Eigen::VectorXd::Zero(6));
  EXPECT_TRUE(data.T_base_link[kin.frameIndex("link_2")].translation().isApprox(
      Eigen::Vector3d(0.18, 0, 0.4), 1e-12));
  const Eigen::Vector3d a2 = data.joint_origins.col(1), a3 = data.joint_origins.col(2);
  EXPECT_NEAR((a3 - a2).norm(), 0.6, 1e-12);
  const Eigen::Vector3d wrist = data.joint_origins.col(4);
  EXPECT_NEAR((wrist - a3).norm(), std::hypot(0.62, 0.12), 1e-12);
  EXPECT_NEAR((data.T_base_link[kin.frameIndex("flange")].translation() - wrist).norm(), 0.115,
              1e-12);
}

TEST(Jacobian, MatchesFiniteDifferencesOfForwardKinematics) {
  for (const test::TestRobot* robot : {&test::kr5(), &test::sevenDof()}) {
    const KinematicModel& kin = robot->kinematics;
    KinematicData data(kin), probe(kin);
    std::mt19937 rng(3);
    for (int c = 0; c < 200; ++c) {
      const Eigen::VectorXd q = test::randomJoints(kin, rng, 1e-3);
      forwardKinematics(kin, data, q);
      computeJacobian(kin, data);
      const double h = 1e-6;
      for (int i = 0; i < kin.dof(); ++i) {
        Eigen::VectorXd qp = q, qm = q;
        qp[i] += h;
        qm[i] -= h;
        const Eigen::Isometry3d Tp = tipPose(kin, probe, qp), Tm = tipPose(kin, probe, qm);
        const Eigen::Vector3d v = (Tp.translation() - Tm.translation()) / (2 * h);
        const Eigen::AngleAxisd dR(Tp.linear() * Tm.linear().transpose());
        const Eigen::Vector3d w = dR.angle() * dR.axis() / (2 * h);
        EXPECT_LT((data.jacobian.col(i).head<3>() - v).norm(), 1e-6);
        EXPECT_LT((data.jacobian.col(i).tail<3>() - w).norm(), 1e-6);
      }
    }
  }
}

TEST(Jacobian, JointAxesAreUnitAndOriginsLieOnThem) {
  const auto& kin = test::kr5().kinematics;
  KinematicData data(kin);
  std::mt19937 rng(5);
  for (int c = 0; c < 100; ++c) {
    forwardKinematics(kin, data, test::randomJoints(kin, rng));
    for (int i = 0; i < kin.dof(); ++i) {
      EXPECT_NEAR(data.joint_axes.col(i).norm(), 1.0, 1e-12);
      // Rotating joint i moves nothing on its own axis: the child frame origin stays fixed.
      EXPECT_TRUE(data.joint_origins.col(i).isApprox(
          data.T_base_link[kin.joint_frames[i]].translation(), 1e-15));
    }
  }
}

TEST(KinematicModel, Kr5HasTheReferenceLimits) {
  const auto& kin = test::kr5().kinematics;
  const double deg = M_PI / 180.0;
  const double lower[] = {-155, -180, -15, -350, -130, -350};
  const double upper[] = {155, 65, 158, 350, 130, 350};
  const double speed[] = {154, 154, 228, 343, 384, 721};
  ASSERT_EQ(kin.dof(), 6);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(kin.joint_names[i], "joint_a" + std::to_string(i + 1));
    EXPECT_NEAR(kin.lower[i], lower[i] * deg, 1e-9);
    EXPECT_NEAR(kin.upper[i], upper[i] * deg, 1e-9);
    EXPECT_NEAR(kin.velocity_limit[i], speed[i] * deg, 1e-6);
  }
  EXPECT_EQ(kin.link_names[kin.tip_frame], "tool0");
  EXPECT_EQ(kin.link_names[kin.base_frame], "base_link");
}

TEST(FastSinCos, MatchesTheStandardLibrary) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> angle(-1000.0, 1000.0);
  double worst = 0;
  for (int c = 0; c < 1000000; ++c) {
    const double x = c < 1000 ? (c - 500) * M_PI / 4 : angle(rng);  // octant edges included
    const auto [s, co] = fastSinCos(x);
    worst = std::max({worst, std::abs(s - std::sin(x)), std::abs(co - std::cos(x))});
  }
  EXPECT_LT(worst, 2e-16 * 1000);  // absolute error grows with |x| through the reduction
  const auto [s, co] = fastSinCos(0.3);
  EXPECT_NEAR(s, std::sin(0.3), 2e-16);
  EXPECT_NEAR(co, std::cos(0.3), 2e-16);
}

}  // namespace
}  // namespace hg
