#include "core/link/rsi_session.hpp"
#include "core/link/rsi_link.hpp"
#include "core/link/rsi_protocol.hpp"

#include <algorithm>
#include <cmath>

#include "core/common/error.hpp"

namespace hg {
namespace {

/// A start pose may lie this far outside the joint limits (rounding of the controller's
/// degrees); the generator's reset clamps it in.
constexpr double kStartTolerance_rad = 1e-6;
/// An IPOC at most this far behind the last one is a repeat or a reordered packet; further
/// back it is a new time base (a rogue stamp must not freeze the link).
constexpr std::uint64_t kReorderWindow = 1000;
/// Advancing stale stamps in a row after which the session follows them (see handle()).
constexpr int kStaleRunToResync = 3;
/// Slack of the per-cycle step bound: two quanta of the answers' 1e-6 deg resolution.
constexpr double kStepSlack_deg = 2e-6;

}  // namespace

RsiSession::RsiSession(const KinematicModel& model, const RsiLinkSettings& settings,
                       MotionCycle& motion)
    : RsiSession(model, settings, &motion) {}

RsiSession::RsiSession(const KinematicModel& model, const RsiLinkSettings& settings)
    : RsiSession(model, settings, nullptr) {}

RsiSession::RsiSession(const KinematicModel& model, const RsiLinkSettings& settings,
                       MotionCycle* motion)
    : m_model(model),
      m_settings(checkedRsiLinkSettings(settings, model)),
      m_own_motion(motion != nullptr ? nullptr
                                     : std::make_unique<MotionCycle>(model, m_settings.motion)),
      m_motion(motion != nullptr ? *motion : *m_own_motion) {
  const MotionLimits& limits = m_motion.limits();
  for (int i = 0; i < rsi::kAxisCount; ++i)
    m_step_deg[i] =
        limits.max_velocity[i] * rsi::kDegPerRad * settings.motion.cycle_s * (1.0 + 1e-9) +
        kStepSlack_deg;
  m_window_lower = limits.lower;
  m_window_upper = limits.upper;
  m_state.position.setZero(rsi::kAxisCount);
  m_state.velocity.setZero(rsi::kAxisCount);
  m_state.commanded.setZero(rsi::kAxisCount);
}

rsi::Axes RsiSession::toAxes(const JointVector& q) const {
  rsi::Axes axes{};
  for (int i = 0; i < rsi::kAxisCount; ++i)
    axes[i] =
        m_settings.mapping.sign[i] * q[i] * rsi::kDegPerRad + m_settings.mapping.offset_deg[i];
  return axes;
}

JointVector RsiSession::toJoints(const rsi::Axes& axes_deg) const {
  JointVector q(rsi::kAxisCount);
  for (int i = 0; i < rsi::kAxisCount; ++i)
    q[i] = (axes_deg[i] - m_settings.mapping.offset_deg[i]) / m_settings.mapping.sign[i] /
           rsi::kDegPerRad;
  return q;
}

void RsiSession::rearm() {
  if (m_started) {  // a second loss before any packet with axes keeps the first one's verdict
    m_resumable = m_has_delay;
    m_rearm_delay = m_last_delay;
  }
  m_stale_run = 0;
  m_started = false;
  m_correction_deg = {};
  m_have_ipoc = false;
}

void RsiSession::start(const rsi::Axes& start_deg) {
  m_start_deg = start_deg;
  m_correction_deg = {};
  m_applied_deg = {};
  m_has_delay = false;
  for (int i = 0; i < rsi::kAxisCount; ++i) {
    const double bound = m_settings.max_correction_deg[i];
    const double sign = m_settings.mapping.sign[i], offset = m_settings.mapping.offset_deg[i];
    const double a = (start_deg[i] - bound - offset) / sign / rsi::kDegPerRad;
    const double b = (start_deg[i] + bound - offset) / sign / rsi::kDegPerRad;
    m_window_lower[i] = std::max(std::min(a, b), m_motion.limits().lower[i]);
    m_window_upper[i] = std::min(std::max(a, b), m_motion.limits().upper[i]);
  }
  m_motion.restart(toJoints(start_deg));  // a stream cannot go on from a new start pose
  m_state.valid = false;
  m_started = true;
}

void RsiSession::resume(const rsi::Axes& pose_deg) {
  // The controller holds pose = start + its correction; go on from there, from rest.
  for (int i = 0; i < rsi::kAxisCount; ++i) m_correction_deg[i] = pose_deg[i] - m_start_deg[i];
  m_applied_deg = m_correction_deg;
  m_has_delay = false;
  m_motion.restart(toJoints(pose_deg));
  m_state.valid = false;
  m_started = true;
}

std::size_t RsiSession::answerHolding(std::uint64_t ipoc, std::span<char> answer) const {
  rsi::SensorAnswer hold;
  hold.type = m_settings.sen_type;
  // Before the first state zero; while a resume may follow a loss, what the controller holds.
  hold.correction_deg = m_started ? m_correction_deg : m_resumable ? m_applied_deg : rsi::Axes{};
  hold.ipoc = ipoc;
  return rsi::formatSensorAnswer(hold, answer);
}

RsiCycle RsiSession::handle(std::string_view datagram, double stamp_s, std::span<char> answer) {
  RsiCycle cycle;
  const rsi::RobotPacketParse parsed = rsi::parseRobotPacket(datagram);
  cycle.status = parsed.status;
  if (parsed.status != rsi::ParseStatus::Ok) {
    // Hold, and echo what IPOC can still be read (else the last one: the controller will count
    // the answer late, which is the truth).
    cycle.ipoc = rsi::salvageIpoc(datagram).value_or(m_last_ipoc);
    cycle.answer_size = answerHolding(cycle.ipoc, answer);
    return cycle;
  }
  const rsi::RobotPacket& packet = parsed.packet;
  cycle.ipoc = packet.ipoc;
  cycle.has_delay = packet.has_delay;
  cycle.delay = packet.delay;
  cycle.duplicate =
      m_have_ipoc && packet.ipoc <= m_last_ipoc && m_last_ipoc - packet.ipoc < kReorderWindow;
  if (cycle.duplicate) {
    // Older stamps that keep advancing mean the last stamp was the odd one (a corrupted
    // packet): after a few, follow them again.
    if (m_stale_run == 0 || packet.ipoc > m_stale_ipoc) ++m_stale_run;
    m_stale_ipoc = packet.ipoc;
    cycle.duplicate = m_stale_run < kStaleRunToResync;
  }
  if (cycle.duplicate) {  // a repeat or a reordered old packet: answer it, step nothing
    cycle.answer_size = answerHolding(cycle.ipoc, answer);
    return cycle;
  }
  m_stale_run = 0;
  // Did our last answer go to the packet just before this one (IPOC counts milliseconds)?
  const double cycle_ms = m_settings.motion.cycle_s * 1e3;
  const bool follows_answered = m_have_ipoc && m_last_answer_stepped &&
                                static_cast<double>(packet.ipoc - m_last_ipoc) < 1.5 * cycle_ms;
  m_last_answer_stepped = false;
  m_have_ipoc = true;
  m_last_ipoc = packet.ipoc;
  if (!packet.has_actual && !packet.has_setpoint) {  // the KR C2 first packet: hold
    if (!m_started) m_resumable = false;             // (it opens a new RSI context)
    cycle.answer_size = answerHolding(cycle.ipoc, answer);
    return cycle;
  }

  if (!m_started) {
    const rsi::Axes& pose = packet.has_setpoint ? packet.setpoint_deg : packet.actual_deg;
    const JointVector q0 = toJoints(pose);
    bool inside = true;
    for (int i = 0; i < rsi::kAxisCount; ++i)
      inside = inside && q0[i] >= m_motion.limits().lower[i] - kStartTolerance_rad &&
               q0[i] <= m_motion.limits().upper[i] + kStartTolerance_rad;
    if (!inside) {  // a wrong axis mapping, or the wrong robot model: never move
      cycle.start_rejected = true;
      cycle.answer_size = answerHolding(cycle.ipoc, answer);
      return cycle;
    }
    if (m_resumable && packet.has_delay && packet.delay > m_rearm_delay) {
      resume(pose);
      cycle.resumed = true;
    } else {
      start(pose);
    }
    m_resumable = false;
    cycle.started = true;
  }

  // Measured state: AIPos, velocity by differencing over the cycles that have passed.
  const JointVector measured =
      toJoints(packet.has_actual ? packet.actual_deg : packet.setpoint_deg);
  const double cycle_s = m_settings.motion.cycle_s;
  if (m_state.valid) {
    const double cycles = std::max(1.0, std::round((stamp_s - m_last_stamp_s) / cycle_s));
    m_state.velocity = (measured - m_state.position) / (cycles * cycle_s);
  } else {
    m_state.velocity.setZero(rsi::kAxisCount);
  }
  m_state.position = measured;
  m_state.stamp_s = stamp_s;
  m_state.valid = true;
  m_last_stamp_s = stamp_s;

  // The correction the controller applies now: our last AK, unless its Delay counter went up,
  // i.e. it dropped our last answer and holds the one before (HOLDON). Steps are bounded from
  // there, so the axes keep the velocity limit even when answers get lost.
  const bool answer_missed =
      !cycle.started && packet.has_delay && m_has_delay && packet.delay > m_last_delay;
  if (!answer_missed) m_applied_deg = m_correction_deg;
  m_has_delay = packet.has_delay;
  m_last_delay = packet.delay;

  // The controller's cycle is the clock: each cycle it applies one answer. When it dropped our
  // answer to the packet just before, that setpoint never reached the drives, so it goes again
  // now and the path (stream or generator) runs one cycle later. Stepping on would make this
  // one cycle carry two cycles of motion: a speed and jerk spike at the drives.
  cycle.resent = answer_missed && follows_answered;
  const MotionStep step = cycle.resent ? m_motion.resend(m_window_lower, m_window_upper)
                                       : m_motion.advance(m_window_lower, m_window_upper);
  cycle.clamped_target = step.clamped_target;
  cycle.motion = step.status;
  m_last_answer_stepped = true;

  // AK = commanded − start pose, within the step the limits allow and the correction window.
  const rsi::Axes commanded = toAxes(m_motion.controller().position());
  for (int i = 0; i < rsi::kAxisCount; ++i) {
    const double previous = m_applied_deg[i];
    double correction = commanded[i] - m_start_deg[i];
    if (!std::isfinite(correction)) correction = m_correction_deg[i];
    const double bounded =
        std::clamp(std::clamp(correction, previous - m_step_deg[i], previous + m_step_deg[i]),
                   -m_settings.max_correction_deg[i], m_settings.max_correction_deg[i]);
    if (bounded != correction || correction != commanded[i] - m_start_deg[i])
      cycle.clamped_correction = true;
    m_correction_deg[i] = bounded;
  }
  rsi::Axes sent{};
  for (int i = 0; i < rsi::kAxisCount; ++i) sent[i] = m_start_deg[i] + m_correction_deg[i];
  m_state.commanded = toJoints(sent);
  cycle.state = true;
  cycle.answer_size = answerHolding(cycle.ipoc, answer);
  return cycle;
}

}  // namespace hg
