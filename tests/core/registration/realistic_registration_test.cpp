// Registration and its quality gate on the realistic scene variant (a fused, warped headset mesh
// of the collision surface, the base tilted or on a plinth, floating fragments, no viewpoint):
// against the scene's ground truth.
#include <gtest/gtest.h>

#include <map>

#include "core/registration/random.hpp"
#include "tests/core/registration/fixtures.hpp"

namespace hg {
namespace {

using test::poseError;

/// The realistic scene of `seed` (with `outliers` when given), as a mesh scan; made once.
const SyntheticScene& realistic(std::uint64_t seed, double outliers = -1.0) {
  static std::map<std::pair<std::uint64_t, double>, SyntheticScene> cache;
  const auto key = std::make_pair(seed, outliers);
  auto it = cache.find(key);
  if (it == cache.end()) {
    SyntheticSceneSettings settings = realisticSceneSettings(seed);
    if (outliers >= 0.0) settings.outlier_fraction = outliers;
    it = cache
             .emplace(key, makeSyntheticScene(test::kr5().model, test::kr5().kinematics,
                                              test::homePose(), settings))
             .first;
  }
  return it->second;
}

Scan meshScan(const SyntheticScene& scene) {
  Scan scan;
  scan.mesh = scene.mesh;
  return scan;
}

/// The pose moved along its own axes by `offset` and turned by `yaw_deg` about its z.
Eigen::Isometry3d moved(const Eigen::Isometry3d& T, const Eigen::Vector3d& offset, double yaw_deg) {
  Eigen::Isometry3d out = T;
  out.translation() += T.linear() * offset;
  out.linear() =
      T.linear() * Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()).matrix();
  return out;
}

TEST(RealisticRegistration, FindsTheRobotOnAFusedWarpedMeshFromUserSeeds) {
  // Seed 21: dress pack, tilted base; seed 22: plinth, no dress pack. No head position given.
  for (std::uint64_t seed : {21u, 22u}) {
    const SyntheticScene& scene = realistic(seed);
    for (const Eigen::Vector3d& offset :
         {Eigen::Vector3d(0.05, 0.0, 0.0), Eigen::Vector3d(-0.03, 0.04, 0.02)}) {
      const RegistrationResult r =
          registerRobot(meshScan(scene), test::kr5().model, test::kr5().kinematics,
                        test::homePose(), test::seedNear(scene.T_world_base, offset, -10.0));
      ASSERT_EQ(r.status, RegistrationStatus::Ok) << r.message;
      const auto e = poseError(scene.T_world_base, r.T_world_base);
      EXPECT_LT(e.mm, 10.0) << "seed " << seed;
      EXPECT_LT(e.deg, 1.0) << "seed " << seed;
      EXPECT_TRUE(r.gate.accepted) << "seed " << seed << ": " << r.gate.reason;
    }
  }
}

TEST(RealisticRegistration, TheYawRingLeavesAWrongBasinForThePoseThatExplainsTheScan) {
  // Seed 1001 (the registration bench's scene 1): a dress pack beside the arm, one viewpoint.
  // From the bench's user seed (5 cm and 10° off) the three finalists all end 87 mm and 1.8° off
  // the truth, explaining 0.67 of the scan; the winner turned by 4–12° about its z axis and
  // refined explains more than 0.84 and lies within issue 27's tolerance (20 mm / 2°).
  const SyntheticScene& scene = realistic(1001);
  Rng rng(1 * 977 + 5);  // the bench's userSeed() of scene 1
  Eigen::Vector3d offset(rng.normal(), rng.normal(), rng.normal());
  offset = 0.05 * offset.normalized();
  const double yaw_deg = rng.uniform() < 0.5 ? -10.0 : 10.0;
  const RegistrationResult r =
      registerRobot(meshScan(scene), test::kr5().model, test::kr5().kinematics, test::homePose(),
                    test::seedNear(scene.T_world_base, offset, yaw_deg));
  ASSERT_EQ(r.status, RegistrationStatus::Ok) << r.message;
  const auto e = poseError(scene.T_world_base, r.T_world_base);
  EXPECT_LT(e.mm, 20.0);
  EXPECT_LT(e.deg, 2.0);
  EXPECT_GT(r.explained, 0.8);
}

TEST(RealisticRegistration, TheBoundCoversTheTruthAndCarriesTheMapsBend) {
  // Seeds 21 and 22 (accepted from user seeds, above): the truth lies within the 95 % bound,
  // which holds the bend of the scan's planes (7 × its RMS) and a mesh's least 3 mm and 0.2°.
  for (std::uint64_t seed : {21u, 22u}) {
    const SyntheticScene& scene = realistic(seed);
    const RegistrationResult r =
        registerRobot(meshScan(scene), test::kr5().model, test::kr5().kinematics, test::homePose(),
                      test::seedNear(scene.T_world_base, Eigen::Vector3d(0.05, 0.0, 0.0), -10.0));
    ASSERT_EQ(r.status, RegistrationStatus::Ok) << r.message;
    const auto e = poseError(scene.T_world_base, r.T_world_base);
    EXPECT_LE(e.mm, r.bound_mm) << "seed " << seed;
    EXPECT_LE(e.deg, r.bound_deg) << "seed " << seed;
    EXPECT_GT(r.map_bend_mm, 0.0) << "seed " << seed;
    EXPECT_GE(r.bound_mm, 7.0 * r.map_bend_mm) << "seed " << seed;
    EXPECT_GE(r.bound_mm, 3.0) << "seed " << seed;
    EXPECT_GE(r.bound_deg, 0.2) << "seed " << seed;
  }
}

TEST(RealisticQualityGate, RejectsTheOneSidedWrongPoseOfBenchScene22OnItsFitness) {
  // Seed 1022 (the registration bench's scene 22): one viewpoint, 16–18 % of the robot covered,
  // a 2 cm warp. From the bench's user seed the result lies 27 mm and 1.4° off the truth (outside
  // issue 27's 20 mm / 2°) and explains 0.94 of the scan, but only 0.34 of the visible model
  // has a scan point near it: under the gate's 0.35, rejected, with the side to scan from.
  const SyntheticScene& scene = realistic(1022);
  Rng rng(22 * 977 + 5);  // the bench's userSeed() of scene 22
  Eigen::Vector3d offset(rng.normal(), rng.normal(), rng.normal());
  offset = 0.05 * offset.normalized();
  const Eigen::Vector3d x = scene.T_world_base.linear().col(0);
  const double yaw =
      std::atan2(x.y(), x.x()) + (rng.uniform() < 0.5 ? -1.0 : 1.0) * 10.0 * M_PI / 180.0;
  const RegistrationResult r =
      registerRobot(meshScan(scene), test::kr5().model, test::kr5().kinematics, test::homePose(),
                    seedPose(scene.T_world_base.translation() + offset, yaw));
  ASSERT_EQ(r.status, RegistrationStatus::Ok) << r.message;
  const auto e = poseError(scene.T_world_base, r.T_world_base);
  EXPECT_GT(e.mm, 20.0);
  EXPECT_FALSE(r.gate.accepted);
  EXPECT_EQ(r.gate.failed, "fitness") << r.gate.reason;
  EXPECT_FALSE(r.advice.empty());
}

TEST(RealisticQualityGate, RejectsPosesKnownToBeWrongAndNamesWhy) {
  const SyntheticScene& scene = realistic(21);
  const Scan scan = meshScan(scene);
  const auto& robot = test::kr5();
  const RegistrationResult truth =
      evaluatePose(scan, robot.model, robot.kinematics, test::homePose(), scene.T_world_base);
  EXPECT_TRUE(truth.gate.accepted) << truth.gate.reason;
  EXPECT_TRUE(std::isnan(truth.ambiguity));
  for (const Eigen::Isometry3d& wrong :
       {moved(scene.T_world_base, {0.06, 0, 0}, 0), moved(scene.T_world_base, {0, 0.06, 0}, 0),
        moved(scene.T_world_base, {0, 0, 0.06}, 0), moved(scene.T_world_base, {0.15, 0, 0}, 0),
        moved(scene.T_world_base, {0, 0, 0}, 10), moved(scene.T_world_base, {0, 0, 0}, 180)}) {
    const RegistrationResult r =
        evaluatePose(scan, robot.model, robot.kinematics, test::homePose(), wrong);
    EXPECT_FALSE(r.gate.accepted) << "error " << poseError(scene.T_world_base, wrong).mm << " mm "
                                  << poseError(scene.T_world_base, wrong).deg << "°";
    EXPECT_FALSE(r.gate.failed.empty());
    EXPECT_FALSE(r.gate.reason.empty());
  }
}

TEST(RealisticQualityGate, ExplainedDoesNotDependOnTheOutlierShare) {
  const auto& robot = test::kr5();
  const SyntheticScene& few = realistic(22, 0.02);
  const SyntheticScene& many = realistic(22, 0.15);
  const RegistrationResult a = evaluatePose(meshScan(few), robot.model, robot.kinematics,
                                            test::homePose(), few.T_world_base);
  const RegistrationResult b = evaluatePose(meshScan(many), robot.model, robot.kinematics,
                                            test::homePose(), many.T_world_base);
  EXPECT_NEAR(a.explained, b.explained, 0.05);
  EXPECT_TRUE(a.gate.accepted) << a.gate.reason;
  EXPECT_TRUE(b.gate.accepted) << b.gate.reason;
}

}  // namespace
}  // namespace hg
