#include "bridge/replay_controller.hpp"

#include "bridge/session_controller.hpp"

namespace hg {

ReplayController::ReplayController(SessionController& controller, QObject* parent)
    : QObject(parent), m_controller(controller) {
  m_timer.setInterval(10);
  connect(&m_timer, &QTimer::timeout, this, &ReplayController::tick);
  connect(&controller, &SessionController::stopped, this, [this] {
    if (m_replay) stop();
  });
  connect(&controller, &SessionController::aboutToChangeModel, this, [this] {
    m_replay.reset();  // it refers to the old session's link
    finish();
  });
  connect(&controller.robot(), &RobotLinkAdapter::aboutToChangeLink, this, [this] {
    m_replay.reset();  // it refers to the link that goes
    finish();
  });
}

ReplayController::~ReplayController() = default;

bool ReplayController::start(const Trajectory& trajectory, double speed_override) {
  stop();
  const Session* session = m_controller.session();
  if (!session || !m_controller.robot().connected()) {
    m_message = tr("Replay needs a connected robot.");
    return false;
  }
  const Result<RobotLink*> replay_link = m_controller.guidance().beginReplay();
  if (!replay_link) {
    m_message = tr("Replay waits: %1.").arg(QString::fromStdString(replay_link.error().text()));
    return false;
  }
  RobotLink* link = *replay_link;
  // The session's: path rates within the limits, and the operator's slow-down and stop.
  ReplaySettings settings = session->control().replaySettings();
  settings.speed_override = speed_override;
  try {
    m_replay = std::make_unique<TrajectoryReplay>(*link, trajectory, settings);
  } catch (const std::exception& e) {
    m_message = QString::fromStdString(e.what());
    m_controller.guidance().endReplay();
    return false;
  }
  m_message.clear();
  const bool started = m_replay->start(sessionNow_s(*session));
  m_state = m_replay->state();
  if (!started) {
    m_message = QString::fromStdString(m_replay->message());
    m_controller.guidance().endReplay();  // the others may guide at once; the fault stays on show
  }
  m_timer.start();
  emit stateChanged(m_state);
  return started;
}

bool ReplayController::confirmStart() { return m_replay && sync(m_replay->confirmStart()); }
bool ReplayController::pause() { return m_replay && sync(m_replay->pause()); }
bool ReplayController::resume() { return m_replay && sync(m_replay->resume()); }
bool ReplayController::step(int direction) { return m_replay && sync(m_replay->step(direction)); }
bool ReplayController::scrub(double t_s) { return m_replay && sync(m_replay->scrub(t_s)); }

bool ReplayController::setSpeedOverride(double fraction) {
  return m_replay && m_replay->setSpeedOverride(fraction);
}

bool ReplayController::sync(bool accepted) {
  if (m_replay && m_replay->state() != m_state) {
    m_state = m_replay->state();
    if (m_state == ReplayState::Fault) m_message = QString::fromStdString(m_replay->message());
    emit stateChanged(m_state);
  }
  return accepted;
}

void ReplayController::stop() {
  if (!m_replay) return;
  m_replay->stop();
  m_replay.reset();
  finish();
}

void ReplayController::finish() {
  m_timer.stop();
  m_controller.guidance().endReplay();
  if (m_state != ReplayState::Idle) {
    m_state = ReplayState::Idle;
    emit stateChanged(m_state);
  }
}

void ReplayController::tick() {
  if (!m_replay || !m_controller.session()) return;
  const ReplayState before = m_state;
  m_state = m_replay->update(sessionNow_s(*m_controller.session()));
  if (m_state == ReplayState::Fault) m_message = QString::fromStdString(m_replay->message());
  emit timeChanged(m_replay->trajectoryTime());
  if (m_state != before) emit stateChanged(m_state);
  if (m_state == ReplayState::Finished || m_state == ReplayState::Fault) {
    m_timer.stop();
    m_controller.guidance().endReplay();  // the others may guide again; the result stays on show
  }
}

bool ReplayController::active() const {
  return m_replay && m_state != ReplayState::Idle && m_state != ReplayState::Finished &&
         m_state != ReplayState::Fault;
}

ReplayState ReplayController::state() const { return m_state; }

double ReplayController::time() const { return m_replay ? m_replay->trajectoryTime() : 0.0; }

QString ReplayController::stateText() const {
  switch (m_state) {
    case ReplayState::Idle:
      return tr("Idle");
    case ReplayState::MovingToStart:
      return tr("Moving slowly to the first waypoint…");
    case ReplayState::AwaitingConfirmation:
      return tr("At the first waypoint: confirm to play.");
    case ReplayState::Playing:
      return tr("Playing");
    case ReplayState::Paused:
      return tr("Paused");
    case ReplayState::Stepping:
      return tr("Stepping");
    case ReplayState::Finished:
      return tr("Finished at the last waypoint");
    case ReplayState::Fault:
      return tr("Fault: %1").arg(m_message);
  }
  return {};
}

}  // namespace hg
