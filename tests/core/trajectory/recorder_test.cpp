// TrajectoryRecorder: the three modes, sample rejection, the journal (autosave) and what a crash
// leaves: a child process records with autosave and is SIGKILLed; the parent recovers the journal.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <random>

#include "core/common/error.hpp"
#include "core/trajectory/recorder.hpp"
#include "core/trajectory/trajectory_io.hpp"
#include "tests/core/trajectory/trajectory_fixtures.hpp"

namespace hg {
namespace {

using ::testing::HasSubstr;

const KinematicModel& kr5() { return test::kr5().kinematics; }

/// A smooth stream: home pose plus slow sinusoids, commanded at time t.
Eigen::VectorXd streamJoints(double t) {
  Eigen::VectorXd q(6);
  q << 0.4 * std::sin(0.7 * t), -1.4 + 0.2 * std::sin(0.5 * t), 1.4 + 0.15 * std::cos(0.6 * t),
      0.3 * std::sin(0.9 * t), 1.2 + 0.2 * std::sin(0.4 * t), 0.5 * std::cos(0.8 * t);
  return q;
}

Eigen::VectorXd measuredJoints(double t) { return streamJoints(t - 0.02); }

/// Feeds 4 ms samples from t0 to t1 (stream time, both included).
void feed(TrajectoryRecorder& recorder, double t0, double t1) {
  const long steps = std::lround((t1 - t0) / 0.004);
  for (long k = 0; k <= steps; ++k) {
    const double t = t0 + static_cast<double>(k) * 0.004;
    recorder.addSample(t, streamJoints(t), measuredJoints(t));
  }
}

TEST(Recorder, TimeModeKeepsOneWaypointPerPeriod) {
  RecorderSettings settings;
  settings.mode = RecordingMode::Time;
  settings.period_s = 0.05;
  settings.name = "time mode";
  TrajectoryRecorder recorder(kr5(), settings);
  feed(recorder, 100.0, 102.0);
  const Trajectory t = recorder.finish();
  ASSERT_GE(t.size(), 40u);
  ASSERT_LE(t.size(), 42u);
  EXPECT_EQ(t.waypoints.front().t_s, 0.0);  // relative to the first sample
  for (std::size_t i = 1; i + 1 < t.size(); ++i) {
    const double gap = t.waypoints[i].t_s - t.waypoints[i - 1].t_s;
    EXPECT_GE(gap, 0.05 - 1e-9);
    EXPECT_LT(gap, 0.05 + 0.004 + 1e-9);
  }
  EXPECT_NEAR(t.waypoints.back().t_s, 2.0, 1e-9);  // finish() keeps the last sample
  EXPECT_EQ(t.metadata.name, "time mode");
  EXPECT_EQ(t.metadata.robot, kr5().robot_name);
  EXPECT_EQ(t.metadata.joint_names, kr5().joint_names);
  EXPECT_EQ(t.metadata.source, "recording");
  EXPECT_EQ(t.metadata.created_utc.size(), 20u);  // 2024-05-01T12:00:00Z
  for (const Waypoint& w : t.waypoints) {
    EXPECT_TRUE(w.q.isApprox(streamJoints(100.0 + w.t_s), 1e-9));
    EXPECT_TRUE(w.measured.isApprox(measuredJoints(100.0 + w.t_s), 1e-9));
  }
  EXPECT_TRUE(validateTrajectory(t).empty());
}

TEST(Recorder, SteadyTimeModeRecordsOnTheGridWhateverThePollsJitter) {
  // A GUI poll: samples 10 … 30 ms apart, as a 62 Hz timer on a busy machine delivers them.
  RecorderSettings settings;
  settings.period_s = 0.02;
  settings.steady = true;
  TrajectoryRecorder recorder(kr5(), settings);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> gap(0.010, 0.030);
  double t = 100.0;
  for (; t < 102.0; t += gap(rng)) recorder.addSample(t, streamJoints(t), measuredJoints(t));
  const double last = t;  // one more, off the grid
  recorder.addSample(last, streamJoints(last), measuredJoints(last));
  const Trajectory out = recorder.finish();
  ASSERT_GE(out.size(), 101u);
  for (std::size_t i = 0; i + 1 < out.size(); ++i) {
    const Waypoint& w = out.waypoints[i];
    EXPECT_NEAR(w.t_s, 0.02 * static_cast<double>(i), 1e-9) << i;
    // Linear interpolation of the smooth stream over ≤ 30 ms: |q''| ≤ 0.5 · 0.8² = 0.32 rad/s²
    // (A6), so the error is at most 0.32 · 0.03² / 8 = 3.6e-5 rad.
    EXPECT_LT((w.q - streamJoints(100.0 + w.t_s)).cwiseAbs().maxCoeff(), 3.6e-5) << i;
    EXPECT_LT((w.measured - measuredJoints(100.0 + w.t_s)).cwiseAbs().maxCoeff(), 3.6e-5) << i;
  }
  EXPECT_NEAR(out.waypoints.back().t_s, last - 100.0, 1e-9);  // finish() keeps the last sample
  EXPECT_TRUE(validateTrajectory(out).empty());
}

TEST(Recorder, JointDistanceModeKeepsAWaypointPerJointStep) {
  RecorderSettings settings;
  settings.mode = RecordingMode::JointDistance;
  settings.joint_step_rad = 0.02;
  TrajectoryRecorder recorder(kr5(), settings);
  feed(recorder, 0.0, 5.0);
  const Trajectory t = recorder.finish();
  ASSERT_GT(t.size(), 20u);
  for (std::size_t i = 1; i + 1 < t.size(); ++i) {
    const double step = (t.waypoints[i].q - t.waypoints[i - 1].q).cwiseAbs().maxCoeff();
    EXPECT_GE(step, 0.02);
    EXPECT_LT(step, 0.02 + 0.01);  // one 4 ms sample moves < 0.01 rad here
  }
}

TEST(Recorder, TcpDistanceModeKeepsAWaypointPerMillimetres) {
  RecorderSettings settings;
  settings.mode = RecordingMode::TcpDistance;
  settings.tcp_step_m = 0.01;
  TrajectoryRecorder recorder(kr5(), settings);
  feed(recorder, 0.0, 5.0);
  const Trajectory t = recorder.finish();
  ASSERT_GT(t.size(), 10u);
  KinematicData data(kr5());
  for (std::size_t i = 1; i + 1 < t.size(); ++i) {
    const double travel = (tipPose(kr5(), data, t.waypoints[i].q).translation() -
                           tipPose(kr5(), data, t.waypoints[i - 1].q).translation())
                              .norm();
    EXPECT_GE(travel, 0.01);
    EXPECT_LT(travel, 0.01 + 0.005);
  }
}

TEST(Recorder, RejectsBadSamplesAndBadSettings) {
  TrajectoryRecorder recorder(kr5(), {});
  EXPECT_EQ(recorder.addSample(1.0, streamJoints(1.0), {}), RecordStatus::Recorded);
  EXPECT_EQ(recorder.addSample(1.0, streamJoints(1.0), {}), RecordStatus::Rejected);  // same t
  EXPECT_EQ(recorder.addSample(0.5, streamJoints(1.0), {}), RecordStatus::Rejected);  // earlier
  Eigen::VectorXd nan = streamJoints(2.0);
  nan[3] = NAN;
  EXPECT_EQ(recorder.addSample(2.0, nan, {}), RecordStatus::Rejected);
  EXPECT_EQ(recorder.addSample(2.0, Eigen::VectorXd::Zero(5), {}), RecordStatus::Rejected);
  EXPECT_EQ(recorder.addSample(2.0, streamJoints(2.0), Eigen::VectorXd::Zero(3)),
            RecordStatus::Rejected);
  EXPECT_EQ(recorder.addSample(1.01, streamJoints(1.01), {}), RecordStatus::Skipped);
  EXPECT_EQ(recorder.addSample(2.0, streamJoints(2.0), {}), RecordStatus::Recorded);
  recorder.finish();
  EXPECT_EQ(recorder.addSample(3.0, streamJoints(3.0), {}), RecordStatus::Rejected);

  RecorderSettings bad;
  bad.period_s = 0.0;
  try {
    TrajectoryRecorder r(kr5(), bad);
    FAIL();
  } catch (const LoadError& e) {
    EXPECT_THAT(e.what(), HasSubstr("recorder settings: period_s = 0 must be positive"));
  }
  RecorderSettings unwritable;
  unwritable.autosave_file = "/nonexistent-dir/journal.jsonl";
  try {
    TrajectoryRecorder r(kr5(), unwritable);
    FAIL();
  } catch (const LoadError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("/nonexistent-dir/journal.jsonl: autosave: cannot create the journal"));
  }
}

TEST(Recorder, JournalRecoversTheFinishedRecordingBitwise) {
  RecorderSettings settings;
  settings.period_s = 0.02;
  settings.autosave_file = test::writeTemp("recorder/finished.jsonl", "");
  settings.name = "journal";
  TrajectoryRecorder recorder(kr5(), settings);
  feed(recorder, 3.0, 6.0);
  const Trajectory finished = recorder.finish();
  const JournalRecovery recovery = recoverJournal(settings.autosave_file);
  EXPECT_TRUE(recovery.complete);
  EXPECT_EQ(recovery.dropped_lines, 0);
  EXPECT_TRUE(recovery.trajectory == finished);
  EXPECT_TRUE(loadTrajectory(settings.autosave_file) == finished);
}

TEST(Recorder, JournalIsNeverOlderThanTheAutosaveInterval) {
  RecorderSettings settings;
  settings.period_s = 0.01;
  settings.autosave_interval_s = 0.5;
  settings.autosave_file = test::writeTemp("recorder/fresh.jsonl", "");
  TrajectoryRecorder recorder(kr5(), settings);
  for (double until = 0.3; until < 4.0; until += 0.37) {
    feed(recorder, until - 0.366, until);
    const JournalRecovery on_disk = recoverJournal(settings.autosave_file);
    EXPECT_FALSE(on_disk.complete);
    const double latest = recorder.trajectory().waypoints.back().t_s;
    const double saved = on_disk.trajectory.empty() ? 0.0 : on_disk.trajectory.waypoints.back().t_s;
    EXPECT_LE(latest - saved, settings.autosave_interval_s + settings.period_s) << until;
    for (std::size_t i = 0; i < on_disk.trajectory.size(); ++i)
      ASSERT_TRUE(on_disk.trajectory.waypoints[i] == recorder.trajectory().waypoints[i]);
  }
}

TEST(Recorder, TornLastLineIsDroppedOtherDamageIsAnError) {
  RecorderSettings settings;
  settings.period_s = 0.05;
  settings.autosave_file = test::writeTemp("recorder/torn.jsonl", "");
  TrajectoryRecorder recorder(kr5(), settings);
  feed(recorder, 0.0, 1.0);
  recorder.flush();
  const std::string text = test::readText(settings.autosave_file);
  const auto last_line = text.rfind('\n', text.size() - 2) + 1;
  const int complete_records = static_cast<int>(std::count(text.begin(), text.end(), '\n')) - 1;

  const JournalRecovery torn = parseJournal(text.substr(0, last_line + 30), "torn.jsonl");
  EXPECT_EQ(torn.dropped_lines, 1);
  EXPECT_EQ(static_cast<int>(torn.trajectory.size()), complete_records - 1);

  std::string damaged = text;
  damaged[text.find("\"q\"", text.find('\n', text.find('\n') + 1))] = '#';  // line 3
  try {
    parseJournal(damaged, "damaged.jsonl");
    FAIL();
  } catch (const LoadError& e) {
    EXPECT_THAT(e.what(), HasSubstr("damaged.jsonl:3: column "));
  }
  // A header whose "format" is not a string is refused as such (trajectory_fuzz found json's
  // type_error escaping here once: corpus/trajectory/journal_format_not_a_string).
  std::string odd_format = text;
  odd_format.replace(odd_format.find("\"handguide-trajectory-journal\""), 30, "[1,2]");
  try {
    parseJournal(odd_format, "odd.jsonl");
    FAIL();
  } catch (const LoadError& e) {
    EXPECT_STREQ(e.what(), "odd.jsonl:1: format: is not \"handguide-trajectory-journal\"");
  }
  // The checked-in journal of a crashed recording: its torn last line is dropped.
  const JournalRecovery fixture =
      recoverJournal(test::dataDir() / "trajectory/crashed_recording.jsonl");
  EXPECT_FALSE(fixture.complete);
  EXPECT_EQ(fixture.dropped_lines, 1);
  EXPECT_EQ(fixture.trajectory.size(), 3u);
  EXPECT_EQ(fixture.trajectory.metadata.name, "crashed");
}

/// Records in a child process with autosave; the child reports each recorded stream time through
/// a pipe. The parent kills it with SIGKILL once it got past `kill_after_s` and returns the last
/// time the child reported.
double recordAndKill(const std::filesystem::path& journal, double kill_after_s,
                     const RecorderSettings& base) {
  (void)kr5();  // load the model before forking, so the child starts recording at once
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) return -1.0;
  const pid_t child = ::fork();
  if (child == 0) {
    ::close(pipe_fds[0]);
    RecorderSettings settings = base;
    settings.autosave_file = journal;
    TrajectoryRecorder recorder(kr5(), settings);
    for (int k = 0;; ++k) {
      const double t = k * 0.004;
      if (recorder.addSample(t, streamJoints(t), measuredJoints(t)) == RecordStatus::Recorded) {
        if (::write(pipe_fds[1], &t, sizeof t) != sizeof t) ::_exit(3);
      }
      ::usleep(200);
    }
  }
  ::close(pipe_fds[1]);
  double last = -1.0, t = 0.0;
  while (::read(pipe_fds[0], &t, sizeof t) == sizeof t) {
    last = t;
    if (t >= kill_after_s) break;
  }
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ::close(pipe_fds[0]);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  return last;
}

TEST(Recorder, AKilledRecordingLeavesALoadableAutosave) {
  RecorderSettings settings;
  settings.mode = RecordingMode::Time;
  settings.period_s = 0.02;
  settings.autosave_interval_s = 0.5;
  settings.name = "killed";
  std::mt19937 rng(31);
  for (int run = 0; run < 3; ++run) {
    const auto journal = test::writeTemp("recorder/killed" + std::to_string(run) + ".jsonl", "");
    const double kill_after = std::uniform_real_distribution<double>(0.8, 2.0)(rng);
    const double last_reported = recordAndKill(journal, kill_after, settings);
    ASSERT_GE(last_reported, kill_after);
    const Trajectory recovered = loadTrajectory(journal);
    ASSERT_FALSE(recovered.empty());
    EXPECT_EQ(recovered.metadata.name, "killed");
    EXPECT_TRUE(validateTrajectory(recovered).empty());
    // A crash loses at most one second (here at most one autosave interval).
    EXPECT_GE(recovered.waypoints.back().t_s, last_reported - 1.0);
    EXPECT_GE(recovered.waypoints.back().t_s,
              last_reported - settings.autosave_interval_s - settings.period_s);
    for (const Waypoint& w : recovered.waypoints)
      ASSERT_TRUE(w.q.isApprox(streamJoints(w.t_s), 1e-12));
  }
}

}  // namespace
}  // namespace hg
