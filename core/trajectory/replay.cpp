#include "core/trajectory/replay.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/common/error.hpp"

namespace hg {
namespace {

bool inUnitInterval(double value) { return value > 0.0 && value <= 1.0; }

const ReplaySettings& checked(const ReplaySettings& settings) {
  if (const Result<void> valid = validateReplaySettings(settings); !valid)
    throw LoadError("", 0, "replay settings", valid.error().text());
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

Result<void> validateReplaySettings(const ReplaySettings& settings) {
  if (!inUnitInterval(settings.approach_velocity_scale))
    return invalidField("approach_velocity_scale", settings.approach_velocity_scale,
                        " must be in (0, 1]");
  if (!inUnitInterval(settings.play_velocity_scale))
    return invalidField("play_velocity_scale", settings.play_velocity_scale, " must be in (0, 1]");
  if (!inUnitInterval(settings.speed_override))
    return invalidField("speed_override", settings.speed_override, " must be in (0, 1]");
  if (!(settings.reached_tolerance_rad > 0.0))
    return invalidField("reached_tolerance_rad", settings.reached_tolerance_rad,
                        " must be positive");
  if (!(settings.path_rates.acceleration > 0.0) || !(settings.path_rates.jerk > 0.0))
    return invalid("path_rates", "path_rates = {", settings.path_rates.acceleration, ", ",
                   settings.path_rates.jerk, "} must be positive");
  return ok();
}

TrajectoryReplay::TrajectoryReplay(RobotLink& link, const Trajectory& trajectory,
                                   const ReplaySettings& settings)
    : m_link(link),
      m_trajectory(checked(trajectory)),
      m_interpolant(m_trajectory),
      m_settings(checked(settings)),
      m_clock_s(m_interpolant.startTime()) {
  if (const Result<void> streamable = validateTimedPath(m_trajectory); !streamable)
    m_stream_problem = streamable.error().text();
  else
    m_stream =
        std::make_unique<PathStream>(m_trajectory, m_settings.path_rates, m_settings.clearance);
}

TrajectoryReplay::~TrajectoryReplay() { detachStream(); }

bool TrajectoryReplay::send(const Eigen::VectorXd& q) {
  if (m_link.setTarget(JointVector(q))) return true;
  std::ostringstream text;
  text << "the robot link refused the target at t = " << m_clock_s
       << " s (outside its limits or the wrong size)";
  fault(text.str());
  return false;
}

bool TrajectoryReplay::reached(const Eigen::VectorXd& q) const {
  RobotState state;
  if (!m_link.latestState(state) || m_link.status().moving) return false;
  return (Eigen::VectorXd(state.position) - q).cwiseAbs().maxCoeff() <=
         m_settings.reached_tolerance_rad;
}

void TrajectoryReplay::fault(const std::string& message) {
  detachStream();
  m_state = ReplayState::Fault;
  m_message = message;
}

bool TrajectoryReplay::attachStream() {
  if (!m_stream) {
    fault("the trajectory cannot be streamed: " + m_stream_problem);
    return false;
  }
  detachStream();
  m_stream->restart(m_clock_s);
  m_stream->setRate(m_settings.speed_override);
  m_link.setVelocityScale(m_settings.play_velocity_scale);
  if (!m_link.attachSource(*m_stream)) {
    fault("the robot link cannot stream setpoints");
    return false;
  }
  m_attached = true;
  return true;
}

void TrajectoryReplay::detachStream() {
  if (!m_attached) return;
  m_link.detachSource();
  m_attached = false;
}

bool TrajectoryReplay::checkRefusal() {
  FollowVerdict verdict;
  if (!m_stream || !m_stream->refusal(verdict)) return false;
  std::ostringstream text;
  if (verdict.result == FollowResult::LinkRestarted) {
    text << "the robot link dropped out at t = " << m_stream->pathTime()
         << " s and restarted (link_restarted); the replay stopped";
    fault(text.str());
    return true;
  }
  if (verdict.result == FollowResult::StopRequested) {
    // The session's stop (the Stop action, a world reset, a drift, a lost input): the robot
    // brakes to its shortest stop and the replay ends.
    text << "stopped at t = " << m_stream->pathTime() << " s: a stop was requested";
    fault(text.str());
    return true;
  }
  if (verdict.result == FollowResult::Collision) {
    text << "blocked by collision at t = " << m_stream->pathTime()
         << " s: the path comes within the stop distance of the scene or between links (or "
            "the operator came closer than braking along the path allows); the robot braked to "
            "a stop short of it";
    m_link.requestStop();
    fault(text.str());
    return true;
  }
  text << "the safety filter refused the path at t = " << m_stream->pathTime() << " s ("
       << followResultName(verdict.result);
  if (verdict.joint >= 0 && verdict.joint < m_trajectory.dof())
    text << ", " << m_trajectory.metadata.joint_names[static_cast<std::size_t>(verdict.joint)];
  text << "); the robot braked to a stop. Retime the trajectory for this robot's limits and TCP "
          "cap";
  m_link.requestStop();
  fault(text.str());
  return true;
}

bool TrajectoryReplay::start(double now_s) {
  (void)now_s;
  if (m_state != ReplayState::Idle && m_state != ReplayState::Finished &&
      m_state != ReplayState::Fault)
    return false;
  m_message.clear();
  if (m_link.status().state != LinkState::Connected) {
    fault("the robot link is not connected");
    return false;
  }
  m_clock_s = m_interpolant.startTime();
  m_hold = m_trajectory.waypoints.front().q;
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
  if (!attachStream()) return false;
  m_state = ReplayState::Playing;
  return true;
}

bool TrajectoryReplay::pause() {
  if (m_state != ReplayState::Playing) return false;
  m_stream->setRate(0.0);
  m_state = ReplayState::Paused;
  return true;
}

bool TrajectoryReplay::resume() {
  if (m_state != ReplayState::Paused) return false;
  if (m_attached) {
    m_stream->setRate(m_settings.speed_override);
  } else if (!attachStream()) {
    return false;
  }
  m_state = ReplayState::Playing;
  return true;
}

bool TrajectoryReplay::step(int direction) {
  if ((m_state != ReplayState::Paused && m_state != ReplayState::Stepping) || direction == 0 ||
      m_attached)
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
  m_clock_s = waypoints[static_cast<std::size_t>(target)].t_s;
  m_hold = waypoints[static_cast<std::size_t>(target)].q;
  m_link.setVelocityScale(m_settings.approach_velocity_scale);
  if (!send(m_hold)) return false;
  m_state = ReplayState::Stepping;
  return true;
}

bool TrajectoryReplay::scrub(double t_s) {
  if ((m_state != ReplayState::Paused && m_state != ReplayState::Stepping) || !std::isfinite(t_s) ||
      m_attached)
    return false;
  m_clock_s = std::clamp(t_s, m_interpolant.startTime(), m_interpolant.endTime());
  m_hold = m_interpolant.positionAt(m_clock_s);
  m_link.setVelocityScale(m_settings.approach_velocity_scale);
  if (!send(m_hold)) return false;
  m_state = ReplayState::Stepping;
  return true;
}

bool TrajectoryReplay::setSpeedOverride(double fraction) {
  if (!inUnitInterval(fraction)) return false;
  m_settings.speed_override = fraction;
  if (m_attached && m_state == ReplayState::Playing) m_stream->setRate(fraction);
  return true;
}

void TrajectoryReplay::stop() {
  detachStream();
  if (m_state != ReplayState::Idle) m_link.requestStop();
  m_link.setVelocityScale(m_settings.play_velocity_scale);
  m_state = ReplayState::Idle;
}

ReplayState TrajectoryReplay::update(double now_s) {
  (void)now_s;
  const bool active = m_state != ReplayState::Idle && m_state != ReplayState::Finished &&
                      m_state != ReplayState::Fault;
  if (active) {
    const LinkStatus status = m_link.status();
    if (status.state != LinkState::Connected) {
      fault("the robot link dropped out" + (status.message.empty() ? "" : ": " + status.message));
      return m_state;
    }
  }
  if (m_attached) {
    m_clock_s = m_stream->pathTime();
    if (checkRefusal()) return m_state;
  }
  switch (m_state) {
    case ReplayState::MovingToStart:
      if (reached(m_hold)) m_state = ReplayState::AwaitingConfirmation;
      break;
    case ReplayState::Playing:
      if (m_stream->ended()) {
        detachStream();
        m_clock_s = m_interpolant.endTime();
      }
      if (!m_attached && reached(m_trajectory.waypoints.back().q)) m_state = ReplayState::Finished;
      break;
    case ReplayState::Paused:
      // Braked along the path: hand the robot back to the generator for steps and scrubbing.
      if (m_attached && m_stream->resting()) {
        detachStream();
        m_hold = m_interpolant.positionAt(m_clock_s);
      }
      break;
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
