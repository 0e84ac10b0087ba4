// The model cache: a second call for the same posed robot reuses the model, another joint state
// or sample count builds its own, and what the cache returns is what buildModel() builds; the
// model remembers its self-occlusion per headset position and answers as a fresh one does.
#include <gtest/gtest.h>

#include <algorithm>

#include "core/registration/model_cache.hpp"
#include "tests/support/registration_truth.hpp"
#include "tests/support/robots.hpp"

namespace hg::registration_detail {
namespace {

bool samePoints(const PointCloud& a, const PointCloud& b) {
  return a.points == b.points && a.normals == b.normals;
}

TEST(RegistrationModelCache, ReusesTheModelOfTheSamePosedRobotOnly) {
  const auto& robot = test::kr5();
  const Eigen::VectorXd home = test::homePose();
  RegistrationSettings settings;
  const auto first = cachedModel(robot.model, robot.kinematics, home, settings, 4000);
  const Model fresh = buildModel(robot.model, robot.kinematics, home, settings, 4000);
  ASSERT_FALSE(first->model.samples.empty());
  EXPECT_TRUE(samePoints(first->model.samples, fresh.samples));
  EXPECT_TRUE(samePoints(first->model.levels[0], fresh.levels[0]));
  EXPECT_EQ(first->tree.size(), fresh.samples.size());
  EXPECT_EQ(cachedModel(robot.model, robot.kinematics, home, settings, 4000), first);

  Eigen::VectorXd moved = home;
  moved[0] += 0.3;  // another joint state: another model
  const auto turned = cachedModel(robot.model, robot.kinematics, moved, settings, 4000);
  EXPECT_NE(turned, first);
  EXPECT_TRUE(samePoints(turned->model.samples,
                         buildModel(robot.model, robot.kinematics, moved, settings, 4000).samples));
  EXPECT_NE(cachedModel(robot.model, robot.kinematics, home, settings, 5000), first);
  settings.seed = 2;  // another sampling seed
  EXPECT_NE(cachedModel(robot.model, robot.kinematics, home, settings, 4000), first);
}

TEST(RegistrationModelCache, RemembersSelfOcclusionPerHeadPosition) {
  const auto& robot = test::kr5();
  const RegistrationSettings settings;
  const auto cached = cachedModel(robot.model, robot.kinematics, test::homePose(), settings, 4000);
  const Eigen::Vector3d front(2.0, 0.0, 1.6), side(0.3, -2.0, 1.2);
  const std::vector<char> seen = visibleFrom(cached->model, front);
  // The second answer comes from the memo; a model without one renders afresh.
  const Model fresh = buildModel(robot.model, robot.kinematics, test::homePose(), settings, 4000);
  EXPECT_EQ(visibleFrom(cached->model, front), visibleFrom(fresh, front));
  EXPECT_EQ(visibleFrom(cached->model, side), visibleFrom(fresh, side));
  EXPECT_EQ(visibleFrom(cached->model, front), seen);
  EXPECT_NE(visibleFrom(cached->model, side), seen);
  EXPECT_GT(std::count(seen.begin(), seen.end(), 1), 0);
}

}  // namespace
}  // namespace hg::registration_detail
