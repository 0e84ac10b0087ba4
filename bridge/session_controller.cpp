#include "bridge/session_controller.hpp"

#include <QCoreApplication>
#include <QDateTime>
#include <algorithm>
#include <cmath>

#include "core/common/error.hpp"
#include "core/kinematics/home_pose.hpp"
#include "core/session/link_factory.hpp"

namespace hg {
namespace {

constexpr int kMaxMessages = 2000;
constexpr std::size_t kMaxTrace = 240;
const InputId kMouse{InputKind::Mouse, 0};

}  // namespace

SessionController::SessionController(QObject* parent)
    : SessionController(SessionControllerOptions{}, parent) {}

SessionController::SessionController(const SessionControllerOptions& options, QObject* parent)
    : QObject(parent),
      m_options(options),
      m_placement(std::make_unique<PlacementAdapter>(m_slot)),
      m_scans(std::make_unique<ScanAdapter>()),
      m_robot(std::make_unique<RobotLinkAdapter>(m_slot, options.sim_real_time)),
      m_guidance(std::make_unique<GuidanceAdapter>(m_slot)),
      m_collision(std::make_unique<CollisionAdapter>(m_slot, *m_scans)),
      m_headset(std::make_unique<HeadsetServerAdapter>(*this, m_slot)) {
  logMessagesOf(m_scans.get());
  logMessagesOf(m_robot.get());
  logMessagesOf(m_guidance.get());
  logMessagesOf(m_collision.get());
  logMessagesOf(m_headset.get());
  // A link connected or dropped: the measured joints are the link's or the commanded ones.
  connect(m_robot.get(), &RobotLinkAdapter::linkChanged, this, &SessionController::updateMeasured);
  connect(m_guidance.get(), &GuidanceAdapter::targetsChanged, this,
          &SessionController::targetsChanged);
  m_timer.setInterval(16);
  connect(&m_timer, &QTimer::timeout, this, &SessionController::poll);
  if (m_options.poll_timer) m_timer.start();
}

SessionController::~SessionController() = default;

template <typename Adapter>
void SessionController::logMessagesOf(Adapter* adapter) {
  connect(adapter, &Adapter::message, this,
          [this](int level, const QString& text) { log(static_cast<Level>(level), text); });
}

bool SessionController::loadModel(const std::filesystem::path& file,
                                  const std::vector<std::filesystem::path>& package_paths,
                                  std::string& error) {
  const auto refuse = [&](const std::string& why) {
    error = why;
    log(Error, tr("Cannot load %1: %2")
                   .arg(QString::fromStdString(file.string()), QString::fromStdString(why)));
    return false;
  };
  SessionSettings settings;
  settings.model_file = file;
  settings.model.packages.package_paths = package_paths;
  settings.motion.tcp_speed_cap_mps = m_robot->tcpSpeedCap();
  settings.clock = m_options.clock;
  const Result<std::shared_ptr<const SessionRobot>> robot = loadSessionRobot(settings);
  if (!robot) return refuse(robot.error().text());
  const bool was_simulated = m_robot->isSimulated();
  std::shared_ptr<const SessionRobot> old;  // lives on while everything lets go of its model
  if (!m_slot.session) {
    m_slot.session = std::make_unique<Session>(*robot, settings);
    m_slot.runner = std::make_unique<SessionRunner>(*m_slot.session);
    m_collision->sessionStarted();
  } else {
    old = m_slot.session->robot().shared_from_this();
    emit aboutToChangeModel();
    if (const Result<void> switched = m_slot.session->switchRobot(*robot); !switched) {
      emit modelChanged();  // the old robot stays: everything shows it again
      return refuse(switched.error().text());
    }
    m_robot->robotSwitched();  // the switch detached the link
  }
  Session& current = *m_slot.session;
  m_model_file = file;
  m_measured_data = std::make_unique<KinematicData>(current.robot().kinematics());
  const RobotModel& model = current.robot().model();
  const HomePose home = homePose(model, current.robot().kinematics());
  (void)current.commandJoints(home.q);
  log(Info, tr("Loaded %1 (%2 joints) from %3")
                .arg(QString::fromStdString(model.name))
                .arg(current.robot().kinematics().dof())
                .arg(QString::fromStdString(file.string())));
  for (const auto& warning : model.warnings) log(Warning, QString::fromStdString(warning));
  if (home.from_srdf)
    log(Info, tr("Named poses from %1; Home goes to its \"home\".")
                  .arg(QString::fromStdString(model.semantic_file.string())));
  else if (model.semantic_file.empty())
    log(Warning, tr("No SRDF beside %1: Home puts every joint at zero, within its limits.")
                     .arg(QString::fromStdString(file.string())));
  else
    log(Warning, tr("%1 has no group state \"home\": Home puts every joint at zero, within its "
                    "limits.")
                     .arg(QString::fromStdString(model.semantic_file.string())));
  updateMeasured();
  emit modelChanged();
  emit m_robot->linkChanged();
  if (was_simulated) {
    std::string link_error;
    m_robot->connectSimulated(link_error);
  }
  return true;
}

const std::vector<Eigen::Isometry3d>& SessionController::measuredPoses() const {
  static const std::vector<Eigen::Isometry3d> none;
  return m_measured_data ? m_measured_data->T_base_link : none;
}

GuidanceOutput SessionController::handFrame(double time_s, const Eigen::Vector3d& hand_base,
                                            bool hold, int link_frame) {
  if (!m_slot.session) return {};
  const HandFrame frame{time_s, hand_base, hold, link_frame};
  const SessionInput input = m_slot.session->handFrameInBase(kMouse, frame);
  if (input.refused && input.why != m_last_refusal)
    log(Warning, tr("Mouse guidance refused: %1").arg(QString::fromStdString(input.why)));
  m_last_refusal = input.refused ? input.why : std::string();
  const GuidanceOutput& out = input.guidance;
  m_trace.push_back(HandTracePoint{time_s, hand_base, out.held_frame});
  while (m_trace.size() > kMaxTrace) m_trace.pop_front();
  emit handFrameSent(frame);
  emit guidanceFrame(out);
  if (out.moved) emit targetsChanged();
  return out;
}

EndEffectorDragResult SessionController::dragEndEffector(const Eigen::Isometry3d& T_base_target) {
  if (!m_slot.session) return {};
  const SessionDrag drag = m_slot.session->dragInBase(kMouse, T_base_target, true);
  if (drag.refused && drag.why != m_last_refusal)
    log(Warning, tr("Mouse guidance refused: %1").arg(QString::fromStdString(drag.why)));
  m_last_refusal = drag.refused ? drag.why : std::string();
  const EndEffectorDragResult& result = drag.drag;
  emit dragResult(result);
  emit targetsChanged();
  return result;
}

void SessionController::release() {
  if (m_slot.session) m_slot.session->release(kMouse);
}

void SessionController::stop() {
  if (!m_slot.session) return;
  m_slot.session->stop();
  ++m_own_stops;
  log(Warning, tr("Stop: all motion halted."));
  emit stopped();
}

void SessionController::setMode(GuidanceMode mode) {
  if (mode == m_mode) return;
  release();
  m_mode = mode;
  emit modeChanged();
}

void SessionController::log(Level level, const QString& text) {
  const QString prefix = level == Error ? tr("error: ") : level == Warning ? tr("warning: ") : "";
  m_messages << QDateTime::currentDateTime().toString("hh:mm:ss ") + prefix + text;
  if (m_messages.size() > kMaxMessages) m_messages.removeFirst();
  emit messageLogged(level, m_messages.back());
}

void SessionController::poll() {
  if (!m_slot.session) return;
  const std::vector<SessionEvent> events = m_slot.runner->step();
  m_collision->poll();
  // A robot switch stops everything as a new session would start; loadModel() said so. Its
  // Stopped event comes before its RobotChanged (logEvent() settles m_own_stops there).
  const auto last_switch = std::find_if(events.rbegin(), events.rend(), [](const SessionEvent& e) {
    return e.kind == SessionEvent::Kind::RobotChanged;
  });
  const auto switch_end = last_switch.base();  // events.begin() when there was no switch
  for (auto e = events.begin(); e != events.end(); ++e)
    if (e >= switch_end || e->kind != SessionEvent::Kind::Stopped ||
        e->reason != StopReason::StopCommand)
      logEvent(*e);
  if (!events.empty()) emit sessionEvents(events);
  // The session changes its targets by itself too: the robot panel shows where they went.
  if (const JointVector targets = m_guidance->commandedJoints();
      targets.size() != m_polled_targets.size() || targets != m_polled_targets) {
    m_polled_targets = targets;
    emit targetsChanged();
  }
  updateMeasured();
  m_robot->poll();
  emit stateUpdated();
}

void SessionController::logEvent(const SessionEvent& e) {
  const QString message = QString::fromStdString(e.message);
  switch (e.kind) {
    case SessionEvent::Kind::Stopped:
      // A release is the operator letting go; Stop is logged where it is pressed.
      if (e.reason == StopReason::Released) return;
      if (e.reason != StopReason::StopCommand)
        log(Warning, tr("Smooth stop: %1").arg(message));
      else if (m_own_stops > 0)
        --m_own_stops;  // stop() logged it
      else {
        log(Warning, tr("Stop requested by a headset."));
        emit stopped();  // a replay ends on it as on the app's own Stop
      }
      return;
    case SessionEvent::Kind::ControlAcquired:
      if (message != "mouse") log(Info, tr("%1 takes control.").arg(message));
      return;
    case SessionEvent::Kind::ControlReleased:
      if (message != "mouse") log(Info, tr("%1 gives up control.").arg(message));
      return;
    case SessionEvent::Kind::RobotLinkChanged:
      return;  // poll() reports the link's state with its detail
    case SessionEvent::Kind::RobotChanged:
      m_own_stops = 0;  // the switch's stop settled every Stop before it
      return;           // loadModel() logs the model it loads
    case SessionEvent::Kind::CollisionBlocked:
    case SessionEvent::Kind::OperatorUnprotected:
      log(Warning, message);
      return;
    case SessionEvent::Kind::OperatorCleared:
      log(Info, message);
      return;
    case SessionEvent::Kind::DriftChecked:
      // A drift beyond the bound is logged with the placement going stale (below).
      if (!m_slot.session->placement().lastDrift() ||
          !m_slot.session->placement().lastDrift()->drifted)
        log(Info, tr("Drift check: %1.").arg(message));
      return;
    case SessionEvent::Kind::PlacementChanged:
      // Announced once, whoever changed it; the collision scene follows in the runner.
      if (!m_placement->sessionPlacementChanged()) return;
      if (m_slot.session->placement().kind() == Placement::Stale &&
          m_slot.session->placement().staleCause() == StaleCause::Drift)
        log(Warning, tr("Drift check: %1. The robot was stopped and the registration is stale; "
                        "headset input waits for a new accept.")
                         .arg(QString::fromStdString(m_slot.session->placement().staleReason())));
      else if (m_slot.session->placement().kind() == Placement::Stale)
        log(Warning, tr("The headset's world frame was reset: the robot was stopped and the "
                        "registration is stale; headset input waits for a new accept."));
      else if (m_slot.session->placement().kind() == Placement::Registered)
        log(Info,
            tr("A headset's registration was accepted: %1")
                .arg(QString::fromStdString(m_slot.session->placement().registrationQuality())));
      return;
  }
}

void SessionController::updateMeasured() {
  if (!m_slot.session) return;
  const KinematicModel& kin = m_slot.session->robot().kinematics();
  m_measured = m_slot.session->guidance().joints();
  m_tcp_speed_mps = 0.0;
  JointVector velocity;
  if (const RobotLink* link = m_slot.session->link().get()) {
    RobotState state;
    if (link->latestState(state) && state.valid && state.position.size() == kin.dof()) {
      m_measured = state.position;
      velocity = state.velocity;
    }
  }
  const bool moving =
      velocity.size() == kin.dof() && velocity.allFinite() && velocity.cwiseAbs().maxCoeff() > 0;
  // The tip's travel over 1 ms at the measured joint speeds (a numeric J·q̇); the forward
  // kinematics at the measured joints runs last, since measuredPoses() reads it.
  constexpr double kStepS = 1e-3;
  Eigen::Vector3d ahead = Eigen::Vector3d::Zero();
  if (moving) ahead = tipPose(kin, *m_measured_data, m_measured + kStepS * velocity).translation();
  const Eigen::Vector3d here = tipPose(kin, *m_measured_data, m_measured).translation();
  if (moving) m_tcp_speed_mps = (ahead - here).norm() / kStepS;
}

}  // namespace hg
