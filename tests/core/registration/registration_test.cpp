// Registration against ground truth: bad seeds (±180° yaw, 0.3 m), a table close to the base, mesh
// scans, the default head position, determinism, and the paper's pipeline as the reference.
#include <gtest/gtest.h>

#include "core/registration/random.hpp"
#include "tests/core/registration/fixtures.hpp"

namespace hg {
namespace {

using test::cachedScene;
using test::poseError;

constexpr std::size_t kPoints = 256000;  // the paper's large cloud

/// A seed within `radius` m of the truth (uniform in the ball) and any yaw in ±`yaw_deg`.
Eigen::Isometry3d badSeed(const Eigen::Isometry3d& truth, Rng& rng, double radius, double yaw_deg) {
  Eigen::Vector3d d;
  do d = Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  while (d.norm() > 1.0);
  return test::seedNear(truth, radius * d, rng.uniform(-yaw_deg, yaw_deg));
}

RegistrationResult run(const SyntheticScene& scene, const Eigen::Isometry3d& seed,
                       RegistrationSettings settings = {}) {
  if (!settings.head_world) settings.head_world = scene.viewpoints.front();
  return registerRobot(test::asScan(scene), test::kr5().model, test::kr5().kinematics,
                       test::homePose(), seed, settings);
}

void expectFound(const SyntheticScene& scene, const Eigen::Isometry3d& seed,
                 const RegistrationResult& result, const std::string& label) {
  const auto e = poseError(scene.T_world_base, result.T_world_base);
  const auto start = poseError(scene.T_world_base, seed);
  const std::string what =
      label + " (seed " + std::to_string(start.mm) + " mm, " + std::to_string(start.deg) + "° off)";
  EXPECT_EQ(result.status, RegistrationStatus::Ok) << what << ": " << result.message;
  EXPECT_LT(e.mm, 5.0) << what;
  EXPECT_LT(e.deg, 0.5) << what;
  EXPECT_TRUE(result.gate.accepted) << what << ": " << result.gate.reason;
}

TEST(Registration, RecoversTheTruthFromSeedsWithin30cmAndAnyYaw) {
  Rng rng(11);
  const int scenes = test::caseCount(6);
  for (int s = 0; s < scenes; ++s) {
    const SyntheticScene& scene = cachedScene(300 + s, kPoints);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Isometry3d seed = badSeed(scene.T_world_base, rng, 0.3, 180.0);
      expectFound(scene, seed, run(scene, seed),
                  "scene " + std::to_string(300 + s) + " seed " + std::to_string(k));
    }
  }
}

TEST(Registration, ATableWithin20cmOfTheBaseDoesNotWin) {
  Rng rng(12);
  for (int s = 0; s < test::caseCount(4); ++s) {
    const SyntheticScene& scene = cachedScene(400 + s, kPoints, 0.15, 0.2);
    ASSERT_LE(scene.table_gap_m, 0.2);
    ASSERT_GT(scene.table_gap_m, 0.0);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Isometry3d seed = badSeed(scene.T_world_base, rng, 0.3, 180.0);
      expectFound(scene, seed, run(scene, seed), "table scene " + std::to_string(400 + s));
    }
  }
}

TEST(Registration, WorksAtOtherArmPoses) {
  // The model cloud is the robot posed at its current joints: arm poses other than home, from
  // seeds within 0.3 m and any yaw. (On 16,000 points the third pose shows the headset only about
  // 200 robot points, and the gate rightly calls it ambiguous.)
  const double deg = M_PI / 180.0;
  Eigen::VectorXd poses[3] = {Eigen::VectorXd(6), Eigen::VectorXd(6), Eigen::VectorXd(6)};
  poses[0] << 30 * deg, -60 * deg, 100 * deg, 45 * deg, 60 * deg, -30 * deg;
  poses[1] << -70 * deg, -110 * deg, 80 * deg, -90 * deg, 30 * deg, 0;
  poses[2] << 120 * deg, -45 * deg, 120 * deg, 0, -60 * deg, 90 * deg;
  Rng rng(14);
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(test::kr5().kinematics.withinLimits(poses[k])) << "pose " << k;
    SyntheticSceneSettings settings;
    settings.seed = 330 + k;
    settings.points = kPoints;
    const SyntheticScene scene =
        makeSyntheticScene(test::kr5().model, test::kr5().kinematics, poses[k], settings);
    for (int s = 0; s < 2; ++s) {
      const Eigen::Isometry3d seed = badSeed(scene.T_world_base, rng, 0.3, 180.0);
      RegistrationSettings reg;
      reg.head_world = scene.viewpoints.front();
      const RegistrationResult result = registerRobot(test::asScan(scene), test::kr5().model,
                                                      test::kr5().kinematics, poses[k], seed, reg);
      expectFound(scene, seed, result, "pose " + std::to_string(k) + " seed " + std::to_string(s));
    }
  }
}

TEST(Registration, WithoutAHeadPositionTheDefaultViewpointWorks) {
  Rng rng(13);
  for (int s = 0; s < test::caseCount(3); ++s) {
    const SyntheticScene& scene = cachedScene(300 + s, kPoints);
    const Eigen::Isometry3d seed = badSeed(scene.T_world_base, rng, 0.3, 180.0);
    const RegistrationResult result =
        registerRobot(test::asScan(scene), test::kr5().model, test::kr5().kinematics,
                      test::homePose(), seed, RegistrationSettings{});
    expectFound(scene, seed, result, "default head, scene " + std::to_string(300 + s));
  }
}

TEST(Registration, MeshScansAreSampledFirst) {
  SyntheticSceneSettings settings;
  settings.seed = 310;
  settings.points = kPoints;
  settings.mesh = true;
  const SyntheticScene scene =
      makeSyntheticScene(test::kr5().model, test::kr5().kinematics, test::homePose(), settings);
  Scan scan;
  scan.mesh = scene.mesh;
  RegistrationSettings reg;
  reg.scene_points = 64000;
  reg.head_world = scene.viewpoints.front();
  const Eigen::Isometry3d seed = test::seedNear(scene.T_world_base, {0.1, -0.2, 0.05}, 120.0);
  const RegistrationResult result =
      registerRobot(scan, test::kr5().model, test::kr5().kinematics, test::homePose(), seed, reg);
  expectFound(scene, seed, result, "mesh scan");
}

TEST(Registration, SameSeedSameResult) {
  const SyntheticScene& scene = cachedScene(300, kPoints);
  const Eigen::Isometry3d seed = test::seedNear(scene.T_world_base, {0.2, 0.1, 0.0}, 90.0);
  const RegistrationResult a = run(scene, seed), b = run(scene, seed);
  EXPECT_TRUE(a.T_world_base.matrix() == b.T_world_base.matrix());
  EXPECT_EQ(a.fitness, b.fitness);
  EXPECT_EQ(a.ambiguity, b.ambiguity);
}

TEST(Registration, TheResultCarriesItsMetricsAndTimings) {
  const SyntheticScene& scene = cachedScene(301, kPoints);
  const RegistrationResult r = run(scene, test::seedNear(scene.T_world_base, {0.05, 0, 0}, 10.0));
  ASSERT_EQ(r.status, RegistrationStatus::Ok);
  EXPECT_GT(r.fitness, 0.3);
  EXPECT_LE(r.fitness, 1.0);
  EXPECT_GT(r.overlap, 0.0);
  EXPECT_LE(r.overlap, r.fitness + 1e-9);  // the whole robot is never better covered than its
                                           // visible part
  EXPECT_GT(r.explained, 0.9);
  EXPECT_NEAR(r.rms_mm, 8.0, 1.5);  // the scan noise
  EXPECT_GE(r.ambiguity, 0.0);
  EXPECT_LT(r.ambiguity, 0.85);
  EXPECT_GT(r.iterations, 0);
  EXPECT_TRUE(r.converged);
  EXPECT_GE(r.hypotheses, 8);
  EXPECT_TRUE(r.floor_found);
  EXPECT_GT(r.sigma_rotation_deg, 0.0);
  // The 95 % bound holds this result's true error and is not vacuous (under the tolerance).
  const test::PoseError e = test::poseError(scene.T_world_base, r.T_world_base);
  EXPECT_GE(r.bound_mm, e.mm);
  EXPECT_GE(r.bound_deg, e.deg);
  EXPECT_LT(r.bound_mm, 10.0);
  EXPECT_LT(r.bound_deg, 1.0);
  // Every stage of our pipeline is timed, once and in order, and the stages add up to no more
  // than the total.
  std::vector<std::string> stages;
  double sum = 0;
  for (const auto& stage : r.time_ms) {
    stages.push_back(stage.stage);
    sum += stage.ms;
  }
  EXPECT_EQ(stages, (std::vector<std::string>{"model", "prepare", "pyramid", "search", "refine",
                                              "icp", "evaluate"}));
  EXPECT_LE(sum, r.total_ms + 1e-6);
}

TEST(Registration, OursMatchesOrBeatsThePaperPipelineFromAUserSeed) {
  // The paper's own pipeline (PCL MLS + PCL ICP) on its small cloud size, from a seed like a
  // user's (5 cm, 10°): it works there, and ours is at least as close to the truth.
  const SyntheticScene& scene = cachedScene(320, 16000);
  const Eigen::Isometry3d seed = test::seedNear(scene.T_world_base, {0.03, -0.03, 0.02}, 10.0);
  RegistrationSettings paper;
  paper.method = RegistrationMethod::Paper;
  const RegistrationResult theirs = run(scene, seed, paper);
  const RegistrationResult ours = run(scene, seed);
  ASSERT_EQ(theirs.status, RegistrationStatus::Ok) << theirs.message;
  EXPECT_TRUE(std::isnan(theirs.ambiguity));
  const auto e_theirs = poseError(scene.T_world_base, theirs.T_world_base);
  const auto e_ours = poseError(scene.T_world_base, ours.T_world_base);
  EXPECT_LT(e_theirs.mm, 40.0);
  EXPECT_LE(e_ours.mm, e_theirs.mm + 1.0);
  EXPECT_LE(e_ours.deg, e_theirs.deg + 0.1);
  // Which is faster is the benchmark's business (tests/bench), never a test's.
}

TEST(QualityGate, NamesTheThresholdThatFailed) {
  RegistrationResult r;
  r.fitness = 0.8;
  r.rms_mm = 8.0;
  r.explained = 0.95;
  r.ambiguity = 0.3;
  RegistrationSettings s;
  EXPECT_TRUE(qualityGate(r, s).accepted);
  EXPECT_TRUE(qualityGate(r, s).failed.empty());
  r.ambiguity = 0.9;
  EXPECT_EQ(qualityGate(r, s).failed, "ambiguity");
  EXPECT_NE(qualityGate(r, s).reason.find("ambiguous"), std::string::npos);
  r.explained = 0.5;
  EXPECT_EQ(qualityGate(r, s).failed, "explained");
  r.rms_mm = 20.0;
  EXPECT_EQ(qualityGate(r, s).failed, "rms");
  EXPECT_NE(qualityGate(r, s).reason.find("RMS 20.0 mm"), std::string::npos);
  r.fitness = 0.1;
  EXPECT_EQ(qualityGate(r, s).failed, "fitness");
  r.status = RegistrationStatus::Cancelled;
  r.message = "cancelled";
  EXPECT_EQ(qualityGate(r, s).failed, "status");
  // The paper's results have no ambiguity: that threshold does not apply.
  RegistrationResult paper;
  paper.fitness = 0.8;
  paper.rms_mm = 8.0;
  paper.explained = 0.95;
  paper.ambiguity = std::nan("");
  EXPECT_TRUE(qualityGate(paper, s).accepted);
}

TEST(QualityGate, ShowsEnoughDigitsToTellTheValueFromItsLimit) {
  RegistrationResult r;
  r.fitness = 0.297;  // rounds to the limit 0.30 at two decimals
  r.rms_mm = 8.0;
  r.explained = 0.95;
  r.ambiguity = 0.3;
  RegistrationSettings s;
  s.min_fitness = 0.3;
  EXPECT_EQ(qualityGate(r, s).reason,
            "fitness 0.297 is below 0.300: the model does not match the scan");
  r.fitness = 0.25;
  EXPECT_EQ(qualityGate(r, s).reason,
            "fitness 0.25 is below 0.30: the model does not match the scan");
  r.fitness = 0.8;
  r.rms_mm = 12.04;  // above the 12 mm limit, "12.0" at one decimal
  s.max_rms_mm = 12.0;
  EXPECT_EQ(qualityGate(r, s).reason, "RMS 12.04 mm exceeds 12.00 mm");
}

}  // namespace
}  // namespace hg
