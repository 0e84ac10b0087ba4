#include "widgets/session_controller.hpp"

#include <QCoreApplication>
#include <QDateTime>
#include <algorithm>
#include <cctype>
#include <cmath>

#include "core/common/error.hpp"
#include "core/kinematics/home_pose.hpp"
#include "core/session/link_factory.hpp"
#include "widgets/number_format.hpp"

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
      m_placement(new PlacementAdapter(*this)),
      m_scans(new ScanAdapter(*this)),
      m_robot(new RobotLinkAdapter(*this)) {
  m_timer.setInterval(16);
  connect(&m_timer, &QTimer::timeout, this, &SessionController::poll);
  connect(m_scans, &ScanAdapter::scanChanged, this, &SessionController::refreshCollisionScan);
  if (m_options.poll_timer) m_timer.start();
}

SessionController::~SessionController() = default;

bool SessionController::loadModel(const std::filesystem::path& file,
                                  const std::vector<std::filesystem::path>& package_paths,
                                  std::string& error) {
  std::unique_ptr<Session> session;
  try {
    SessionSettings settings;
    settings.model_file = file;
    settings.model.packages.package_paths = package_paths;
    settings.motion.tcp_speed_cap_mps = m_tcp_cap_mps;
    settings.clock = m_options.clock;
    session = std::make_unique<Session>(settings);
  } catch (const std::exception& e) {
    error = e.what();
    log(Error, tr("Cannot load %1: %2")
                   .arg(QString::fromStdString(file.string()), QString::fromStdString(error)));
    return false;
  }
  const bool was_simulated = m_robot->isSimulated();
  const Eigen::Isometry3d T_world_base =
      m_session ? m_session->placement().T_world_base() : Eigen::Isometry3d::Identity();
  emit aboutToChangeModel();
  m_robot->sessionReplaced();
  m_runner.reset();                // it refers to the old session
  m_session = std::move(session);  // the old session detaches its link first
  m_runner = std::make_unique<SessionRunner>(*m_session);
  m_session->placement().setT_world_base(T_world_base);
  m_placement->sessionReplaced();  // the carried-over place is no news (modelChanged follows)
  m_session->guard().setCollisionEnabled(m_collision_checking);
  m_scene_scan_generation = 0;  // the new scene holds no scan yet
  refreshCollisionScan();
  m_model_file = file;
  m_measured_data = std::make_unique<KinematicData>(m_session->robot().kinematics());
  (void)m_session->commandJoints(homeJoints());
  const RobotModel& model = m_session->robot().model();
  log(Info, tr("Loaded %1 (%2 joints) from %3")
                .arg(QString::fromStdString(model.name))
                .arg(m_session->robot().kinematics().dof())
                .arg(QString::fromStdString(file.string())));
  for (const auto& warning : model.warnings) log(Warning, QString::fromStdString(warning));
  const HomePose home = homePose(model, m_session->robot().kinematics());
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

JointVector SessionController::commandedJoints() const {
  return m_session ? m_session->guidance().joints() : JointVector();
}

const std::vector<Eigen::Isometry3d>& SessionController::measuredPoses() const {
  static const std::vector<Eigen::Isometry3d> none;
  return m_measured_data ? m_measured_data->T_base_link : none;
}

bool SessionController::commandJoints(const JointVector& q) {
  if (!m_session) return false;
  if (const Result<void> sent = m_session->commandJoints(q); !sent) {
    const std::string why = sent.error().text();
    // A slider drag sends many: the log says it once until a command goes through.
    if (why != m_last_refusal)
      log(Warning, tr("Joint command refused: %1").arg(QString::fromStdString(why)));
    m_last_refusal = why;
    return false;
  }
  m_last_refusal.clear();
  emit targetsChanged();
  return true;
}

JointVector SessionController::homeJoints() const {
  if (!m_session) return {};
  return homePose(m_session->robot().model(), m_session->robot().kinematics()).q;
}

bool SessionController::home() {
  if (!commandJoints(homeJoints())) return false;
  log(Info, tr("Moving home."));
  return true;
}

GuidanceOutput SessionController::handFrame(double time_s, const Eigen::Vector3d& hand_base,
                                            bool hold, int link_frame) {
  if (!m_session) return {};
  const HandFrame frame{time_s, hand_base, hold, link_frame};
  const SessionInput input = m_session->handFrameInBase(kMouse, frame);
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
  if (!m_session) return {};
  const SessionDrag drag = m_session->dragInBase(kMouse, T_base_target, true);
  if (drag.refused && drag.why != m_last_refusal)
    log(Warning, tr("Mouse guidance refused: %1").arg(QString::fromStdString(drag.why)));
  m_last_refusal = drag.refused ? drag.why : std::string();
  const EndEffectorDragResult& result = drag.drag;
  emit dragResult(result);
  emit targetsChanged();
  return result;
}

void SessionController::release() {
  if (m_session) m_session->release(kMouse);
}

RobotLink* SessionController::beginReplay(std::string& why) {
  if (!m_session) {
    why = "no robot model is loaded";
    return nullptr;
  }
  return m_session->control().beginReplay(why);
}

void SessionController::endReplay() {
  if (!m_session) return;
  m_session->control().endReplay();
  emit targetsChanged();
}

void SessionController::stop() {
  if (!m_session) return;
  m_session->stop();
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

void SessionController::setGain(double gain) {
  if (!m_session) return;
  m_session->guidance().setGain(gain);
  emit guidanceSettingsChanged();
}

void SessionController::setZoneFactor(double factor) {
  if (!m_session) return;
  m_session->guidance().setZoneFactor(factor);
  emit guidanceSettingsChanged();
}

void SessionController::setFilterSettings(const HandFilterSettings& filter) {
  if (!m_session) return;
  m_session->guidance().setFilterSettings(filter);
  emit guidanceSettingsChanged();
}

void SessionController::setTcpSpeedCap(double cap_mps) {
  m_tcp_cap_mps = cap_mps;
  if (m_session) m_session->link().setTcpSpeedCap(cap_mps);
  emit guidanceSettingsChanged();
}

bool SessionController::startRecording(const RecorderSettings& settings, std::string& error) {
  if (!m_session) {
    error = tr("No robot model is loaded.").toStdString();
    return false;
  }
  const Result<void> started = m_session->link().startRecording(settings);
  if (!started) error = started.error().text();
  return started.has_value();
}

std::optional<Trajectory> SessionController::stopRecording() {
  return m_session ? m_session->link().stopRecording() : std::nullopt;
}

void SessionController::setCollisionChecking(bool on) {
  m_collision_checking = on;
  if (m_session) m_session->guard().setCollisionEnabled(on);
  log(Info, on ? tr("Collision checking on.") : tr("Collision checking off."));
}

bool SessionController::collisionScanActive() const {
  return m_collision_checking && m_runner &&
         m_runner->scene().status() == CollisionScene::Status::InPlace;
}

void SessionController::refreshCollisionScan() {
  if (!m_runner || m_scans->generation() == m_scene_scan_generation) return;
  m_scene_scan_generation = m_scans->generation();
  const ScanData& scan = m_scans->scan();
  if (scan.empty())
    m_runner->scene().clearScan();
  else
    m_runner->scene().setScan(scan.points);
}

void SessionController::logSceneReport(const CollisionSceneReport& report) {
  if (!report.ok) {
    log(Warning, tr("Collision checking: %1").arg(QString::fromStdString(report.error)));
    return;
  }
  if (report.with_scan)
    log(Info, tr("Collision checking against the scan (%1 points): motion slows near it and stops "
                 "short of it.")
                  .arg(report.scan_points));
}

void SessionController::log(Level level, const QString& text) {
  const QString prefix = level == Error ? tr("error: ") : level == Warning ? tr("warning: ") : "";
  m_messages << QDateTime::currentDateTime().toString("hh:mm:ss ") + prefix + text;
  if (m_messages.size() > kMaxMessages) m_messages.removeFirst();
  emit messageLogged(level, m_messages.back());
}

void SessionController::poll() {
  if (!m_session) return;
  const std::vector<SessionEvent> events = m_runner->step();
  if (const auto report = m_runner->scene().takeReport()) logSceneReport(*report);
  if (const auto cycle = m_runner->scene().takeCycleCheckReport()) {
    const double cm = cycle->resolution_m * 100.0;
    if (cycle->ok)
      log(Info, tr("Per-cycle scan check on (%1 cm field).")
                    .arg(localNumber(cm, std::abs(cm - std::round(cm)) < 1e-9 ? 0 : 1)));
    else
      log(Warning,
          tr("Per-cycle scan check not built: %1").arg(QString::fromStdString(cycle->error)));
  }
  for (const SessionEvent& e : events) logEvent(e);
  if (!events.empty()) emit sessionEvents(events);
  // The session changes its targets by itself too: the robot panel shows where they went.
  if (const JointVector targets = commandedJoints();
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
      return;  // loadModel() logs the model it loads
    case SessionEvent::Kind::CollisionBlocked:
    case SessionEvent::Kind::OperatorUnprotected:
      log(Warning, message);
      return;
    case SessionEvent::Kind::OperatorCleared:
      log(Info, message);
      return;
    case SessionEvent::Kind::DriftChecked:
      // A drift beyond the bound is logged with the placement going stale (below).
      if (!m_session->placement().lastDrift() || !m_session->placement().lastDrift()->drifted)
        log(Info, tr("Drift check: %1.").arg(message));
      return;
    case SessionEvent::Kind::PlacementChanged:
      // Announced once, whoever changed it; the collision scene follows in the runner.
      if (!m_placement->sessionPlacementChanged()) return;
      if (m_session->placement().kind() == Placement::Stale &&
          m_session->placement().staleCause() == StopReason::Drift)
        log(Warning, tr("Drift check: %1. The robot was stopped and the registration is stale; "
                        "headset input waits for a new accept.")
                         .arg(QString::fromStdString(m_session->placement().staleReason())));
      else if (m_session->placement().kind() == Placement::Stale)
        log(Warning, tr("The headset's world frame was reset: the robot was stopped and the "
                        "registration is stale; headset input waits for a new accept."));
      else if (m_session->placement().kind() == Placement::Registered)
        log(Info, tr("A headset's registration was accepted: %1")
                      .arg(QString::fromStdString(m_session->placement().registrationQuality())));
      return;
  }
}

void SessionController::updateMeasured() {
  if (!m_session) return;
  const KinematicModel& kin = m_session->robot().kinematics();
  m_measured = m_session->guidance().joints();
  m_tcp_speed_mps = 0.0;
  JointVector velocity;
  if (const RobotLink* link = m_session->link().get()) {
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
