#pragma once
/// Robots the tests share: the bundled KR 5 arc and the 7-joint test arm, loaded once.

#include <random>
#include <string>

#include "core/kinematics/kinematic_model.hpp"
#include "core/model/robot_model.hpp"

namespace hg::test {

struct TestRobot {
  RobotModel model;
  Chain chain;
  KinematicModel kinematics;
};

/// The bundled KR 5 arc (meshes loaded).
const TestRobot& kr5();
/// The KR 5's home pose, read from its SRDF (resources/robots/kr5_arc/urdf/kr5_arc.srdf) as every
/// driver reads it (core/kinematics/home_pose.hpp); fails the test when the SRDF has none.
const Eigen::VectorXd& kr5Home();
/// kr5Home() as a --joints value of handguide-cli (every digit a double needs).
const std::string& kr5HomeArgument();
/// tests/data/robots/seven_dof.urdf.
const TestRobot& sevenDof();
/// A uniformly random configuration within the limits (continuous joints in [−π, π]).
Eigen::VectorXd randomJoints(const KinematicModel& model, std::mt19937& rng, double margin = 0.0);
/// How many random cases property tests run: HG_TEST_CASES in the environment, else `fallback`
/// (a tenth of it in sanitizer builds).
int caseCount(int fallback);

}  // namespace hg::test
