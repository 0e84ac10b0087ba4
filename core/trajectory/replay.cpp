#include "core/trajectory/replay.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/common/error.hpp"

namespace hg {
namespace {

bool inUnitInterval(double value) { return value > 0.0 && value <= 1.0; }

const ReplaySettings& checked(const ReplaySettings& settings) {
  if (const std::string problem = validateReplaySettings(settings); !problem.empty())
    throw LoadError("", 0, "replay settings", problem);
  return settings;
}

const Trajectory& checked(const Trajectory& trajectory) {
  if (trajectory.empty()) throw LoadError("", 0, "replay", "the trajectory has no waypoints");
  if (trajectory.dof() > kMaxJoints)
    throw LoadError("", 0, "replay",
                    "the trajectory has " + std::to_string(trajectory.dof()) +
                        " joints; robot links handle up to " + std::to_string(kMaxJoints));
  return trajectory;
}

}  // namespace

std::string validateReplaySettings(const ReplaySettings& settings) {
  std::ostringstream text;
  if (!inUnitInterval(settings.approach_velocity_scale))
    text << "approach_velocity_scale = " << settings.approach_velocity_scale
         << " must be in (0, 1]";
  else if (!inUnitInterval(settings.play_velocity_scale))
    text << "play_velocity_scale = " << settings.play_velocity_scale << " must be in (0, 1]";
  else if (!inUnitInterval(settings.speed_override))
    text << "speed_override = " << settings.speed_override << " must be in (0, 1]";
  else if (!(settings.reached_tolerance_rad > 0.0))
    text << "reached_tolerance_rad = " << settings.reached_tolerance_rad << " must be positive";
  else if (!(settings.max_path_deviation_rad > 0.0))
    text << "max_path_deviation_rad = " << settings.max_path_deviation_rad << " must be positive";
  return text.str();
}

TrajectoryReplay::TrajectoryReplay(RobotLink& link, const Trajectory& trajectory,
                                   const ReplaySettings& settings)
    : m_link(link),
      m_trajectory(checked(trajectory)),
      m_interpolant(m_trajectory),
      m_settings(checked(settings)),
      m_clock_s(m_interpolant.startTime()),
      m_progress_s(m_clock_s) {}

bool TrajectoryReplay::send(const Eigen::VectorXd& q) {
  if (m_link.setTarget(JointVector(q))) return true;
  std::ostringstream text;
  text << "the robot link refused the target at t = " << m_clock_s
       << " s (outside its limits or the wrong size)";
  fault(text.str());
  return false;
}

double TrajectoryReplay::chordDeviation(double a_s, double b_s) const {
  constexpr int kSamples = 16;
  if (!(b_s > a_s)) return 0.0;
  const Eigen::VectorXd a = m_interpolant.positionAt(a_s), b = m_interpolant.positionAt(b_s);
  const Eigen::VectorXd ab = b - a;
  const double length2 = ab.squaredNorm();
  double worst = 0.0;
  for (int i = 1; i < kSamples; ++i) {
    const Eigen::VectorXd p = m_interpolant.positionAt(a_s + (b_s - a_s) * i / kSamples);
    const double u = length2 > 0.0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
    worst = std::max(worst, (p - a - u * ab).cwiseAbs().maxCoeff());
  }
  return worst;
}

void TrajectoryReplay::trackProgress() {
  constexpr int kSamples = 24;
  RobotState state;
  if (!m_link.latestState(state) || state.commanded.size() != m_trajectory.dof()) return;
  const Eigen::VectorXd setpoint(state.commanded);
  double best_s = m_progress_s;
  double best = (m_interpolant.positionAt(m_progress_s) - setpoint).cwiseAbs().maxCoeff();
  for (int i = 1; i <= kSamples; ++i) {
    const double s = m_progress_s + (m_clock_s - m_progress_s) * i / kSamples;
    const double d = (m_interpolant.positionAt(s) - setpoint).cwiseAbs().maxCoeff();
    if (d < best) {
      best = d;
      best_s = s;
    }
  }
  m_progress_s = best_s;
}

bool TrajectoryReplay::reached(const Eigen::VectorXd& q) const {
  RobotState state;
  if (!m_link.latestState(state) || m_link.status().moving) return false;
  return (Eigen::VectorXd(state.position) - q).cwiseAbs().maxCoeff() <=
         m_settings.reached_tolerance_rad;
}

void TrajectoryReplay::fault(const std::string& message) {
  m_state = ReplayState::Fault;
  m_message = message;
}

bool TrajectoryReplay::start(double now_s) {
  if (m_state != ReplayState::Idle && m_state != ReplayState::Finished &&
      m_state != ReplayState::Fault)
    return false;
  m_message.clear();
  if (m_link.status().state != LinkState::Connected) {
    fault("the robot link is not connected");
    return false;
  }
  m_clock_s = m_progress_s = m_interpolant.startTime();
  m_hold = m_trajectory.waypoints.front().q;
  m_last_now_s = now_s;
  m_have_now = true;
  m_link.setVelocityScale(m_settings.approach_velocity_scale);
  if (!send(m_hold)) return false;
  m_state = ReplayState::MovingToStart;
  return true;
}

bool TrajectoryReplay::confirmStart(bool paused) {
  if (m_state != ReplayState::AwaitingConfirmation) return false;
  if (paused) {
    m_state = ReplayState::Paused;
    return true;
  }
  m_link.setVelocityScale(m_settings.play_velocity_scale);
  m_state = ReplayState::Playing;
  return true;
}

bool TrajectoryReplay::pause() {
  if (m_state != ReplayState::Playing) return false;
  m_hold = m_interpolant.positionAt(m_clock_s);
  if (!send(m_hold)) return false;
  m_state = ReplayState::Paused;
  return true;
}

bool TrajectoryReplay::resume() {
  if (m_state != ReplayState::Paused) return false;
  m_link.setVelocityScale(m_settings.play_velocity_scale);
  m_state = ReplayState::Playing;
  return true;
}

bool TrajectoryReplay::step(int direction) {
  if ((m_state != ReplayState::Paused && m_state != ReplayState::Stepping) || direction == 0)
    return false;
  const auto& waypoints = m_trajectory.waypoints;
  int target = -1;
  if (direction > 0) {
    for (std::size_t k = 0; k < waypoints.size() && target < 0; ++k)
      if (waypoints[k].t_s > m_clock_s) target = static_cast<int>(k);
  } else {
    for (std::size_t k = waypoints.size(); k-- > 0 && target < 0;)
      if (waypoints[k].t_s < m_clock_s) target = static_cast<int>(k);
  }
  if (target < 0) return false;
  m_clock_s = m_progress_s = waypoints[static_cast<std::size_t>(target)].t_s;
  m_hold = waypoints[static_cast<std::size_t>(target)].q;
  m_link.setVelocityScale(m_settings.approach_velocity_scale);
  if (!send(m_hold)) return false;
  m_state = ReplayState::Stepping;
  return true;
}

bool TrajectoryReplay::scrub(double t_s) {
  if ((m_state != ReplayState::Paused && m_state != ReplayState::Stepping) || !std::isfinite(t_s))
    return false;
  m_clock_s = m_progress_s = std::clamp(t_s, m_interpolant.startTime(), m_interpolant.endTime());
  m_hold = m_interpolant.positionAt(m_clock_s);
  m_link.setVelocityScale(m_settings.approach_velocity_scale);
  if (!send(m_hold)) return false;
  m_state = ReplayState::Stepping;
  return true;
}

bool TrajectoryReplay::setSpeedOverride(double fraction) {
  if (!inUnitInterval(fraction)) return false;
  m_settings.speed_override = fraction;
  return true;
}

void TrajectoryReplay::stop() {
  if (m_state != ReplayState::Idle) m_link.requestStop();
  m_link.setVelocityScale(m_settings.play_velocity_scale);
  m_state = ReplayState::Idle;
}

ReplayState TrajectoryReplay::update(double now_s) {
  const double dt = m_have_now ? std::max(0.0, now_s - m_last_now_s) : 0.0;
  m_last_now_s = now_s;
  m_have_now = true;
  const bool active = m_state != ReplayState::Idle && m_state != ReplayState::Finished &&
                      m_state != ReplayState::Fault;
  if (active) {
    const LinkStatus status = m_link.status();
    if (status.state != LinkState::Connected) {
      fault("the robot link dropped out" + (status.message.empty() ? "" : ": " + status.message));
      return m_state;
    }
  }
  switch (m_state) {
    case ReplayState::MovingToStart:
      if (reached(m_hold)) m_state = ReplayState::AwaitingConfirmation;
      break;
    case ReplayState::Playing: {
      trackProgress();
      // Advance the clock as far as the chord from the robot's progress point to the new target
      // stays within the deviation bound (bisection when the full step would not).
      const double wanted =
          std::min(m_clock_s + dt * m_settings.speed_override, m_interpolant.endTime());
      if (chordDeviation(m_progress_s, wanted) <= m_settings.max_path_deviation_rad) {
        m_clock_s = wanted;
      } else {
        double good = m_clock_s, bad = wanted;
        for (int i = 0; i < 10; ++i) {
          const double middle = 0.5 * (good + bad);
          (chordDeviation(m_progress_s, middle) <= m_settings.max_path_deviation_rad ? good : bad) =
              middle;
        }
        m_clock_s = good;
      }
      const Eigen::VectorXd q = m_interpolant.positionAt(m_clock_s);
      if (!send(q)) break;
      if (m_clock_s >= m_interpolant.endTime() && reached(q)) m_state = ReplayState::Finished;
      break;
    }
    case ReplayState::Stepping:
      if (reached(m_hold)) m_state = ReplayState::Paused;
      break;
    default:
      break;
  }
  return m_state;
}

int TrajectoryReplay::currentWaypoint() const {
  const auto& waypoints = m_trajectory.waypoints;
  int index = 0;
  for (std::size_t k = 0; k < waypoints.size(); ++k)
    if (waypoints[k].t_s <= m_clock_s) index = static_cast<int>(k);
  return index;
}

const char* replayStateName(ReplayState state) {
  switch (state) {
    case ReplayState::Idle:
      return "idle";
    case ReplayState::MovingToStart:
      return "moving_to_start";
    case ReplayState::AwaitingConfirmation:
      return "awaiting_confirmation";
    case ReplayState::Playing:
      return "playing";
    case ReplayState::Paused:
      return "paused";
    case ReplayState::Stepping:
      return "stepping";
    case ReplayState::Finished:
      return "finished";
    case ReplayState::Fault:
      return "fault";
  }
  return "idle";
}

}  // namespace hg
