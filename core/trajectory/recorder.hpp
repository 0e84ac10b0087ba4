#pragma once
/// Records a trajectory from the guidance and motion stream: the owner feeds samples (time,
/// commanded joints, measured joints), the recorder keeps those its mode selects, and autosaves
/// the recording in progress to an append-only journal (trajectory_io.hpp) so that a crash loses
/// at most autosave_interval_s of it (≤ 1 s). loadTrajectory() recovers a journal.
///
/// Modes: Time keeps a sample every period_s (with `steady`, exactly on the grid k · period_s,
/// interpolated linearly between the two stream samples around each grid time, so a 62 Hz
/// poll still records at a steady 50 Hz); JointDistance whenever some joint has moved
/// joint_step_rad since the last kept sample (∞-norm); TcpDistance whenever the tip (forward
/// kinematics of the model's chain tip) has travelled tcp_step_m in a straight line. The first
/// sample is always kept, and finish() keeps the last one, so the recording spans the whole stream.
///
/// Threading: not thread-safe; call everything from one thread. addSample() may write to disk
/// (once per autosave interval), so feed it from the GUI/session thread that polls
/// RobotLink::latestState(), never from a link's cycle thread.

#include <filesystem>
#include <memory>
#include <string>

#include "core/common/result.hpp"
#include "core/kinematics/kinematic_model.hpp"
#include "core/link/robot_link.hpp"
#include "core/trajectory/trajectory.hpp"

namespace hg {

enum class RecordingMode { Time, JointDistance, TcpDistance };

struct RecorderSettings {
  RecordingMode mode = RecordingMode::Time;
  double period_s = 0.05;               ///< Time mode: one waypoint per period
  bool steady = false;                  ///< Time mode: waypoints on the period's grid
  double joint_step_rad = 0.01;         ///< JointDistance mode: ∞-norm joint travel per waypoint
  double tcp_step_m = 0.005;            ///< TcpDistance mode: tip travel per waypoint (5 mm)
  std::string name;                     ///< the recording's free-text name
  std::filesystem::path autosave_file;  ///< journal path; empty: no autosave
  double autosave_interval_s = 0.5;     ///< of stream time between journal writes, (0, 1]
  bool sync_to_disk = true;             ///< fdatasync after each write (survives an OS crash too)
};

/// Success when usable; otherwise the Error names the field and the value that are wrong.
Result<void> validateRecorderSettings(const RecorderSettings& settings);

enum class RecordStatus {
  Recorded,       ///< kept as a waypoint
  Skipped,        ///< not due yet in this mode (remembered as the possible last sample)
  Rejected,       ///< wrong size, not finite, or time not after the previous sample
  AutosaveFailed  ///< kept in memory, but the journal could not be written (see autosaveError())
};

class TrajectoryRecorder {
 public:
  /// Creates the journal (when autosave_file is set) with the metadata. Throws LoadError on bad
  /// settings or when the journal cannot be created. The model must outlive the recorder.
  TrajectoryRecorder(const KinematicModel& model, const RecorderSettings& settings);
  ~TrajectoryRecorder();
  TrajectoryRecorder(const TrajectoryRecorder&) = delete;
  TrajectoryRecorder& operator=(const TrajectoryRecorder&) = delete;

  /// Offers one sample of the stream: time (any clock, s), commanded and measured joints (rad;
  /// measured may be empty). Times are stored relative to the first accepted sample.
  RecordStatus addSample(double t_s, const Eigen::VectorXd& commanded,
                         const Eigen::VectorXd& measured);
  /// addSample(state.stamp_s, state.commanded, state.position) for a link's state.
  RecordStatus addState(const RobotState& state);
  /// Writes pending journal records now. Returns false when the journal cannot be written.
  bool flush();
  /// Ends the recording: keeps the last sample if it was skipped, writes the journal's end record
  /// and returns the trajectory. Later samples are rejected.
  Trajectory finish();

  /// The waypoints so far.
  const Trajectory& trajectory() const;
  bool finished() const;
  /// Empty while the journal is healthy; otherwise the last system error.
  const std::string& autosaveError() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace hg
