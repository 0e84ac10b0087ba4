#include "core/trajectory/edit_commands.hpp"

#include <cmath>
#include <limits>
#include <sstream>

namespace hg {
namespace {

std::string plural(int count, const char* noun) {
  return std::to_string(count) + " " + noun + (count == 1 ? "" : "s");
}

/// Ok when [first, first + count) is a non-empty range of the trajectory's waypoints.
Result<void> checkRange(const Trajectory& trajectory, int first, int count) {
  const int n = static_cast<int>(trajectory.size());
  if (count < 1) return invalid("the range is empty");
  if (first < 0 || first >= n || count > n - first)
    return invalid("waypoints " + std::to_string(first) + " … " +
                   std::to_string(first + count - 1) + " lie outside 0 … " + std::to_string(n - 1));
  return ok();
}

Result<void> checkJoints(const Trajectory& trajectory, const Eigen::VectorXd& q, const char* what) {
  if (q.size() != trajectory.dof())
    return invalid(std::string(what) + " has " + std::to_string(q.size()) +
                   " values, the trajectory has " + std::to_string(trajectory.dof()) + " joints");
  if (!q.allFinite()) return invalid(std::string(what) + " is not finite");
  return ok();
}

Result<void> checkStructure(const Trajectory& trajectory) {
  const auto problems = validateTrajectory(trajectory);
  if (!problems.empty()) return invalid(describe(problems.front()));
  return ok();
}

/// Ok when the times strictly increase (edits must keep that, also after rounding).
Result<void> checkTimes(const std::vector<double>& times) {
  for (std::size_t k = 0; k < times.size(); ++k) {
    if (!std::isfinite(times[k]) || times[k] < 0.0)
      return invalid("waypoint " + std::to_string(k) + " would get the time " +
                     std::to_string(times[k]));
    if (k > 0 && !(times[k] > times[k - 1]))
      return invalid("waypoints " + std::to_string(k - 1) + " and " + std::to_string(k) +
                     " would no longer be in time order");
  }
  return ok();
}

std::vector<double> timesOf(const Trajectory& trajectory) {
  std::vector<double> times;
  times.reserve(trajectory.size());
  for (const Waypoint& w : trajectory.waypoints) times.push_back(w.t_s);
  return times;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

DeleteWaypointsCommand::DeleteWaypointsCommand(int first, int count)
    : m_first(first), m_count(count) {}

Result<void> DeleteWaypointsCommand::validate(const Trajectory& trajectory) const {
  if (Result<void> problem = checkRange(trajectory, m_first, m_count); !problem) return problem;
  if (m_count >= static_cast<int>(trajectory.size()))
    return invalid("at least one waypoint must stay");
  return ok();
}

void DeleteWaypointsCommand::apply(Trajectory& trajectory) {
  const auto begin = trajectory.waypoints.begin() + m_first;
  m_removed.assign(begin, begin + m_count);
  trajectory.waypoints.erase(begin, begin + m_count);
}

void DeleteWaypointsCommand::undo(Trajectory& trajectory) {
  trajectory.waypoints.insert(trajectory.waypoints.begin() + m_first, m_removed.begin(),
                              m_removed.end());
}

std::string DeleteWaypointsCommand::description() const {
  return "Delete " + plural(m_count, "waypoint");
}

// ---------------------------------------------------------------------------------------------

InsertWaypointCommand::InsertWaypointCommand(int index, Waypoint waypoint)
    : m_index(index), m_waypoint(std::move(waypoint)) {}

Result<void> InsertWaypointCommand::validate(const Trajectory& trajectory) const {
  const int n = static_cast<int>(trajectory.size());
  if (m_index < 0 || m_index > n)
    return invalid("index " + std::to_string(m_index) + " lies outside 0 … " + std::to_string(n));
  if (Result<void> problem = checkJoints(trajectory, m_waypoint.q, "q"); !problem) return problem;
  if (m_waypoint.measured.size() != 0)
    if (Result<void> problem = checkJoints(trajectory, m_waypoint.measured, "measured"); !problem)
      return problem;
  const double t = m_waypoint.t_s;
  if (!std::isfinite(t) || t < 0.0)
    return invalid("time " + std::to_string(t) + " is not a time ≥ 0");
  if (m_index > 0 && !(t > trajectory.waypoints[m_index - 1].t_s))
    return invalid("time " + std::to_string(t) + " does not come after waypoint " +
                   std::to_string(m_index - 1));
  if (m_index < n && !(t < trajectory.waypoints[m_index].t_s))
    return invalid("time " + std::to_string(t) + " does not come before waypoint " +
                   std::to_string(m_index));
  return ok();
}

void InsertWaypointCommand::apply(Trajectory& trajectory) {
  trajectory.waypoints.insert(trajectory.waypoints.begin() + m_index, m_waypoint);
}

void InsertWaypointCommand::undo(Trajectory& trajectory) {
  trajectory.waypoints.erase(trajectory.waypoints.begin() + m_index);
}

std::string InsertWaypointCommand::description() const { return "Insert a waypoint"; }

// ---------------------------------------------------------------------------------------------

MoveWaypointsCommand::MoveWaypointsCommand(int first, int count, Eigen::VectorXd offset)
    : m_first(first), m_count(count), m_offset(std::move(offset)) {}

Result<void> MoveWaypointsCommand::validate(const Trajectory& trajectory) const {
  if (Result<void> problem = checkRange(trajectory, m_first, m_count); !problem) return problem;
  if (Result<void> problem = checkJoints(trajectory, m_offset, "the offset"); !problem)
    return problem;
  for (int k = m_first; k < m_first + m_count; ++k)
    if (!(trajectory.waypoints[k].q + m_offset).allFinite())
      return invalid("waypoint " + std::to_string(k) + " would not be finite");
  return ok();
}

void MoveWaypointsCommand::apply(Trajectory& trajectory) {
  const auto begin = trajectory.waypoints.begin() + m_first;
  m_before.assign(begin, begin + m_count);
  for (int k = m_first; k < m_first + m_count; ++k) {
    trajectory.waypoints[k].q += m_offset;
    trajectory.waypoints[k].measured.resize(0);
  }
}

void MoveWaypointsCommand::undo(Trajectory& trajectory) {
  std::copy(m_before.begin(), m_before.end(), trajectory.waypoints.begin() + m_first);
}

std::string MoveWaypointsCommand::description() const {
  return "Move " + plural(m_count, "waypoint");
}

// ---------------------------------------------------------------------------------------------

SetWaypointJointsCommand::SetWaypointJointsCommand(int index, Eigen::VectorXd q)
    : m_index(index), m_q(std::move(q)) {}

Result<void> SetWaypointJointsCommand::validate(const Trajectory& trajectory) const {
  if (Result<void> problem = checkRange(trajectory, m_index, 1); !problem) return problem;
  return checkJoints(trajectory, m_q, "q");
}

void SetWaypointJointsCommand::apply(Trajectory& trajectory) {
  Waypoint& w = trajectory.waypoints[m_index];
  m_before = w;
  w.q = m_q;
  w.measured.resize(0);
}

void SetWaypointJointsCommand::undo(Trajectory& trajectory) {
  trajectory.waypoints[m_index] = m_before;
}

std::string SetWaypointJointsCommand::description() const {
  return "Set the joints of waypoint " + std::to_string(m_index);
}

// ---------------------------------------------------------------------------------------------

void WholeTrajectoryCommand::apply(Trajectory& trajectory) {
  m_before = trajectory.waypoints;
  m_before_interpolation = trajectory.interpolation;
  transform(trajectory);
}

void WholeTrajectoryCommand::undo(Trajectory& trajectory) {
  trajectory.waypoints = m_before;
  trajectory.interpolation = m_before_interpolation;
}

// ---------------------------------------------------------------------------------------------

RetimeSegmentCommand::RetimeSegmentCommand(int first, int last, double duration_s)
    : m_first(first), m_last(last), m_duration_s(duration_s) {}

std::optional<std::vector<double>> RetimeSegmentCommand::newTimes(
    const Trajectory& trajectory) const {
  std::vector<double> times = timesOf(trajectory);
  const double start = times[m_first];
  const double old_duration = times[m_last] - start;
  const double scale = m_duration_s / old_duration;
  for (int k = m_first + 1; k < m_last; ++k) times[k] = start + (times[k] - start) * scale;
  const double end = start + m_duration_s;
  const double shift = end - times[m_last];
  times[m_last] = end;
  for (std::size_t k = static_cast<std::size_t>(m_last) + 1; k < times.size(); ++k)
    times[k] += shift;
  if (!checkTimes(times)) return std::nullopt;
  return times;
}

Result<void> RetimeSegmentCommand::validate(const Trajectory& trajectory) const {
  if (Result<void> problem = checkStructure(trajectory); !problem) return problem;
  const int n = static_cast<int>(trajectory.size());
  if (m_first < 0 || m_last >= n || m_first >= m_last)
    return invalid("segment " + std::to_string(m_first) + " … " + std::to_string(m_last) +
                   " is not a range of two or more waypoints within 0 … " + std::to_string(n - 1));
  if (!(m_duration_s > 0.0) || !std::isfinite(m_duration_s))
    return invalid("duration " + std::to_string(m_duration_s) + " s must be positive");
  if (!newTimes(trajectory))
    return invalid(
        "the new times would not increase strictly (duration too short for the rounding)");
  return ok();
}

void RetimeSegmentCommand::transform(Trajectory& trajectory) {
  const std::vector<double> times = *newTimes(trajectory);
  for (std::size_t k = 0; k < times.size(); ++k) trajectory.waypoints[k].t_s = times[k];
}

std::string RetimeSegmentCommand::description() const {
  std::ostringstream text;
  text << "Retime waypoints " << m_first << " … " << m_last << " to " << m_duration_s << " s";
  return text.str();
}

// ---------------------------------------------------------------------------------------------

TrimCommand::TrimCommand(int first, int last, bool shift_to_zero)
    : m_first(first), m_last(last), m_shift(shift_to_zero) {}

Result<void> TrimCommand::validate(const Trajectory& trajectory) const {
  if (Result<void> problem = checkRange(trajectory, m_first, m_last - m_first + 1); !problem)
    return problem;
  if (m_shift) {
    std::vector<double> times;
    for (int k = m_first; k <= m_last; ++k)
      times.push_back(trajectory.waypoints[k].t_s - trajectory.waypoints[m_first].t_s);
    return checkTimes(times);
  }
  return ok();
}

void TrimCommand::transform(Trajectory& trajectory) {
  std::vector<Waypoint> kept(trajectory.waypoints.begin() + m_first,
                             trajectory.waypoints.begin() + m_last + 1);
  if (m_shift) {
    const double start = kept.front().t_s;
    for (Waypoint& w : kept) w.t_s -= start;
  }
  trajectory.waypoints = std::move(kept);
}

std::string TrimCommand::description() const {
  return "Trim to waypoints " + std::to_string(m_first) + " … " + std::to_string(m_last);
}

// ---------------------------------------------------------------------------------------------

SplitCommand::SplitCommand(int index) : m_index(index) {}

Result<void> SplitCommand::validate(const Trajectory& trajectory) const {
  const int n = static_cast<int>(trajectory.size());
  if (m_index <= 0 || m_index >= n - 1)
    return invalid("split index " + std::to_string(m_index) + " must lie inside 1 … " +
                   std::to_string(n - 2));
  std::vector<double> tail;
  for (int k = m_index; k < n; ++k)
    tail.push_back(trajectory.waypoints[k].t_s - trajectory.waypoints[m_index].t_s);
  return checkTimes(tail);
}

void SplitCommand::transform(Trajectory& trajectory) {
  m_tail = Trajectory{};
  m_tail.metadata = trajectory.metadata;
  m_tail.interpolation = trajectory.interpolation;
  m_tail.waypoints.assign(trajectory.waypoints.begin() + m_index, trajectory.waypoints.end());
  const double start = m_tail.waypoints.front().t_s;
  for (Waypoint& w : m_tail.waypoints) w.t_s -= start;
  trajectory.waypoints.resize(static_cast<std::size_t>(m_index) + 1);
}

std::string SplitCommand::description() const {
  return "Split at waypoint " + std::to_string(m_index);
}

// ---------------------------------------------------------------------------------------------

MergeCommand::MergeCommand(Trajectory other, double gap_s)
    : m_other(std::move(other)), m_gap_s(gap_s) {}

Result<void> MergeCommand::validate(const Trajectory& trajectory) const {
  if (Result<void> problem = checkStructure(m_other); !problem)
    return invalid("the appended trajectory", problem.error().text());
  if (m_other.empty()) return invalid("the appended trajectory has no waypoints");
  if (m_other.metadata.joint_names != trajectory.metadata.joint_names)
    return invalid("the appended trajectory has other joints");
  if (!(m_gap_s > 0.0) || !std::isfinite(m_gap_s))
    return invalid("gap " + std::to_string(m_gap_s) + " s must be positive");
  std::vector<double> times = timesOf(trajectory);
  const double offset =
      (trajectory.empty() ? 0.0 : times.back() + m_gap_s) - m_other.waypoints.front().t_s;
  for (const Waypoint& w : m_other.waypoints) times.push_back(w.t_s + offset);
  return checkTimes(times);
}

void MergeCommand::transform(Trajectory& trajectory) {
  const double offset = (trajectory.empty() ? 0.0 : trajectory.waypoints.back().t_s + m_gap_s) -
                        m_other.waypoints.front().t_s;
  for (Waypoint w : m_other.waypoints) {
    w.t_s += offset;
    trajectory.waypoints.push_back(std::move(w));
  }
}

std::string MergeCommand::description() const {
  return "Append " + plural(static_cast<int>(m_other.size()), "waypoint");
}

// ---------------------------------------------------------------------------------------------

Result<void> ReverseCommand::validate(const Trajectory& trajectory) const {
  if (Result<void> problem = checkStructure(trajectory); !problem) return problem;
  if (trajectory.size() < 2) return invalid("nothing to reverse: fewer than two waypoints");
  return ok();
}

void ReverseCommand::transform(Trajectory& trajectory) {
  const std::vector<Waypoint>& old = trajectory.waypoints;
  const std::size_t n = old.size();
  std::vector<Waypoint> reversed(old.rbegin(), old.rend());
  reversed[0].t_s = old[0].t_s;
  for (std::size_t k = 1; k < n; ++k) {
    // Durations mirrored: the k-th new segment is the old segment n−1−k.
    const double h = old[n - k].t_s - old[n - 1 - k].t_s;
    reversed[k].t_s = reversed[k - 1].t_s + h;
    if (!(reversed[k].t_s > reversed[k - 1].t_s))
      reversed[k].t_s = std::nextafter(reversed[k - 1].t_s, INFINITY);
  }
  trajectory.waypoints = std::move(reversed);
}

std::string ReverseCommand::description() const { return "Reverse"; }

// ---------------------------------------------------------------------------------------------

SimplifyCommand::SimplifyCommand(const SimplifySettings& settings, const KinematicModel* model)
    : m_settings(settings), m_model(model) {}

Result<void> SimplifyCommand::validate(const Trajectory& trajectory) const {
  return validateSimplify(trajectory, m_settings, m_model);
}

void SimplifyCommand::transform(Trajectory& trajectory) {
  m_result = simplifyTrajectory(trajectory, m_settings, m_model);
  trajectory = keepWaypoints(trajectory, m_result.kept);
}

std::string SimplifyCommand::description() const {
  std::ostringstream text;
  text << "Simplify within " << m_settings.tolerance
       << (m_settings.space == SimplifySpace::Joint ? " rad" : " m");
  return text.str();
}

// ---------------------------------------------------------------------------------------------

SmoothCommand::SmoothCommand(const SmoothSettings& settings) : m_settings(settings) {}

Result<void> SmoothCommand::validate(const Trajectory& trajectory) const {
  return validateSmooth(trajectory, m_settings);
}

void SmoothCommand::transform(Trajectory& trajectory) {
  const Eigen::MatrixXd q = smoothJoints(trajectory, m_settings);
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    Waypoint& w = trajectory.waypoints[k];
    const auto column = q.col(static_cast<Eigen::Index>(k));
    if (w.q != column) {
      w.q = column;
      w.measured.resize(0);
    }
  }
}

std::string SmoothCommand::description() const { return "Smooth"; }

// ---------------------------------------------------------------------------------------------

RetimeCommand::RetimeCommand(const MotionLimits& limits, const RetimeSettings& settings)
    : m_limits(limits), m_settings(settings) {}

Result<void> RetimeCommand::validate(const Trajectory& trajectory) const {
  return validateRetime(trajectory, m_limits, m_settings);
}

void RetimeCommand::transform(Trajectory& trajectory) {
  m_result = retimeTrajectory(trajectory, m_limits, m_settings);
  if (m_result.status == RetimeStatus::Ok)
    trajectory = applyTimes(trajectory, m_result.times, m_settings.interpolation);
}

std::string RetimeCommand::description() const {
  std::ostringstream text;
  text << "Retime at " << m_settings.speed_percent << " %";
  return text.str();
}

// ---------------------------------------------------------------------------------------------

Result<void> TrajectoryHistory::push(Trajectory& trajectory,
                                     std::unique_ptr<TrajectoryCommand> command) {
  if (!command) return invalid("no command");
  if (Result<void> problem = command->validate(trajectory); !problem) return problem;
  command->apply(trajectory);
  m_commands.resize(m_index);  // drop the redo branch
  if (m_clean > m_index) m_clean = std::numeric_limits<std::size_t>::max();
  m_commands.push_back(std::move(command));
  ++m_index;
  return ok();
}

bool TrajectoryHistory::undo(Trajectory& trajectory) {
  if (!canUndo()) return false;
  m_commands[--m_index]->undo(trajectory);
  return true;
}

bool TrajectoryHistory::redo(Trajectory& trajectory) {
  if (!canRedo()) return false;
  m_commands[m_index++]->apply(trajectory);
  return true;
}

std::string TrajectoryHistory::undoText() const {
  return canUndo() ? m_commands[m_index - 1]->description() : std::string();
}

std::string TrajectoryHistory::redoText() const {
  return canRedo() ? m_commands[m_index]->description() : std::string();
}

void TrajectoryHistory::clear() {
  m_commands.clear();
  m_index = 0;
  m_clean = 0;
}

}  // namespace hg
