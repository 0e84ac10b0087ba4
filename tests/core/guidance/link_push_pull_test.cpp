// Link push/pull against core/guidance/RULES.md: single-joint motion, the collinear case, limits,
// the minimum lever and the per-frame cap, gain, cap and residual properties over random frames,
// and an independent reference implementation (with the defaults and with the paper's rules).
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "core/guidance/link_push_pull.hpp"
#include "tests/support/push_pull_reference.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/test_paths.hpp"

namespace hg {
namespace {

const KinematicModel& kr5() { return test::kr5().kinematics; }

/// The paper's rules (RULES.md 3 and 5 with a 1 mm lever and no cap).
constexpr LinkPushPullSettings kPaper{.min_lever_m = 0.001, .max_step_rad = 0.0};

TEST(LinkPushPull, CircleAboutJointAxisMovesExactlyThatJoint) {
  const auto& kin = kr5();
  KinematicData data(kin);
  std::mt19937 rng(1);
  for (int j = 0; j < kin.dof(); ++j) {
    for (int c = 0; c < 200; ++c) {
      JointVector q = test::randomJoints(kin, rng, 0.3);
      forwardKinematics(kin, data, q);
      const int link = kin.joint_frames[j];
      const Eigen::Vector3d s = data.joint_origins.col(j), a = data.joint_axes.col(j);
      // A hand 0.1–0.3 m from the axis, rotated about it by a small angle.
      Eigen::Vector3d radial = a.unitOrthogonal();
      radial = Eigen::AngleAxisd(c * 0.1, a) * radial;
      const Eigen::Vector3d h0 = s + (0.1 + 0.001 * c) * radial + 0.05 * a;
      const double angle = std::uniform_real_distribution<double>(-0.05, 0.05)(rng);
      const Eigen::Vector3d h1 = s + Eigen::AngleAxisd(angle, a) * (h0 - s);
      const JointVector before = q;
      const LinkPushPullReport report = applyLinkPushPull(kin, data, link, h0, h1, q);
      EXPECT_NEAR(q[j] - before[j], angle, 1e-12) << "joint " << j;
      for (int i = 0; i < kin.dof(); ++i) {
        if (i == j) continue;
        EXPECT_EQ(q[i], before[i]) << "joint " << i << " moved for joint " << j;
      }
      EXPECT_LT(report.residual_m, 1e-9);
      EXPECT_EQ(report.steps, 1);
    }
  }
}

TEST(LinkPushPull, CollinearMotionPassesToTheNextJoint) {
  // The paper's observation: with s_3, h_t and h_{t−1} collinear, joint 3 gets no angle and
  // joint 2 (parallel axis) takes the motion.
  const auto& kin = kr5();
  KinematicData data(kin);
  JointVector q(6);
  q << 0.2, -1.2, 1.0, 0.0, 0.8, 0.0;
  forwardKinematics(kin, data, q);
  const Eigen::Vector3d s3 = data.joint_origins.col(2);
  const Eigen::Vector3d a3 = data.joint_axes.col(2);
  const Eigen::Vector3d along = (data.joint_origins.col(4) - s3).normalized();  // towards the wrist
  const Eigen::Vector3d h0 = s3 + 0.3 * along, h1 = s3 + 0.32 * along;
  ASSERT_LT(std::abs(along.dot(a3)), 1e-12);
  const JointVector before = q;
  const int link_3 = kin.frameIndex("link_3");
  const LinkPushPullReport report = applyLinkPushPull(kin, data, link_3, h0, h1, q);
  EXPECT_NEAR(q[2], before[2], 1e-12);
  EXPECT_GT(std::abs(q[1] - before[1]), 1e-4);
  ASSERT_GE(report.steps, 2);
  EXPECT_NEAR(report.joints[0].applied_rad, 0.0, 1e-12);
  EXPECT_EQ(report.joints[1].joint, 1);
}

TEST(LinkPushPull, FixedParentJointStartsAtTheNextMovableJoint) {
  // tool0 and flange hang from link_6 by fixed joints: holding them drives joint a6 first.
  const auto& kin = kr5();
  EXPECT_EQ(firstJointMoving(kin, kin.frameIndex("tool0")), 5);
  EXPECT_EQ(firstJointMoving(kin, kin.frameIndex("link_3")), 2);
  EXPECT_EQ(firstJointMoving(kin, kin.frameIndex("base_link")), -1);
  EXPECT_EQ(firstJointMoving(kin, kin.frameIndex("base")), -1);
}

TEST(LinkPushPull, HandOnTheAxisSkipsTheJoint) {
  const auto& kin = kr5();
  KinematicData data(kin);
  JointVector q(6);
  q << 0.0, -1.5, 1.5, 0.0, 1.0, 0.0;
  forwardKinematics(kin, data, q);
  // Start 0.5 mm from the A6 axis: A6 is skipped, the wrist joints below it take the motion.
  const Eigen::Vector3d s6 = data.joint_origins.col(5), a6 = data.joint_axes.col(5);
  const Eigen::Vector3d h0 = s6 + 0.08 * a6 + 0.0005 * a6.unitOrthogonal();
  const Eigen::Vector3d h1 = h0 + 0.01 * a6.unitOrthogonal().cross(a6);
  const LinkPushPullReport report =
      applyLinkPushPull(kin, data, kin.frameIndex("link_6"), h0, h1, q);
  ASSERT_GE(report.steps, 2);
  EXPECT_TRUE(report.joints[0].skipped_on_axis);
  EXPECT_EQ(report.joints[0].applied_rad, 0.0);
}

// Under the paper's rules (the defaults' cap would cut the steps this compares short; the
// defaults have RandomFramesNeverStepAJointBeyondTheCapOrItsLimits).
TEST(LinkPushPull, RandomFramesRespectLimitsGainAndResidual) {
  for (const test::TestRobot* robot : {&test::kr5(), &test::sevenDof()}) {
    const auto& kin = robot->kinematics;
    KinematicData data(kin);
    std::mt19937 rng(7);
    std::normal_distribution<double> step(0.0, 0.02);
    const int frames = test::caseCount(100000);
    int gain_checked = 0;
    for (int c = 0; c < frames; ++c) {
      JointVector q = test::randomJoints(kin, rng);
      if (c % 10 == 0)  // often start on a limit
        for (int i = 0; i < kin.dof(); ++i) q[i] = (c / 10) % 2 ? kin.lower[i] : kin.upper[i];
      forwardKinematics(kin, data, q);
      const int link = kin.joint_frames[std::uniform_int_distribution<int>(0, kin.dof() - 1)(rng)];
      const Eigen::Vector3d h0 =
          data.T_base_link[link] * Eigen::Vector3d(step(rng) * 5, step(rng) * 5, step(rng) * 5);
      const Eigen::Vector3d h1 = h0 + Eigen::Vector3d(step(rng), step(rng), step(rng));
      const double gain = std::uniform_real_distribution<double>(0.05, 1.0)(rng);
      JointVector moved = q;
      const LinkPushPullReport report = applyLinkPushPull(
          kin, data, link, h0, h1, moved, {.gain = gain, .min_lever_m = 0.001, .max_step_rad = 0});
      ASSERT_TRUE(kin.withinLimits(moved)) << "frame " << c;
      ASSERT_TRUE(moved.allFinite());
      // The residual never grows along the chain while no joint is clamped.
      double residual = (h1 - h0).norm();
      for (int k = 0; k < report.steps; ++k) {
        if (report.joints[k].clamped) break;
        EXPECT_LE(report.joints[k].residual_after_m, residual + 1e-12) << "frame " << c;
        residual = report.joints[k].residual_after_m;
      }
      // K = 0.5 halves the first joint's step (unless a limit cuts either step short).
      JointVector full = q, half = q;
      const auto r1 = applyLinkPushPull(kin, data, link, h0, h1, full, kPaper);
      const auto r2 = applyLinkPushPull(kin, data, link, h0, h1, half,
                                        {.gain = 0.5, .min_lever_m = 0.001, .max_step_rad = 0});
      if (r1.steps > 0 && !r1.joints[0].clamped && !r2.joints[0].clamped &&
          !r1.joints[0].skipped_on_axis) {
        EXPECT_NEAR(r2.joints[0].applied_rad, 0.5 * r1.joints[0].applied_rad, 1e-12);
        ++gain_checked;
      }
    }
    EXPECT_GT(gain_checked, frames / 2);
  }
}

TEST(LinkPushPull, SaturatesAtTheLimitAndPassesTheRestDown) {
  const auto& kin = kr5();
  KinematicData data(kin);
  JointVector q(6);
  q << 0.0, -1.5, kin.upper[2] - 0.01, 0.0, 1.0, 0.0;
  forwardKinematics(kin, data, q);
  const Eigen::Vector3d s = data.joint_origins.col(2), a = data.joint_axes.col(2);
  const Eigen::Vector3d h0 = s + 0.3 * a.unitOrthogonal();
  const Eigen::Vector3d h1 = s + Eigen::AngleAxisd(0.1, a) * (h0 - s);
  const Eigen::Vector3d h1_reverse = s + Eigen::AngleAxisd(-0.1, a) * (h0 - s);
  // One of the two directions pushes A3 past its upper limit.
  for (const Eigen::Vector3d& target : {h1, h1_reverse}) {
    JointVector moved = q;
    const auto report = applyLinkPushPull(kin, data, kin.frameIndex("link_3"), h0, target, moved);
    if (!report.joints[0].clamped) continue;
    EXPECT_EQ(moved[2], kin.upper[2]);
    EXPECT_NEAR(report.joints[0].applied_rad, 0.01, 1e-12);
    EXPECT_GE(report.steps, 2);  // the rest went on towards the base
    EXPECT_NE(moved[1], q[1]);
    return;
  }
  FAIL() << "neither direction reached the limit";
}

TEST(LinkPushPull, MatchesTheIndependentReferenceOnLongRandomTracks) {
  const auto& kin = kr5();
  const test::PushPullReference reference(test::kr5Urdf(), "base_link", "tool0", kin.lower,
                                          kin.upper);
  KinematicData data(kin);
  // The product's defaults against the reference's own statement of RULES.md's defaults, and
  // the paper's rules against the reference's.
  const std::pair<LinkPushPullSettings, test::PushPullRules> rule_sets[] = {
      {LinkPushPullSettings{}, test::PushPullRules{}}, {kPaper, test::kPaperRules}};
  for (const auto& [settings, rules] : rule_sets) {
    std::mt19937 rng(17);
    std::normal_distribution<double> jitter(0.0, 0.01);
    int skipped = 0, capped = 0;
    for (int link_index = 0; link_index < static_cast<int>(kin.link_names.size()); ++link_index) {
      JointVector q(6);
      q << 0.1, -1.3, 1.2, 0.3, 0.9, -0.2;
      Eigen::VectorXd expected = q;
      forwardKinematics(kin, data, q);
      Eigen::Vector3d hand = data.T_base_link[link_index] * Eigen::Vector3d(0.05, 0.04, 0.03);
      for (int t = 0; t < 2000; ++t) {
        const Eigen::Vector3d next = hand + Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng));
        forwardKinematics(kin, data, q);
        const auto report = applyLinkPushPull(kin, data, link_index, hand, next, q, settings);
        for (int k = 0; k < report.steps; ++k) {
          skipped += report.joints[k].skipped_on_axis;
          capped += report.joints[k].capped;
        }
        expected = reference.step(expected, kin.link_names[link_index], hand, next, rules);
        ASSERT_LT((Eigen::VectorXd(q) - expected).cwiseAbs().maxCoeff(), 1e-6)
            << kin.link_names[link_index] << " frame " << t << " min lever "
            << settings.min_lever_m;
        hand = next;
      }
    }
    if (settings.max_step_rad > 0) {  // the tracks reach both new rules
      EXPECT_GT(skipped, 100);
      EXPECT_GT(capped, 100);
    } else {
      EXPECT_EQ(capped, 0);
    }
  }
}

TEST(LinkPushPull, HandNearTheForearmAxisLeavesA4Alone) {
  // Issue 26: a hand 2 cm off the forearm's (A4) axis, moved 3 cm sideways. The paper's rules
  // turn A4 by the angle the projections span, atan2(3, 2) = 56.3°, in one frame; the minimum
  // lever (3 cm) leaves A4 where it was and passes the motion on towards the base.
  const auto& kin = kr5();
  KinematicData data(kin);
  const JointVector q = test::kr5Home();
  forwardKinematics(kin, data, q);
  const int link_4 = kin.frameIndex("link_4");
  const Eigen::Isometry3d& T_base_link4 = data.T_base_link[link_4];  // A4 is link_4's z axis
  ASSERT_LT((T_base_link4.linear().col(2) - data.joint_axes.col(3)).norm(), 1e-12);
  const Eigen::Vector3d h0 = T_base_link4 * Eigen::Vector3d(0.02, 0.0, -0.3);  // on the forearm
  const Eigen::Vector3d h1 = h0 + T_base_link4.linear() * Eigen::Vector3d(0.0, 0.03, 0.0);

  JointVector paper = q;
  const auto paper_report = applyLinkPushPull(kin, data, link_4, h0, h1, paper, kPaper);
  EXPECT_NEAR(paper[3] - q[3], std::atan2(0.03, 0.02), 1e-12);
  EXPECT_GT(std::abs(paper[3] - q[3]) * 180 / M_PI, 56.0);
  EXPECT_EQ(paper_report.joints[0].joint, 3);
  EXPECT_FALSE(paper_report.joints[0].skipped_on_axis);

  JointVector bounded = q;
  const auto report = applyLinkPushPull(kin, data, link_4, h0, h1, bounded);
  EXPECT_EQ(bounded[3], q[3]);
  ASSERT_GE(report.steps, 2);
  EXPECT_TRUE(report.joints[0].skipped_on_axis);
  EXPECT_EQ(report.joints[0].joint, 3);
  EXPECT_NE(bounded, q);  // the joints towards the base took the motion
  for (int i = 0; i < kin.dof(); ++i)
    EXPECT_LE(std::abs(bounded[i] - q[i]), 0.1 + 1e-15) << "joint " << i;

  // The lever alone leaves A4; the cap alone holds it to 0.1 rad.
  JointVector lever_only = q, cap_only = q;
  applyLinkPushPull(kin, data, link_4, h0, h1, lever_only, {.max_step_rad = 0});
  EXPECT_EQ(lever_only[3], q[3]);
  const auto cap_report =
      applyLinkPushPull(kin, data, link_4, h0, h1, cap_only, {.min_lever_m = 0.001});
  EXPECT_NEAR(cap_only[3] - q[3], 0.1, 1e-15);
  EXPECT_TRUE(cap_report.joints[0].capped);
  EXPECT_NEAR(cap_report.joints[0].requested_rad, std::atan2(0.03, 0.02), 1e-12);
}

TEST(LinkPushPull, TheCapHoldsAJointBackAndPassesTheRestDown) {
  const auto& kin = kr5();
  KinematicData data(kin);
  JointVector q(6);
  q << 0.0, -1.5, 1.0, 0.0, 1.0, 0.0;
  forwardKinematics(kin, data, q);
  // A 0.3 rad swing about A3, 0.3 m out: A3 takes 0.1 rad, the rest goes on (A2 is parallel).
  const Eigen::Vector3d s = data.joint_origins.col(2), a = data.joint_axes.col(2);
  const Eigen::Vector3d h0 = s + 0.3 * a.unitOrthogonal();
  const Eigen::Vector3d h1 = s + Eigen::AngleAxisd(0.3, a) * (h0 - s);
  JointVector moved = q;
  const auto report = applyLinkPushPull(kin, data, kin.frameIndex("link_3"), h0, h1, moved);
  EXPECT_NEAR(moved[2] - q[2], 0.1, 1e-15);
  EXPECT_TRUE(report.joints[0].capped);
  EXPECT_FALSE(report.joints[0].clamped);
  EXPECT_NEAR(report.joints[0].requested_rad, 0.3, 1e-12);
  ASSERT_GE(report.steps, 2);
  EXPECT_EQ(report.joints[1].joint, 1);
  // A2 takes part of what is left.
  EXPECT_GT(std::abs(moved[1] - q[1]), 0.01);
  EXPECT_LE(std::abs(moved[1] - q[1]), 0.1);
  EXPECT_LT(report.residual_m, (h1 - h0).norm());
  // Without the cap A3 alone takes the whole swing.
  JointVector uncapped = q;
  applyLinkPushPull(kin, data, kin.frameIndex("link_3"), h0, h1, uncapped, {.max_step_rad = 0});
  EXPECT_NEAR(uncapped[2] - q[2], 0.3, 1e-12);
  EXPECT_EQ(uncapped[1], q[1]);
}

TEST(LinkPushPull, RandomFramesNeverStepAJointBeyondTheCapOrItsLimits) {
  // Seeded random frames, large hand steps and gains, random caps and levers (the defaults in
  // every fourth frame). HG_TEST_CASES raises the count.
  for (const test::TestRobot* robot : {&test::kr5(), &test::sevenDof()}) {
    const auto& kin = robot->kinematics;
    KinematicData data(kin);
    std::mt19937 rng(26);
    std::normal_distribution<double> step(0.0, 0.03);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const int frames = test::caseCount(20000);
    int capped_frames = 0, clamped_frames = 0;
    for (int c = 0; c < frames; ++c) {
      JointVector q = test::randomJoints(kin, rng);
      if (c % 10 == 0)  // often start on a limit
        for (int i = 0; i < kin.dof(); ++i) q[i] = (c / 10) % 2 ? kin.lower[i] : kin.upper[i];
      forwardKinematics(kin, data, q);
      const int link = kin.joint_frames[std::uniform_int_distribution<int>(0, kin.dof() - 1)(rng)];
      const Eigen::Vector3d h0 =
          data.T_base_link[link] * Eigen::Vector3d(step(rng) * 3, step(rng) * 3, step(rng) * 3);
      const Eigen::Vector3d h1 = h0 + Eigen::Vector3d(step(rng), step(rng), step(rng));
      LinkPushPullSettings settings;
      if (c % 4 != 0)
        settings = {.gain = 0.05 + 2.95 * unit(rng),
                    .min_lever_m = 0.05 * unit(rng),
                    .max_step_rad = 0.005 + 0.3 * unit(rng)};
      JointVector moved = q;
      const LinkPushPullReport report = applyLinkPushPull(kin, data, link, h0, h1, moved, settings);
      ASSERT_TRUE(moved.allFinite()) << "frame " << c;
      bool capped = false, clamped = false;
      for (int i = 0; i < kin.dof(); ++i) {
        // One rounding of θ + step − θ at most beyond the cap.
        ASSERT_LE(std::abs(moved[i] - q[i]), settings.max_step_rad + 1e-15)
            << robot->model.name << " frame " << c << " joint " << i;
        ASSERT_GE(moved[i], kin.lower[i]) << robot->model.name << " frame " << c << " joint " << i;
        ASSERT_LE(moved[i], kin.upper[i]) << robot->model.name << " frame " << c << " joint " << i;
      }
      double residual = (h1 - h0).norm();
      for (int k = 0; k < report.steps; ++k) {
        const JointStep& joint = report.joints[k];
        capped = capped || joint.capped;
        clamped = clamped || joint.clamped;
        EXPECT_EQ(joint.applied_rad, moved[joint.joint] - q[joint.joint]);
        // With K ≤ 1 the cap only shortens a rotation towards h_t: the residual never grows
        // while no joint is clamped.
        if (clamped || settings.gain > 1) continue;
        EXPECT_LE(joint.residual_after_m, residual + 1e-12) << "frame " << c;
        residual = joint.residual_after_m;
      }
      capped_frames += capped;
      clamped_frames += clamped;
    }
    RecordProperty(robot->model.name + "_capped_frames", capped_frames);
    RecordProperty(robot->model.name + "_clamped_frames", clamped_frames);
    EXPECT_GT(capped_frames, frames / 10) << robot->model.name;
    EXPECT_GT(clamped_frames, frames / 100) << robot->model.name;
  }
}

}  // namespace
}  // namespace hg
