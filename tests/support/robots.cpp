#include "tests/support/robots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "core/kinematics/home_pose.hpp"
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

const Eigen::VectorXd& kr5Home() {
  static const Eigen::VectorXd q = [] {
    const HomePose home = homePose(kr5().model, kr5().kinematics);
    if (!home.from_srdf)
      throw std::runtime_error("the bundled KR 5 has no home pose: " + home.source);
    return home.q;
  }();
  return q;
}

const std::string& kr5HomeArgument() {
  static const std::string text = [] {
    std::string joined;
    for (int i = 0; i < kr5Home().size(); ++i) {
      char value[32];
      std::snprintf(value, sizeof value, "%.17g", kr5Home()[i]);
      joined += (i ? "," : "") + std::string(value);
    }
    return joined;
  }();
  return text;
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
