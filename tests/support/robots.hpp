#pragma once
/// Robots the tests share: the bundled KR 5 arc and the 7-joint test arm, loaded once.

#include <random>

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
/// tests/data/robots/seven_dof.urdf.
const TestRobot& sevenDof();
/// A uniformly random configuration within the limits (continuous joints in [−π, π]).
Eigen::VectorXd randomJoints(const KinematicModel& model, std::mt19937& rng, double margin = 0.0);
/// How many random cases property tests run: HG_TEST_CASES in the environment, else `fallback`
/// (a tenth of it in sanitizer builds).
int caseCount(int fallback);

}  // namespace hg::test
