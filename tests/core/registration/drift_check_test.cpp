// The drift check against ground truth: a scan moved by a known rigid motion (the spatial map
// sliding under the robot) gives back that motion from the accepted pose; the unmoved scan gives
// about nothing; the bound and the explained share decide, and bad settings are named.
#include <gtest/gtest.h>

#include "core/registration/drift_check.hpp"
#include "tests/core/registration/fixtures.hpp"
#include "tests/support/error_text.hpp"

namespace hg {
namespace {

using test::cachedScene;
using test::poseError;

const SyntheticScene& scene() { return cachedScene(3, 60000); }

RegistrationSettings seenFromTheHeadset() {
  RegistrationSettings settings;
  settings.head_world = scene().viewpoints.front();
  return settings;
}

/// The scan moved by `D` (world frame): the room slid and turned under the accepted pose.
Scan movedScan(const Eigen::Isometry3d& D) {
  Scan scan;
  scan.cloud = transformed(scene().cloud, D);
  return scan;
}

/// A turn of `yaw_deg` about the vertical through `pivot`, then a shift by `shift`.
Eigen::Isometry3d slide(const Eigen::Vector3d& shift, double yaw_deg,
                        const Eigen::Vector3d& pivot) {
  return Eigen::Translation3d(shift + pivot) *
         Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()) *
         Eigen::Translation3d(-pivot);
}

DriftCheck check(const Scan& scan, const DriftSettings& settings = {}) {
  return checkDrift(scan, test::kr5().model, test::kr5().kinematics, test::homePose(),
                    scene().T_world_base, seenFromTheHeadset(), settings);
}

TEST(DriftCheck, RefinePoseFindsTheMotionOfTheMapFromTheAcceptedPose) {
  const Eigen::Vector3d pivot = scene().T_world_base.translation() + Eigen::Vector3d(0.5, 0.3, 0);
  const Eigen::Isometry3d D = slide(Eigen::Vector3d(0.02, -0.015, 0.0), 0.6, pivot);
  const RegistrationResult refined =
      refinePose(movedScan(D), test::kr5().model, test::kr5().kinematics, test::homePose(),
                 scene().T_world_base, seenFromTheHeadset(), 15);
  ASSERT_EQ(refined.status, RegistrationStatus::Ok) << refined.message;
  const auto e = poseError(D * scene().T_world_base, refined.T_world_base);
  RecordProperty("error_mm", std::to_string(e.mm));
  RecordProperty("error_deg", std::to_string(e.deg));
  EXPECT_LT(e.mm, 3.0);
  EXPECT_LT(e.deg, 0.3);
  EXPECT_LE(refined.iterations, 15);
  EXPECT_TRUE(std::isnan(refined.ambiguity));
}

TEST(DriftCheck, AMapMoved3cmHasDriftedAndSaysByHowMuch) {
  const DriftCheck c =
      check(movedScan(slide(Eigen::Vector3d(0.03, 0, 0), 0.0, Eigen::Vector3d::Zero())));
  ASSERT_EQ(c.status, RegistrationStatus::Ok) << c.message;
  RecordProperty("summary", c.summary);
  EXPECT_TRUE(c.drifted);
  EXPECT_NEAR(c.translation_m, 0.03, 0.005);
  EXPECT_LT(c.rotation_rad * 180.0 / M_PI, 0.5);
  const std::string head = "the spatial map moved ";
  ASSERT_EQ(c.summary.rfind(head, 0), 0u) << c.summary;
  EXPECT_NEAR(std::stod(c.summary.substr(head.size())), 30.0, 5.0) << c.summary;
  EXPECT_NE(c.summary.find(" mm / 0."), std::string::npos) << c.summary;
  const std::string tail = "° under the robot: register again";
  EXPECT_EQ(c.summary.compare(c.summary.size() - tail.size(), tail.size(), tail), 0) << c.summary;
}

TEST(DriftCheck, AMapMoved2mmIsWithinTheBound) {
  const DriftCheck c =
      check(movedScan(slide(Eigen::Vector3d(0, 0.002, 0), 0.0, Eigen::Vector3d::Zero())));
  ASSERT_EQ(c.status, RegistrationStatus::Ok) << c.message;
  RecordProperty("summary", c.summary);
  EXPECT_FALSE(c.drifted) << c.summary;
  EXPECT_NEAR(c.translation_m, 0.002, 0.0015);
  EXPECT_GE(c.explained, seenFromTheHeadset().min_explained);
  EXPECT_NE(c.summary.find("under the robot (within 10 mm / 1°)"), std::string::npos) << c.summary;
}

TEST(DriftCheck, ATurnBeyondOneDegreeHasDriftedAndTheBoundIsASetting) {
  const Eigen::Isometry3d D =
      slide(Eigen::Vector3d::Zero(), 1.5, scene().T_world_base.translation());
  const DriftCheck turned = check(movedScan(D));
  ASSERT_EQ(turned.status, RegistrationStatus::Ok) << turned.message;
  EXPECT_TRUE(turned.drifted);
  EXPECT_NEAR(turned.rotation_rad * 180.0 / M_PI, 1.5, 0.3);
  DriftSettings loose;
  loose.max_rotation_deg = 3.0;
  loose.max_translation_m = 0.05;
  const DriftCheck within = check(movedScan(D), loose);
  EXPECT_FALSE(within.drifted) << within.summary;
  EXPECT_NE(within.summary.find("(within 50 mm / 3°)"), std::string::npos) << within.summary;
}

TEST(DriftCheck, BadSettingsAndAScanWithoutTheRobotAreNamed) {
  DriftSettings bad;
  bad.max_translation_m = 0.0;
  EXPECT_EQ(test::errorText(validateDriftSettings(bad)),
            "the drift bound's translation must be a positive number of metres");
  bad = {};
  bad.max_rotation_deg = -1.0;
  EXPECT_EQ(test::errorText(validateDriftSettings(bad)),
            "the drift bound's rotation must be a positive number of degrees");
  bad = {};
  bad.icp_iterations = 0;
  EXPECT_EQ(test::errorText(validateDriftSettings(bad)),
            "the drift check needs at least 1 ICP iteration");
  EXPECT_EQ(test::errorText(validateDriftSettings({})), "");
  // The robot is not where the scan is any more (moved 50 m): the check cannot judge, and says so.
  const DriftCheck gone =
      check(movedScan(slide(Eigen::Vector3d(50, 0, 0), 0.0, Eigen::Vector3d::Zero())));
  EXPECT_NE(gone.status, RegistrationStatus::Ok);
  EXPECT_TRUE(gone.drifted);
  EXPECT_EQ(gone.summary.rfind("the drift check could not judge the new spatial map (", 0), 0u)
      << gone.summary;
}

}  // namespace
}  // namespace hg
