#include "widgets/panels/registration_panel.hpp"

#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalBlocker>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>
#include <cmath>

#include "bridge/headset_server_adapter.hpp"
#include "bridge/number_format.hpp"
#include "bridge/registration_job.hpp"
#include "bridge/session_controller.hpp"
#include "server/headset_server.hpp"
#include "widgets/panels/collapsible_section.hpp"
#include "widgets/panels/registration_results.hpp"
#include "widgets/panels/registration_settings_form.hpp"

namespace hg {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

void makePoseRows(QWidget* parent, QFormLayout* form, QDoubleSpinBox* boxes[4]) {
  const char* labels[4] = {QT_TRANSLATE_NOOP("hg::RegistrationPanel", "X:"),
                           QT_TRANSLATE_NOOP("hg::RegistrationPanel", "Y:"),
                           QT_TRANSLATE_NOOP("hg::RegistrationPanel", "Z:"),
                           QT_TRANSLATE_NOOP("hg::RegistrationPanel", "Yaw:")};
  for (int i = 0; i < 4; ++i) {
    boxes[i] = new QDoubleSpinBox(parent);
    boxes[i]->setDecimals(1);
    boxes[i]->setRange(i < 3 ? -20000.0 : -180.0, i < 3 ? 20000.0 : 180.0);
    boxes[i]->setSingleStep(i < 3 ? 10.0 : 1.0);
    boxes[i]->setSuffix(i < 3 ? RegistrationPanel::tr(" mm") : RegistrationPanel::tr("°"));
    boxes[i]->setKeyboardTracking(false);
    form->addRow(RegistrationPanel::tr(labels[i]), boxes[i]);
  }
}

double yawOf(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

const TriangleMesh* uploadedMesh(const HeadsetServerAdapter* headset) {
  if (!headset || !headset->server()) return nullptr;
  const auto& mesh = headset->server()->hub().uploadedMesh();
  return mesh && !mesh->empty() ? &*mesh : nullptr;
}

}  // namespace

RegistrationPanel::RegistrationPanel(SessionController& controller, QWidget* parent)
    : QWidget(parent), m_controller(controller) {
  auto* layout = new QVBoxLayout(this);
  auto* scan_box = new QGroupBox(tr("Scan (world frame)"), this);
  auto* scan_layout = new QVBoxLayout(scan_box);
  m_scan = new QLabel(scan_box);
  m_scan->setWordWrap(true);
  auto* open_scan = new QPushButton(tr("Open Scan…"), scan_box);
  open_scan->setObjectName("registration_open_scan");
  open_scan->setToolTip(tr("Load a spatial scan: PLY, OBJ, STL or PCD"));
  m_headset_mesh = new QPushButton(tr("Use Headset Mesh"), scan_box);
  m_headset_mesh->setToolTip(tr("Take the spatial mesh the connected headset uploaded"));
  auto* scan_buttons = new QHBoxLayout;
  scan_buttons->addWidget(open_scan);
  scan_buttons->addWidget(m_headset_mesh);
  scan_layout->addWidget(m_scan);
  scan_layout->addLayout(scan_buttons);
  layout->addWidget(scan_box);

  auto* seed_box = new QGroupBox(tr("Seed pose (world frame)"), this);
  seed_box->setToolTip(
      tr("Place the seed cube on the robot base in the scan: it is the initial "
         "guess for registration. Drag its arrows or ring in the 3D view."));
  auto* seed_form = new QFormLayout(seed_box);
  makePoseRows(seed_box, seed_form, m_seed);
  layout->addWidget(seed_box);

  auto* run_box = new QGroupBox(tr("Registration"), this);
  auto* run = new QVBoxLayout(run_box);
  m_register = new QPushButton(tr("Register Robot to Scan"), run_box);
  m_register->setToolTip(
      tr("Align the robot model, at its current joints, to the scan, starting "
         "from the seed pose"));
  m_cancel = new QPushButton(tr("Cancel"), run_box);
  m_register->setObjectName("registration_register");
  m_cancel->setObjectName("registration_cancel");
  m_progress = new QProgressBar(run_box);
  m_progress->setRange(0, 100);
  m_result = new QLabel(run_box);
  m_result->setObjectName("registration_result");
  m_result->setWordWrap(true);
  m_result->setTextInteractionFlags(Qt::TextSelectableByMouse);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(m_register, 1);
  buttons->addWidget(m_cancel);
  run->addLayout(buttons);
  run->addWidget(m_progress);
  // The verdict and the decision on it, then the figures behind it.
  run->addWidget(m_result);
  m_accept = new QPushButton(tr("Accept"), run_box);
  m_accept->setToolTip(tr("Use this pose: headset input may then move the real robot"));
  m_reject = new QPushButton(tr("Reject"), run_box);
  m_accept->setObjectName("registration_accept");
  m_reject->setObjectName("registration_reject");
  m_reject->setToolTip(tr("Discard this pose and go back to the placement before the run"));
  auto* decide = new QHBoxLayout;
  decide->addWidget(m_accept);
  decide->addWidget(m_reject);
  run->addLayout(decide);
  m_results = new RegistrationResults(run_box);
  run->addWidget(m_results);
  layout->addWidget(run_box);

  // The method and the gate's thresholds: folded away until asked for.
  m_settings = new RegistrationSettingsForm;
  m_advanced = new CollapsibleSection(tr("Advanced"), m_settings, this);
  m_advanced->header()->setToolTip(tr("The registration method and the quality gate's thresholds"));
  layout->addWidget(m_advanced);

  auto* place_box = new QGroupBox(tr("Manual placement (teleoperation mode)"), this);
  place_box->setToolTip(
      tr("Typing a placement here is the operator's explicit choice of teleoperation mode: "
         "it references the robot without a registration"));
  auto* place_form = new QFormLayout(place_box);
  makePoseRows(place_box, place_form, m_place);
  m_scale = new QDoubleSpinBox(place_box);
  m_scale->setRange(0.05, 20.0);
  m_scale->setDecimals(2);
  m_scale->setSingleStep(0.1);
  m_scale->setKeyboardTracking(false);
  m_scale->setToolTip(
      tr("Display scale of the robot hologram for teleoperation; hand motion is "
         "scaled back into the robot's own size"));
  place_form->addRow(tr("Display scale:"), m_scale);
  auto* to_seed = new QPushButton(tr("Place Robot at Seed"), place_box);
  to_seed->setObjectName("registration_place_at_seed");
  place_form->addRow(to_seed);
  layout->addWidget(place_box);

  m_rule = new QLabel(this);
  m_rule->setWordWrap(true);
  layout->addWidget(m_rule);
  layout->addStretch(1);

  m_job = new RegistrationJob(this);
  m_poll = new QTimer(this);
  m_poll->setInterval(100);
  connect(m_poll, &QTimer::timeout, this, &RegistrationPanel::showProgress);
  connect(m_register, &QPushButton::clicked, this, [this] { startRegistration(); });
  connect(m_cancel, &QPushButton::clicked, m_job, &RegistrationJob::cancel);
  connect(m_job, &RegistrationJob::finished, this, &RegistrationPanel::registrationFinished);
  connect(m_accept, &QPushButton::clicked, this, [this] { acceptResult(); });
  connect(m_reject, &QPushButton::clicked, this, [this] { rejectResult(); });
  connect(open_scan, &QPushButton::clicked, this, [this] {
    const QString file =
        QFileDialog::getOpenFileName(this, tr("Open Spatial Scan"), QString(),
                                     tr("Scans (*.ply *.pcd *.obj *.stl);;All files (*)"));
    std::string error;
    if (!file.isEmpty()) m_controller.scans().load(file.toStdString(), error);
  });
  connect(m_headset_mesh, &QPushButton::clicked, this, [this] { useHeadsetMesh(); });

  for (QDoubleSpinBox* box : m_seed)
    connect(box, &QDoubleSpinBox::valueChanged, this, &RegistrationPanel::applySeed);
  for (QDoubleSpinBox* box : m_place)
    connect(box, &QDoubleSpinBox::valueChanged, this, &RegistrationPanel::applyPlacement);
  connect(m_scale, &QDoubleSpinBox::valueChanged, &controller,
          [this](double s) { m_controller.placement().setDisplayScale(s); });
  connect(to_seed, &QPushButton::clicked, &controller, [this] {
    m_controller.placement().placeManually(T_world_seed(m_controller.placement().seed()));
  });
  connect(&controller.placement(), &PlacementAdapter::seedChanged, this,
          &RegistrationPanel::showSeed);
  connect(&controller.placement(), &PlacementAdapter::placementChanged, this,
          &RegistrationPanel::showPlacement);
  connect(&controller, &SessionController::modelChanged, this, &RegistrationPanel::showPlacement);
  connect(&controller.scans(), &ScanAdapter::scanChanged, this, &RegistrationPanel::showScan);
  connect(&controller.robot(), &RobotLinkAdapter::linkChanged, this, &RegistrationPanel::showRule);
  connect(&controller, &SessionController::stateUpdated, this, [this] {
    m_headset_mesh->setEnabled(uploadedMesh(m_headset) != nullptr && !m_job->running());
  });
  connect(&controller, &SessionController::sessionEvents, this,
          [this](const std::vector<SessionEvent>& events) {
            for (const SessionEvent& e : events)
              if (e.kind == SessionEvent::Kind::DriftChecked) return showRule();
          });
  showSeed();
  showPlacement();
  showScan();
  updateDecisionButtons();
  m_headset_mesh->setEnabled(false);
}

void RegistrationPanel::setHeadset(HeadsetServerAdapter* headset) { m_headset = headset; }

bool RegistrationPanel::useHeadsetMesh() {
  const TriangleMesh* mesh = uploadedMesh(m_headset);
  if (!mesh) {
    m_controller.log(SessionController::Warning, tr("No headset has uploaded a mesh yet."));
    return false;
  }
  m_controller.scans().setMesh(*mesh, tr("headset mesh").toStdString());
  return true;
}

void RegistrationPanel::showSeed() {
  const CellSeed& seed = m_controller.placement().seed();
  for (int i = 0; i < 4; ++i) {
    const QSignalBlocker block(m_seed[i]);
    m_seed[i]->setValue(i < 3 ? seed.position_m[i] * 1000.0 : seed.yaw_rad / kDeg);
  }
}

void RegistrationPanel::showPlacement() {
  const Eigen::Isometry3d& T = m_controller.placement().T_world_base();
  for (int i = 0; i < 4; ++i) {
    const QSignalBlocker block(m_place[i]);
    m_place[i]->setValue(i < 3 ? T.translation()[i] * 1000.0 : yawOf(T.linear()) / kDeg);
  }
  const QSignalBlocker block(m_scale);
  m_scale->setValue(m_controller.placement().displayScale());
  showRule();
}

void RegistrationPanel::showRule() {
  const Session* session = m_controller.session();
  if (!session) {
    m_rule->setText(tr("No robot model loaded."));
    return;
  }
  QString how;
  switch (session->placement().kind()) {
    case Placement::None:
      how = tr("The robot is not referenced to the scan.");
      break;
    case Placement::Registered:
      how = tr("Registration accepted (%1).")
                .arg(QString::fromStdString(session->placement().registrationQuality()));
      if (const auto& drift = session->placement().lastDrift())
        how += QLatin1Char(' ') + tr("Last drift check: the spatial map moved %1 mm / %2° under "
                                     "the robot, within the bound.")
                                      .arg(localNumber(1000.0 * drift->translation_m, 1),
                                           localNumber(drift->rotation_rad / kDeg, 2));
      break;
    case Placement::Manual:
      how = tr("Placed by hand (teleoperation mode).");
      break;
    case Placement::Unverified:
      how = tr("Registration restored from the cell file (%1), not verified in this session.")
                .arg(QString::fromStdString(session->placement().registrationQuality()));
      break;
    case Placement::Stale:
      if (session->placement().staleCause() == StaleCause::Drift &&
          session->placement().lastDrift())
        how = tr("The spatial map moved %1 mm / %2° under the robot: the registration is stale.")
                  .arg(localNumber(1000.0 * session->placement().lastDrift()->translation_m, 1),
                       localNumber(session->placement().lastDrift()->rotation_rad / kDeg, 2));
      else
        how = tr("The headset's world frame was reset: the registration is stale.");
      break;
  }
  const std::string why = session->placement().worldInputRefusal();
  m_rule->setText(
      why.empty() ? tr("%1 Headset input may move the robot.").arg(how)
                  : tr("%1 Headset input is blocked: %2").arg(how, QString::fromStdString(why)));
}

QString RegistrationPanel::ruleText() const { return m_rule->text(); }

void RegistrationPanel::showScan() {
  const ScanData& scan = m_controller.scans().scan();
  const bool can_register = !scan.empty() && m_controller.hasSession() && !m_job->running();
  // A focused button that is disabled or hidden hands the focus to the next widget in the chain
  // (the Manual placement X box, where a key press would move the robot's placement): Register
  // and Cancel pass it to each other instead.
  if (can_register) m_register->setEnabled(true);
  showProgress();
  if (!can_register) {
    if (m_register->hasFocus() && m_cancel->isVisible()) m_cancel->setFocus(Qt::OtherFocusReason);
    m_register->setEnabled(false);
  }
  m_scan->setText(scan.empty() ? tr("No scan loaded: open one to register the robot to it.")
                               : tr("%1 — %2 %3")
                                     .arg(QString::fromStdString(scan.file.filename().string()))
                                     .arg(scan.points.size())
                                     .arg(scan.isMesh() ? tr("vertices") : tr("points")));
}

bool RegistrationPanel::startRegistration() {
  std::string error;
  if (m_pending) rejectResult();
  m_pending_settings = m_settings->settings();
  if (!m_job->start(m_controller, m_pending_settings, error)) {
    m_result->setText(tr("Cannot register: %1").arg(QString::fromStdString(error)));
    return false;
  }
  m_controller.log(SessionController::Info, tr("Registering the robot to the scan…"));
  m_result->setText(tr("Registering…"));
  m_results->clear();
  m_shown.reset();
  m_poll->start();
  showScan();
  return true;
}

QString RegistrationPanel::resultText() const { return m_result->text(); }

QString RegistrationPanel::summary(const RegistrationResult& r, const RegistrationSettings& s,
                                   bool awaiting_decision) {
  const QString verdict = !r.gate.accepted    ? tr("fails the gate: %1").arg(gateReasonText(r, s))
                          : awaiting_decision ? tr("passes the gate: Accept or Reject it")
                                              : tr("passes the gate");
  const QString line = tr("RMS %1 mm, fitness %2, overlap %3, %4 ms — %5")
                           .arg(localNumber(r.rms_mm, 1), localNumber(r.fitness, 2),
                                localNumber(r.overlap, 2), localNumber(r.total_ms, 0), verdict);
  const QString second_view = secondViewText(r);
  return second_view.isEmpty() ? line : tr("%1; %2").arg(line, second_view);
}

void RegistrationPanel::showProgress() {
  const bool running = m_job->running();
  if (!running && m_cancel->hasFocus()) keepFocusInRun();
  m_progress->setVisible(running);
  m_cancel->setVisible(running);
  m_settings->setEnabled(!running);
  if (running) {
    m_progress->setValue(static_cast<int>(m_job->progress() * 100));
    m_progress->setFormat(m_job->stage() + " %p%");
  }
}

void RegistrationPanel::registrationFinished(const RegistrationJobResult& result) {
  m_poll->stop();
  const RegistrationResult& r = result.registration;
  QString text;
  if (r.status == RegistrationStatus::Cancelled) {
    text = tr("Registration cancelled.");
  } else if (r.status == RegistrationStatus::InvalidInput) {
    text = tr("Registration failed: %1").arg(QString::fromStdString(r.message));
  } else {
    text = summary(r, result.settings, true);
  }
  m_result->setText(text);
  m_controller.log(r.status == RegistrationStatus::Ok && r.gate.accepted
                       ? SessionController::Info
                       : SessionController::Warning,
                   tr("Registration: %1").arg(text));
  if (r.status == RegistrationStatus::Ok) {
    // Preview: the hologram moves to the result (which unlocks nothing) and the scan shows
    // its distance to the model; Reject puts both back.
    m_previous.placement = m_controller.placement().current();
    m_previous.colors = m_controller.scans().scan().colors;
    m_pending = r;
    m_pending_settings = result.settings;
    m_results->show(r, result.settings);
    m_shown = r;
    m_controller.placement().setT_world_base(r.T_world_base);
    m_previous.coloring = m_controller.scans().coloring();
    if (!result.colors.empty())
      m_controller.scans().setColors(result.colors, ScanColoring::Distance);
  }
  updateDecisionButtons();
  showScan();
  showRule();
}

void RegistrationPanel::showRestoredResult(const std::optional<RegistrationResult>& result) {
  m_pending.reset();
  m_shown.reset();
  m_results->clear();
  m_result->clear();
  if (result) {
    const RegistrationSettings settings = m_settings->settings();
    RegistrationResult r = *result;
    r.gate = qualityGate(r, settings);
    m_shown = r;
    m_results->show(r, settings);
    m_result->setText(tr("From the cell file: %1").arg(summary(r, settings, false)));
  }
  updateDecisionButtons();
}

bool RegistrationPanel::acceptResult() {
  if (!m_pending || !m_pending->gate.accepted) return false;
  const RegistrationResult r = *m_pending;
  m_pending.reset();
  const QString quality =
      tr("RMS %1 mm, fitness %2").arg(localNumber(r.rms_mm, 1), localNumber(r.fitness, 2));
  RobotPlacement accepted = registeredPlacement(r);
  accepted.quality = quality.toStdString();  // as the operator read it
  m_controller.placement().acceptRegistration(accepted);
  m_result->setText(tr("Accepted: %1").arg(summary(r, m_pending_settings, false)));
  m_controller.log(SessionController::Info, tr("Registration accepted: %1").arg(quality));
  updateDecisionButtons();
  showRule();
  return true;
}

bool RegistrationPanel::rejectResult() {
  if (!m_pending) return false;
  const RegistrationResult r = *m_pending;
  m_pending.reset();
  PlacementAdapter& placement = m_controller.placement();
  const RobotPlacement& previous = m_previous.placement;
  switch (previous.kind) {
    case Placement::Registered:
      placement.acceptRegistration(previous);
      break;
    case Placement::Manual:
      placement.placeManually(previous.T_world_base);
      break;
    case Placement::Stale:  // a stale place is not put back: the robot is unplaced (stricter)
      placement.setT_world_base(previous.T_world_base);
      break;
    case Placement::Unverified:
      placement.restoreRegistration(previous);
      break;
    case Placement::None:
      placement.setT_world_base(previous.T_world_base);
      break;
  }
  m_controller.scans().setColors(m_previous.colors, m_previous.coloring);
  m_result->setText(tr("Rejected: %1").arg(summary(r, m_pending_settings, false)));
  m_controller.log(SessionController::Info, tr("Registration rejected."));
  updateDecisionButtons();
  showRule();
  return true;
}

void RegistrationPanel::updateDecisionButtons() {
  const bool can_accept = m_pending && m_pending->gate.accepted;
  const bool can_reject = m_pending.has_value();
  if ((m_accept->hasFocus() && !can_accept) || (m_reject->hasFocus() && !can_reject))
    keepFocusInRun();
  m_accept->setEnabled(can_accept);
  m_reject->setEnabled(can_reject);
}

void RegistrationPanel::keepFocusInRun() {
  // On Register when it can take it, else on the panel itself: anywhere but the next spin box.
  if (m_register->isEnabled())
    m_register->setFocus(Qt::OtherFocusReason);
  else
    setFocus(Qt::OtherFocusReason);
}

void RegistrationPanel::applySeed() {
  CellSeed seed;
  seed.position_m =
      Eigen::Vector3d(m_seed[0]->value(), m_seed[1]->value(), m_seed[2]->value()) / 1000.0;
  seed.yaw_rad = m_seed[3]->value() * kDeg;
  m_controller.placement().setSeed(seed);
}

void RegistrationPanel::applyPlacement() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() =
      Eigen::Vector3d(m_place[0]->value(), m_place[1]->value(), m_place[2]->value()) / 1000.0;
  T.linear() =
      Eigen::AngleAxisd(m_place[3]->value() * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  if (m_pending) rejectResult();
  m_controller.placement().placeManually(T);
}

}  // namespace hg
