#include "tests/support/robots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "core/model/model_loader.hpp"
#include "tests/support/sanitizer.hpp"
#include "tests/support/test_paths.hpp"

namespace hg::test {
namespace {

TestRobot load(const std::filesystem::path& file) {
  TestRobot robot;
  robot.model = loadRobotModel(file);
  robot.chain = findChain(robot.model);
  robot.kinematics = KinematicModel::build(robot.model, robot.chain);
  return robot;
}

}  // namespace

const TestRobot& kr5() {
  static const TestRobot robot = load(kr5Urdf());
  return robot;
}

const TestRobot& sevenDof() {
  static const TestRobot robot = load(dataDir() / "robots/seven_dof.urdf");
  return robot;
}

Eigen::VectorXd randomJoints(const KinematicModel& model, std::mt19937& rng, double margin) {
  Eigen::VectorXd q(model.dof());
  for (int i = 0; i < model.dof(); ++i) {
    const double lo = std::isfinite(model.lower[i]) ? model.lower[i] : -M_PI;
    const double hi = std::isfinite(model.upper[i]) ? model.upper[i] : M_PI;
    q[i] = std::uniform_real_distribution<double>(lo + margin, hi - margin)(rng);
  }
  return q;
}

int caseCount(int fallback) {
  if (const char* text = std::getenv("HG_TEST_CASES")) {
    const int value = std::atoi(text);
    if (value > 0) return value;
  }
  // Sanitized code runs several times slower: a tenth of the random cases still walks every
  // code path the property tests reach, and the sanitizer stages stay within CI's time.
  return kSanitized ? std::max(1, fallback / 10) : fallback;
}

}  // namespace hg::test
