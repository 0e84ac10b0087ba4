// A second view when one is not enough: a realistic scan that shows one side of the robot is
// rejected with the side to scan it from, and the same cell scanned from that side as well is
// registered and accepted (against the scene's ground truth).
#include <gtest/gtest.h>

#include "tests/core/registration/fixtures.hpp"

namespace hg {
namespace {

using test::poseError;

/// Realistic scene 3 (a 2–5 cm fused mesh; no dress pack) scanned from the robot's side(s) at
/// `azimuths_deg` (0° in front, 90° on its left), registered from a user-like seed.
RegistrationResult registerScannedFrom(const std::vector<double>& azimuths_deg,
                                       SyntheticScene& scene) {
  SyntheticSceneSettings settings = realisticSceneSettings(3);
  settings.view_azimuths_deg = azimuths_deg;
  scene = makeSyntheticScene(test::kr5().model, test::kr5().kinematics, test::homePose(), settings);
  Scan scan;
  scan.mesh = scene.mesh;
  return registerRobot(scan, test::kr5().model, test::kr5().kinematics, test::homePose(),
                       test::seedNear(scene.T_world_base, Eigen::Vector3d(0.05, 0.0, 0.0), -10.0));
}

TEST(SecondView, AOneSidedScanIsRejectedWithTheSideItLacksAndTwoSidesAreAccepted) {
  SyntheticScene left_only, both;
  const RegistrationResult one = registerScannedFrom({90.0}, left_only);
  ASSERT_EQ(one.status, RegistrationStatus::Ok) << one.message;
  ASSERT_EQ(left_only.viewpoints.size(), 1u);
  const Eigen::Vector3d eye = left_only.T_world_base.inverse() * left_only.viewpoints.front();
  EXPECT_NEAR(std::atan2(eye.y(), eye.x()) * 180.0 / M_PI, 90.0, 3.0);  // on the robot's left
  EXPECT_FALSE(one.gate.accepted);
  EXPECT_EQ(one.advice, "the scan shows the robot's left side only: scan it from its right");

  const RegistrationResult two = registerScannedFrom({90.0, -90.0}, both);
  ASSERT_EQ(two.status, RegistrationStatus::Ok) << two.message;
  ASSERT_EQ(both.viewpoints.size(), 2u);
  EXPECT_TRUE(two.gate.accepted) << two.gate.reason;
  EXPECT_EQ(two.advice, "");
  // The realistic variant's tolerance (a 2–5 cm mesh): 20 mm and 2° from the truth.
  const auto e = poseError(both.T_world_base, two.T_world_base);
  EXPECT_LT(e.mm, 20.0);
  EXPECT_LT(e.deg, 2.0);
  // Both sides seen: their coverage no longer one-sided.
  EXPECT_GT(two.side_coverage.right, 0.45 * two.side_coverage.left);
}

TEST(SecondView, TheAdviceNamesTheSideTheScanLacks) {
  EXPECT_EQ(secondViewAdvice({.front = 0.4, .back = 0.45, .left = 0.1, .right = 0.8}),
            "the scan shows the robot's right side only: scan it from its left");
  EXPECT_EQ(secondViewAdvice({.front = 0.7, .back = 0.1, .left = 0.5, .right = 0.45}),
            "the scan shows the robot's front only: scan it from its back");
  EXPECT_EQ(secondViewAdvice({.front = 0.6, .back = 0.7, .left = 0.8, .right = 0.55}), "");
  // Too little of any side seen to say which one is missing (a wrong basin).
  EXPECT_EQ(secondViewAdvice({.front = 0.17, .back = 0.11, .left = 0.16, .right = 0.05}), "");
}

}  // namespace
}  // namespace hg
