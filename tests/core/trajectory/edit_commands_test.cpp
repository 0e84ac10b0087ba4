// Undoable edit commands: random edit sequences undone give back the original bitwise (and
// redone give back the edited state), each command does what it says, and validation refuses
// what it cannot do with a message.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "core/trajectory/edit_commands.hpp"
#include "core/trajectory/interpolation.hpp"
#include "tests/core/trajectory/trajectory_fixtures.hpp"
#include "tests/support/error_text.hpp"

namespace hg {
namespace {

using ::testing::HasSubstr;

const KinematicModel& kr5() { return test::kr5().kinematics; }

MotionLimits kr5Limits() { return MotionLimits::fromModel(kr5(), MotionSettings{}); }

/// A random command with mostly valid, sometimes invalid parameters.
std::unique_ptr<TrajectoryCommand> randomCommand(const Trajectory& t, std::mt19937& rng) {
  const int n = static_cast<int>(t.size());
  const auto index = [&](int lo, int hi) {  // inclusive, tolerates hi < lo
    return std::uniform_int_distribution<int>(lo, std::max(lo, hi))(rng);
  };
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  switch (index(0, 11)) {
    case 0: {
      const int first = index(0, n - 1);
      return std::make_unique<DeleteWaypointsCommand>(first, index(1, std::min(4, n - first)));
    }
    case 1: {
      const int at = index(0, n);
      const double lo = at > 0 ? t.waypoints[at - 1].t_s : 0.0;
      const double hi = at < n ? t.waypoints[at].t_s : lo + 1.0;
      Waypoint w{lo + (hi - lo) * (0.1 + 0.8 * unit(rng)), test::randomJoints(kr5(), rng), {}};
      return std::make_unique<InsertWaypointCommand>(at, w);
    }
    case 2: {
      const int first = index(0, n - 1);
      Eigen::VectorXd offset = Eigen::VectorXd::Random(t.dof()) * 0.1;
      return std::make_unique<MoveWaypointsCommand>(first, index(1, n - first), offset);
    }
    case 3:
      return std::make_unique<SetWaypointJointsCommand>(index(0, n - 1),
                                                        test::randomJoints(kr5(), rng));
    case 4: {
      const int first = index(0, n - 2);
      return std::make_unique<RetimeSegmentCommand>(first, index(first + 1, n - 1),
                                                    0.05 + 3.0 * unit(rng));
    }
    case 5: {
      const int first = index(0, n / 3);
      return std::make_unique<TrimCommand>(first, index(first, n - 1), unit(rng) < 0.5);
    }
    case 6:
      return std::make_unique<SplitCommand>(index(1, n - 2));
    case 7: {
      std::mt19937 other_rng(rng());
      return std::make_unique<MergeCommand>(test::randomTrajectory(kr5(), other_rng, index(1, 8)),
                                            0.1 + unit(rng));
    }
    case 8:
      return std::make_unique<ReverseCommand>();
    case 9: {
      SimplifySettings settings;
      settings.space = unit(rng) < 0.5 ? SimplifySpace::Joint : SimplifySpace::Tcp;
      settings.tolerance = settings.space == SimplifySpace::Joint ? 0.3 : 0.05;
      settings.tcp_curve_samples = 8;
      return std::make_unique<SimplifyCommand>(settings, &kr5());
    }
    case 10: {
      SmoothSettings settings;
      settings.strength = 0.5 + 20.0 * unit(rng);
      settings.lower = kr5().lower;
      settings.upper = kr5().upper;
      return std::make_unique<SmoothCommand>(settings);
    }
    default: {
      RetimeSettings settings;
      settings.speed_percent = 10.0 + 90.0 * unit(rng);
      settings.interpolation =
          unit(rng) < 0.5 ? Interpolation::Pchip : Interpolation::StopAtWaypoints;
      return std::make_unique<RetimeCommand>(kr5Limits(), settings);
    }
  }
}

TEST(EditCommands, RandomSequencesUndoToTheOriginalBitwise) {
  std::mt19937 rng(41);
  int applied = 0, refused = 0;
  for (int c = 0; c < test::caseCount(40); ++c) {
    const Trajectory original = test::randomTrajectory(kr5(), rng, 5 + c % 30);
    Trajectory t = original;
    TrajectoryHistory history;
    std::vector<Trajectory> states{t};
    for (int e = 0; e < 25; ++e) {
      auto command = randomCommand(t, rng);
      const std::string description = command->description();
      EXPECT_FALSE(description.empty());
      const Trajectory before = t;
      const std::string problem = test::errorText(history.push(t, std::move(command)));
      if (!problem.empty()) {
        ++refused;
        ASSERT_TRUE(t == before) << "a refused command changed the trajectory: " << problem;
        continue;
      }
      ++applied;
      ASSERT_TRUE(validateTrajectory(t).empty())
          << description << ": " << describe(validateTrajectory(t).front());
      ASSERT_EQ(history.undoText(), description);
      states.push_back(t);
    }
    const Trajectory edited = t;
    // Undo step by step: every intermediate state comes back exactly.
    for (std::size_t k = states.size() - 1; k > 0; --k) {
      ASSERT_TRUE(history.undo(t));
      ASSERT_TRUE(t == states[k - 1]) << "case " << c << " undo to state " << k - 1;
    }
    EXPECT_FALSE(history.undo(t));
    ASSERT_TRUE(t == original) << "case " << c;
    // Redo all: the edited state comes back exactly.
    while (history.redo(t)) {
    }
    ASSERT_TRUE(t == edited) << "case " << c;
  }
  EXPECT_GT(applied, 10 * test::caseCount(40));
  EXPECT_GT(refused, 0);
}

TEST(EditCommands, HistoryDropsTheRedoBranchAndTracksTheCleanState) {
  Trajectory t = test::pickAndPlace();
  TrajectoryHistory history;
  history.setClean();
  EXPECT_TRUE(test::errorText(history.push(t, std::make_unique<ReverseCommand>())).empty());
  EXPECT_FALSE(history.isClean());
  EXPECT_TRUE(
      test::errorText(history.push(t, std::make_unique<DeleteWaypointsCommand>(2, 3))).empty());
  EXPECT_EQ(history.undoText(), "Delete 3 waypoints");
  history.undo(t);
  EXPECT_EQ(history.redoText(), "Delete 3 waypoints");
  history.undo(t);
  EXPECT_TRUE(history.isClean());
  history.redo(t);
  EXPECT_TRUE(
      test::errorText(history.push(t, std::make_unique<DeleteWaypointsCommand>(0, 1))).empty());
  EXPECT_FALSE(history.canRedo());
  EXPECT_EQ(history.count(), 2u);
  EXPECT_EQ(t.size(), 7u);
  EXPECT_EQ(test::errorText(history.push(t, nullptr)), "no command");
}

TEST(EditCommands, DeleteInsertMoveAndSetDoWhatTheySay) {
  Trajectory t = test::pickAndPlace();
  const Trajectory original = t;
  DeleteWaypointsCommand remove(2, 3);
  ASSERT_EQ(test::errorText(remove.validate(t)), "");
  remove.apply(t);
  ASSERT_EQ(t.size(), 5u);
  EXPECT_TRUE(t.waypoints[2] == original.waypoints[5]);
  EXPECT_EQ(test::errorText(DeleteWaypointsCommand(0, 5).validate(t)),
            "at least one waypoint must stay");
  EXPECT_EQ(test::errorText(DeleteWaypointsCommand(4, 2).validate(t)),
            "waypoints 4 … 5 lie outside 0 … 4");

  Waypoint w{1.5, original.waypoints[3].q, {}};
  InsertWaypointCommand insert(2, w);
  ASSERT_EQ(test::errorText(insert.validate(t)), "");
  insert.apply(t);
  EXPECT_TRUE(t.waypoints[2] == w);
  EXPECT_THAT(test::errorText(InsertWaypointCommand(2, {2.5, w.q, {}}).validate(t)),
              HasSubstr("does not come before waypoint 2"));
  EXPECT_THAT(
      test::errorText(InsertWaypointCommand(1, {1.5, Eigen::VectorXd::Zero(3), {}}).validate(t)),
      HasSubstr("q has 3 values, the trajectory has 6 joints"));

  Eigen::VectorXd offset = Eigen::VectorXd::Constant(6, 0.01);
  MoveWaypointsCommand move(0, 2, offset);
  move.apply(t);
  EXPECT_TRUE(t.waypoints[1].q.isApprox(original.waypoints[1].q + offset));
  EXPECT_TRUE(t.waypoints[2] == w);

  Trajectory m = original;
  SetWaypointJointsCommand set(3, Eigen::VectorXd::Zero(6));
  set.apply(m);
  EXPECT_EQ(m.waypoints[3].q, Eigen::VectorXd::Zero(6));
  EXPECT_EQ(m.waypoints[3].measured.size(), 0);  // edited: no longer what the robot did
  set.undo(m);
  EXPECT_TRUE(m == original);
}

TEST(EditCommands, RetimeSegmentStretchesItAndShiftsTheRest) {
  Trajectory t = test::pickAndPlace();  // times 0, 1, …, 6, 7.5
  RetimeSegmentCommand retime(1, 3, 4.0);
  ASSERT_EQ(test::errorText(retime.validate(t)), "");
  retime.apply(t);
  EXPECT_DOUBLE_EQ(t.waypoints[1].t_s, 1.0);
  EXPECT_DOUBLE_EQ(t.waypoints[2].t_s, 3.0);
  EXPECT_DOUBLE_EQ(t.waypoints[3].t_s, 5.0);
  EXPECT_DOUBLE_EQ(t.waypoints[4].t_s, 6.0);
  EXPECT_DOUBLE_EQ(t.waypoints[7].t_s, 9.5);
  EXPECT_THAT(test::errorText(RetimeSegmentCommand(3, 3, 1.0).validate(t)),
              HasSubstr("is not a range"));
  EXPECT_THAT(test::errorText(RetimeSegmentCommand(1, 3, 0.0).validate(t)),
              HasSubstr("must be positive"));
}

TEST(EditCommands, TrimSplitMergeAndReverse) {
  const Trajectory original = test::pickAndPlace();
  Trajectory t = original;
  TrimCommand trim(2, 5);
  trim.apply(t);
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(t.waypoints[0].t_s, 0.0);
  EXPECT_EQ(t.waypoints[3].t_s, 3.0);
  EXPECT_TRUE(t.waypoints[1].q == original.waypoints[3].q);

  t = original;
  SplitCommand split(3);
  ASSERT_EQ(test::errorText(split.validate(t)), "");
  split.apply(t);
  ASSERT_EQ(t.size(), 4u);
  ASSERT_EQ(split.tail().size(), 5u);
  EXPECT_TRUE(split.tail().waypoints[0].q == original.waypoints[3].q);
  EXPECT_EQ(split.tail().waypoints[0].t_s, 0.0);
  EXPECT_EQ(split.tail().waypoints[4].t_s, 4.5);
  EXPECT_THAT(test::errorText(SplitCommand(0).validate(original)),
              HasSubstr("must lie inside 1 … 6"));

  MergeCommand merge(split.tail(), 0.5);
  ASSERT_EQ(test::errorText(merge.validate(t)), "");
  merge.apply(t);
  ASSERT_EQ(t.size(), 9u);
  EXPECT_DOUBLE_EQ(t.waypoints[4].t_s, 3.5);
  EXPECT_DOUBLE_EQ(t.waypoints[8].t_s, 8.0);
  Trajectory other_joints = original;
  other_joints.metadata.joint_names[0] = "x";
  EXPECT_EQ(test::errorText(MergeCommand(other_joints, 1.0).validate(t)),
            "the appended trajectory has other joints");

  t = original;
  ReverseCommand reverse;
  reverse.apply(t);
  EXPECT_TRUE(t.waypoints[0].q == original.waypoints[7].q);
  EXPECT_TRUE(t.waypoints[7].q == original.waypoints[0].q);
  EXPECT_DOUBLE_EQ(t.waypoints[1].t_s, 1.5);  // the last segment (1.5 s) comes first
  EXPECT_DOUBLE_EQ(t.duration(), original.duration());
  // The reversed motion is the original run backwards.
  const TrajectoryInterpolant forward(original), backward(t);
  for (double s = 0.0; s <= 7.5; s += 0.1)
    EXPECT_TRUE(backward.positionAt(s).isApprox(forward.positionAt(7.5 - s), 1e-9)) << s;
}

TEST(EditCommands, SmoothLowersTheDiscreteJerkAndKeepsTheEnds) {
  std::mt19937 rng(42);
  Trajectory t = test::recordedLikeTrajectory(kr5(), rng, 200);
  std::normal_distribution<double> noise(0.0, 0.002);
  for (auto& w : t.waypoints)
    for (Eigen::Index j = 0; j < w.q.size(); ++j) w.q[j] += noise(rng);
  const auto jerkEnergy = [](const Trajectory& tr) {
    double sum = 0.0;
    for (std::size_t i = 0; i + 3 < tr.size(); ++i)
      sum += (tr.waypoints[i + 3].q - 3 * tr.waypoints[i + 2].q + 3 * tr.waypoints[i + 1].q -
              tr.waypoints[i].q)
                 .squaredNorm();
    return sum;
  };
  const Trajectory noisy = t;
  SmoothSettings settings;
  settings.strength = 50.0;
  SmoothCommand smooth(settings);
  ASSERT_EQ(test::errorText(smooth.validate(t)), "");
  smooth.apply(t);
  EXPECT_LT(jerkEnergy(t), 0.01 * jerkEnergy(noisy));
  EXPECT_TRUE(t.waypoints.front() == noisy.waypoints.front());
  EXPECT_TRUE(t.waypoints.back() == noisy.waypoints.back());
  double worst = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i)
    worst = std::max(worst, (t.waypoints[i].q - noisy.waypoints[i].q).cwiseAbs().maxCoeff());
  EXPECT_LT(worst, 0.02);  // smoothing, not reshaping
  EXPECT_THAT(test::errorText(SmoothCommand(SmoothSettings{0.0, {}, {}}).validate(t)),
              HasSubstr("must be positive"));
}

}  // namespace
}  // namespace hg
