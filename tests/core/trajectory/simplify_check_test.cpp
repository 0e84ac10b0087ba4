// Simplification (RDP in joint and TCP space, checked by brute force against the dense path)
// and the waypoint checks (joint limits, singularity, timing), listed by waypoint.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "core/common/error.hpp"
#include "core/trajectory/retime.hpp"
#include "core/trajectory/simplify.hpp"
#include "core/trajectory/trajectory_check.hpp"
#include "tests/core/trajectory/trajectory_fixtures.hpp"
#include "tests/support/error_text.hpp"

namespace hg {
namespace {

using ::testing::HasSubstr;

const KinematicModel& kr5() { return test::kr5().kinematics; }

/// Distance from p to the segment [a, b].
double toSegment(const Eigen::VectorXd& p, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const Eigen::VectorXd ab = b - a;
  const double u =
      ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (p - a - u * ab).norm();
}

TEST(Simplify, JointSpaceKeepsEveryDroppedWaypointWithinTheTolerance) {
  std::mt19937 rng(61);
  for (int c = 0; c < test::caseCount(10); ++c) {
    const Trajectory t = test::recordedLikeTrajectory(kr5(), rng, 300 + 50 * c);
    SimplifySettings settings;
    settings.tolerance = 0.005 * (1 + c);
    ASSERT_EQ(test::errorText(validateSimplify(t, settings, nullptr)), "");
    const SimplifyResult result = simplifyTrajectory(t, settings);
    ASSERT_GE(result.kept.size(), 2u);
    EXPECT_EQ(result.kept.front(), 0);
    EXPECT_EQ(result.kept.back(), static_cast<int>(t.size()) - 1);
    EXPECT_LT(result.kept.size(), t.size() / 3);  // a smooth path simplifies well
    double worst = 0.0;
    for (std::size_t k = 0; k + 1 < result.kept.size(); ++k)
      for (int i = result.kept[k] + 1; i < result.kept[k + 1]; ++i)
        worst = std::max(worst, toSegment(t.waypoints[i].q, t.waypoints[result.kept[k]].q,
                                          t.waypoints[result.kept[k + 1]].q));
    EXPECT_LE(worst, settings.tolerance);
    EXPECT_NEAR(result.max_deviation, worst, 1e-15);
    const Trajectory simplified = keepWaypoints(t, result.kept);
    EXPECT_TRUE(validateTrajectory(simplified).empty());
    EXPECT_EQ(simplified.waypoints[1].t_s, t.waypoints[result.kept[1]].t_s);
  }
}

TEST(Simplify, CollinearWaypointsAllGo) {
  Trajectory t = test::pickAndPlace();
  t.waypoints.resize(2);
  for (int i = 1; i < 10; ++i)
    t.waypoints.insert(t.waypoints.end() - 1,
                       {0.1 * i * t.waypoints.back().t_s,
                        t.waypoints[0].q + 0.1 * i * (t.waypoints.back().q - t.waypoints[0].q),
                        {}});
  ASSERT_EQ(t.size(), 11u);
  EXPECT_EQ(simplifyTrajectory(t, {SimplifySpace::Joint, 1e-9, 32}).kept,
            (std::vector<int>{0, 10}));
}

TEST(Simplify, TcpSpaceKeepsEveryDroppedWaypointNearTheTipPath) {
  std::mt19937 rng(62);
  KinematicData data(kr5());
  const auto tip = [&](const Eigen::VectorXd& q) -> Eigen::Vector3d {
    forwardKinematics(kr5(), data, q);
    return data.T_base_link[kr5().tip_frame].translation();
  };
  for (int c = 0; c < test::caseCount(4); ++c) {
    const Trajectory t = test::recordedLikeTrajectory(kr5(), rng, 200);
    SimplifySettings settings;
    settings.space = SimplifySpace::Tcp;
    settings.tolerance = 0.002 + 0.003 * c;  // 2 … 11 mm
    EXPECT_THAT(test::errorText(validateSimplify(t, settings, nullptr)),
                HasSubstr("needs the robot model"));
    const SimplifyResult result = simplifyTrajectory(t, settings, &kr5());
    EXPECT_LT(result.kept.size(), t.size() / 3);
    // Brute force: each dropped waypoint's tip against 2000 points of the tip curve its chord
    // traces (the simplifier uses 32-point polylines; the curve differs from them by < 0.1 mm).
    for (std::size_t k = 0; k + 1 < result.kept.size(); ++k) {
      const Eigen::VectorXd& a = t.waypoints[result.kept[k]].q;
      const Eigen::VectorXd& b = t.waypoints[result.kept[k + 1]].q;
      std::vector<Eigen::Vector3d> curve;
      for (int s = 0; s <= 2000; ++s) curve.push_back(tip(a + (s / 2000.0) * (b - a)));
      for (int i = result.kept[k] + 1; i < result.kept[k + 1]; ++i) {
        const Eigen::Vector3d p = tip(t.waypoints[i].q);
        double best = INFINITY;
        for (const auto& point : curve) best = std::min(best, (point - p).norm());
        EXPECT_LE(best, settings.tolerance + 1e-4) << "case " << c << " waypoint " << i;
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------

TEST(TrimIdleEnds, CutsTheStandingStillAtBothEndsAndKeepsTheMotion) {
  // 1.5 s still (with jitter under the tolerance), the pick-and-place motion, 0.8 s still.
  const Trajectory motion = test::pickAndPlace();
  std::mt19937 rng(62);
  std::uniform_real_distribution<double> jitter(-4e-5, 4e-5);
  Trajectory t;
  t.metadata = motion.metadata;
  const double t_start = 3.0;
  const auto still = [&](const Eigen::VectorXd& q, double from, int count) {
    for (int i = 0; i < count; ++i) {
      Eigen::VectorXd noisy = q;
      for (int a = 0; a < noisy.size(); ++a) noisy[a] += jitter(rng);
      t.waypoints.push_back({from + 0.02 * i, noisy, {}});
    }
  };
  still(motion.waypoints.front().q, t_start, 76);  // 3.00 … 4.50 s
  const double motion_start = t_start + 1.5;       // the last still one, where it starts off
  for (std::size_t i = 1; i < motion.size(); ++i)
    t.waypoints.push_back({motion_start + motion.waypoints[i].t_s - motion.waypoints[0].t_s,
                           motion.waypoints[i].q,
                           {}});
  const double motion_end = t.waypoints.back().t_s;
  still(motion.waypoints.back().q, motion_end + 0.02, 40);  // 0.8 s after the motion
  ASSERT_TRUE(validateTrajectory(t).empty());
  const std::size_t before = t.size();

  const IdleTrim trim = trimIdleEnds(t, 1e-4);
  EXPECT_EQ(trim.front_waypoints, 75);  // all but the still one the motion leaves from
  EXPECT_NEAR(trim.front_s, 1.5, 1e-9);
  // The motion's last waypoint stays; the 40 still ones after it (within the jitter) go.
  EXPECT_EQ(trim.back_waypoints, 40);
  EXPECT_NEAR(trim.back_s, 0.8, 1e-9);
  EXPECT_EQ(t.size(), before - 115);
  EXPECT_EQ(t.waypoints.front().t_s, t_start);  // the trajectory still starts at its start time
  EXPECT_NEAR(t.waypoints[1].t_s - t.waypoints[0].t_s,
              motion.waypoints[1].t_s - motion.waypoints[0].t_s, 1e-9);
  EXPECT_EQ(t.waypoints.back().q, motion.waypoints.back().q);
  EXPECT_TRUE(validateTrajectory(t).empty());

  t.waypoints.clear();  // standing still all along: nothing to tell the ends from
  still(motion.waypoints.front().q, 0.0, 10);
  EXPECT_FALSE(trimIdleEnds(t).any());
  EXPECT_EQ(t.size(), 10u);
}

TEST(Checks, ListLimitViolationsAndSingularitiesByWaypoint) {
  Trajectory t = test::pickAndPlace();
  t.waypoints[2].q[1] = 1.5;   // A2 above +65°
  t.waypoints[4].q[0] = -3.0;  // A1 below −155°
  t.waypoints[6].q[4] = 0.0;   // A5 = 0: the wrist singularity
  const CheckResult result = checkTrajectory(t, kr5());
  ASSERT_EQ(result.issues.size(), 3u);
  EXPECT_EQ(result.issues[0].waypoint, 2);
  EXPECT_EQ(result.issues[0].kind, IssueKind::AboveUpperLimit);
  EXPECT_EQ(result.issues[0].joint, 1);
  EXPECT_EQ(result.issues[0].message,
            "waypoint 2: joint_a2 = 1.5 rad is above the upper limit 1.13446");
  EXPECT_EQ(result.issues[1].waypoint, 4);
  EXPECT_EQ(result.issues[1].kind, IssueKind::BelowLowerLimit);
  EXPECT_EQ(result.issues[2].waypoint, 6);
  EXPECT_EQ(result.issues[2].kind, IssueKind::NearSingularity);
  EXPECT_LT(result.issues[2].value, 1e-9);
  EXPECT_THAT(result.issues[2].message, HasSubstr("waypoint 6: near a singularity"));
  EXPECT_EQ(result.min_singular_waypoint, 6);
  EXPECT_EQ(result.count(IssueKind::NearSingularity), 1);
}

TEST(Checks, SingularValueFallsTowardsTheWristSingularity) {
  Trajectory t = test::pickAndPlace();
  t.waypoints.resize(4);
  const double a5[] = {0.5, 0.1, 0.01, 0.0};
  for (int i = 0; i < 4; ++i) t.waypoints[i].q[4] = a5[i];
  CheckSettings settings;
  settings.singular_value_threshold = 0.0;
  const CheckResult result = checkTrajectory(t, kr5(), settings);
  EXPECT_TRUE(result.issues.empty());
  EXPECT_EQ(result.min_singular_waypoint, 3);
  // The default threshold flags a wrist within a few degrees of A5 = 0.
  const CheckResult flagged = checkTrajectory(t, kr5());
  std::vector<int> waypoints;
  for (const auto& issue : flagged.issues) waypoints.push_back(issue.waypoint);
  EXPECT_EQ(waypoints, (std::vector<int>{2, 3}));
}

TEST(Checks, FlagSegmentsTooFastForTheLimits) {
  Trajectory t = test::pickAndPlace();
  t.waypoints[5].t_s = 4.05;  // 0.05 s for waypoint 4 → 5
  const MotionLimits limits = MotionLimits::fromModel(kr5(), MotionSettings{});
  const CheckResult result = checkTrajectory(t, kr5(), {}, &limits);
  ASSERT_GE(result.count(IssueKind::TooFast), 1);
  const auto it = std::find_if(result.issues.begin(), result.issues.end(),
                               [](const WaypointIssue& i) { return i.kind == IssueKind::TooFast; });
  EXPECT_THAT(it->message, HasSubstr("the segment to waypoint"));
  EXPECT_GT(it->value, 1.0);
  // After retiming nothing is too fast.
  const RetimeResult retimed = retimeTrajectory(t, limits);
  const Trajectory fixed = applyTimes(t, retimed.times, Interpolation::Pchip);
  EXPECT_EQ(checkTrajectory(fixed, kr5(), {}, &limits).count(IssueKind::TooFast), 0);
}

TEST(Checks, RefuseAnotherRobotsTrajectory) {
  const Trajectory t = test::pickAndPlace();
  EXPECT_THAT(test::errorText(compareJoints(t, test::sevenDof().kinematics)),
              HasSubstr("the trajectory has 6 joints, robot"));
  Trajectory renamed = t;
  renamed.metadata.joint_names[3] = "wrist";
  EXPECT_THAT(test::errorText(compareJoints(renamed, kr5())),
              HasSubstr("joint 3 is 'wrist' in the trajectory but 'joint_a4' in robot"));
  EXPECT_THROW(checkTrajectory(renamed, kr5()), LoadError);
}

}  // namespace
}  // namespace hg
