#pragma once
/// Trajectory editing as undoable commands, shaped for QUndoStack (apply = redo) but plain C++:
/// the core and the CLI use TrajectoryHistory, the app wraps each command in a QUndoCommand.
///
/// Contract of every command: validate() says whether it can apply to a trajectory (without
/// touching it) and why not; apply() requires validate() to succeed and records what undo() needs;
/// undo() restores the trajectory bitwise (it copies the old values back, it never recomputes
/// them), and apply() after undo() gives the same result again. Edited waypoints lose their
/// measured joints (they no longer describe what the robot did); metadata is never changed.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/common/result.hpp"
#include "core/kinematics/kinematic_model.hpp"
#include "core/motion/motion_types.hpp"
#include "core/trajectory/retime.hpp"
#include "core/trajectory/simplify.hpp"
#include "core/trajectory/trajectory.hpp"

namespace hg {

class TrajectoryCommand {
 public:
  virtual ~TrajectoryCommand() = default;
  /// Success when apply() may run on `trajectory`; otherwise why not.
  virtual Result<void> validate(const Trajectory& trajectory) const = 0;
  /// Performs the edit (precondition: validate() succeeds).
  virtual void apply(Trajectory& trajectory) = 0;
  /// Reverts the last apply() on the trajectory it was applied to.
  virtual void undo(Trajectory& trajectory) = 0;
  /// One line for the Edit menu, e.g. "Delete 3 waypoints".
  virtual std::string description() const = 0;
};

/// Deletes `count` waypoints from `first` on (at least one waypoint stays). Times are kept.
class DeleteWaypointsCommand final : public TrajectoryCommand {
 public:
  DeleteWaypointsCommand(int first, int count);
  Result<void> validate(const Trajectory& trajectory) const override;
  void apply(Trajectory& trajectory) override;
  void undo(Trajectory& trajectory) override;
  std::string description() const override;

 private:
  int m_first, m_count;
  std::vector<Waypoint> m_removed;
};

/// Inserts a waypoint before `index` (size(): append); its time must lie strictly between its
/// neighbours' times.
class InsertWaypointCommand final : public TrajectoryCommand {
 public:
  InsertWaypointCommand(int index, Waypoint waypoint);
  Result<void> validate(const Trajectory& trajectory) const override;
  void apply(Trajectory& trajectory) override;
  void undo(Trajectory& trajectory) override;
  std::string description() const override;

 private:
  int m_index;
  Waypoint m_waypoint;
};

/// Moves `count` waypoints from `first` on in joint space by `offset` (rad per joint).
class MoveWaypointsCommand final : public TrajectoryCommand {
 public:
  MoveWaypointsCommand(int first, int count, Eigen::VectorXd offset);
  Result<void> validate(const Trajectory& trajectory) const override;
  void apply(Trajectory& trajectory) override;
  void undo(Trajectory& trajectory) override;
  std::string description() const override;

 private:
  int m_first, m_count;
  Eigen::VectorXd m_offset;
  std::vector<Waypoint> m_before;
};

/// Sets one waypoint's commanded joints.
class SetWaypointJointsCommand final : public TrajectoryCommand {
 public:
  SetWaypointJointsCommand(int index, Eigen::VectorXd q);
  Result<void> validate(const Trajectory& trajectory) const override;
  void apply(Trajectory& trajectory) override;
  void undo(Trajectory& trajectory) override;
  std::string description() const override;

 private:
  int m_index;
  Eigen::VectorXd m_q;
  Waypoint m_before;
};

/// Base of the commands that rewrite the whole waypoint list: apply() keeps a copy of the
/// waypoints and the interpolation, undo() puts them back.
class WholeTrajectoryCommand : public TrajectoryCommand {
 public:
  void apply(Trajectory& trajectory) final;
  void undo(Trajectory& trajectory) final;

 protected:
  /// The edit itself (precondition: validate() succeeds).
  virtual void transform(Trajectory& trajectory) = 0;

 private:
  std::vector<Waypoint> m_before;
  Interpolation m_before_interpolation = Interpolation::Pchip;
};

/// Stretches the segment from waypoint `first` to `last` to `duration_s` (its inner waypoints
/// keep their share of it); later waypoints shift by the change.
class RetimeSegmentCommand final : public WholeTrajectoryCommand {
 public:
  RetimeSegmentCommand(int first, int last, double duration_s);
  Result<void> validate(const Trajectory& trajectory) const override;
  std::string description() const override;

 protected:
  void transform(Trajectory& trajectory) override;

 private:
  std::optional<std::vector<double>> newTimes(const Trajectory& trajectory) const;
  int m_first, m_last;
  double m_duration_s;
};

/// Keeps waypoints first … last; with shift_to_zero the first kept one moves to t = 0.
class TrimCommand final : public WholeTrajectoryCommand {
 public:
  TrimCommand(int first, int last, bool shift_to_zero = true);
  Result<void> validate(const Trajectory& trajectory) const override;
  std::string description() const override;

 protected:
  void transform(Trajectory& trajectory) override;

 private:
  int m_first, m_last;
  bool m_shift;
};

/// Splits at waypoint `index` (0 < index < size − 1): the trajectory keeps 0 … index, tail()
/// holds index … end (the split waypoint is in both) starting at t = 0.
class SplitCommand final : public WholeTrajectoryCommand {
 public:
  explicit SplitCommand(int index);
  Result<void> validate(const Trajectory& trajectory) const override;
  std::string description() const override;
  /// The part cut off by the last apply() (metadata copied from the original).
  const Trajectory& tail() const { return m_tail; }

 protected:
  void transform(Trajectory& trajectory) override;

 private:
  int m_index;
  Trajectory m_tail;
};

/// Appends `other` (same joints), its first waypoint gap_s (> 0) after the current last one.
class MergeCommand final : public WholeTrajectoryCommand {
 public:
  MergeCommand(Trajectory other, double gap_s);
  Result<void> validate(const Trajectory& trajectory) const override;
  std::string description() const override;

 protected:
  void transform(Trajectory& trajectory) override;

 private:
  Trajectory m_other;
  double m_gap_s;
};

/// Reverses the waypoint order; the segment durations are mirrored (the time law runs backwards).
class ReverseCommand final : public WholeTrajectoryCommand {
 public:
  Result<void> validate(const Trajectory& trajectory) const override;
  std::string description() const override;

 protected:
  void transform(Trajectory& trajectory) override;
};

/// Drops waypoints with simplifyTrajectory() (RDP within the tolerance). `model` is needed for
/// TCP space and must outlive the command.
class SimplifyCommand final : public WholeTrajectoryCommand {
 public:
  SimplifyCommand(const SimplifySettings& settings, const KinematicModel* model = nullptr);
  Result<void> validate(const Trajectory& trajectory) const override;
  std::string description() const override;
  /// The last apply()'s result (kept indices, deviation).
  const SimplifyResult& result() const { return m_result; }

 protected:
  void transform(Trajectory& trajectory) override;

 private:
  SimplifySettings m_settings;
  const KinematicModel* m_model;
  SimplifyResult m_result;
};

/// Jerk-minimising smoothing of the joints (smoothJoints()); the ends stay where they are.
class SmoothCommand final : public WholeTrajectoryCommand {
 public:
  explicit SmoothCommand(const SmoothSettings& settings);
  Result<void> validate(const Trajectory& trajectory) const override;
  std::string description() const override;

 protected:
  void transform(Trajectory& trajectory) override;

 private:
  SmoothSettings m_settings;
};

/// Retimes the whole trajectory (retimeTrajectory()) and sets its interpolation.
class RetimeCommand final : public WholeTrajectoryCommand {
 public:
  RetimeCommand(const MotionLimits& limits, const RetimeSettings& settings);
  Result<void> validate(const Trajectory& trajectory) const override;
  std::string description() const override;
  /// The last apply()'s result.
  const RetimeResult& result() const { return m_result; }

 protected:
  void transform(Trajectory& trajectory) override;

 private:
  MotionLimits m_limits;
  RetimeSettings m_settings;
  RetimeResult m_result;
};

/// An undo history of commands on one trajectory (QUndoStack's semantics: pushing after undo
/// discards the redo branch). Not thread-safe.
class TrajectoryHistory {
 public:
  /// Validates and applies `command` (success: applied and kept), or why it cannot apply.
  Result<void> push(Trajectory& trajectory, std::unique_ptr<TrajectoryCommand> command);
  /// Undoes the newest applied command; false when there is none.
  bool undo(Trajectory& trajectory);
  /// Re-applies the next undone command; false when there is none.
  bool redo(Trajectory& trajectory);
  bool canUndo() const { return m_index > 0; }
  bool canRedo() const { return m_index < m_commands.size(); }
  std::string undoText() const;  ///< description of what undo() would revert ("" if nothing)
  std::string redoText() const;  ///< description of what redo() would apply ("" if nothing)
  std::size_t count() const { return m_commands.size(); }
  std::size_t index() const { return m_index; }  ///< commands currently applied
  /// Marks the current state as saved; isClean() is true while the history is back at it.
  void setClean() { m_clean = m_index; }
  bool isClean() const { return m_clean == m_index; }
  void clear();

 private:
  std::vector<std::unique_ptr<TrajectoryCommand>> m_commands;
  std::size_t m_index = 0;
  std::size_t m_clean = 0;
};

}  // namespace hg
