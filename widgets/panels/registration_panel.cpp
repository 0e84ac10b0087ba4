#include "widgets/panels/registration_panel.hpp"

#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalBlocker>
#include <QTimer>
#include <QVBoxLayout>
#include <cmath>

#include "widgets/registration_job.hpp"
#include "widgets/session_controller.hpp"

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

}  // namespace

RegistrationPanel::RegistrationPanel(SessionController& controller, QWidget* parent)
    : QWidget(parent), m_controller(controller) {
  auto* layout = new QVBoxLayout(this);
  auto* seed_box = new QGroupBox(tr("Seed pose (world frame)"), this);
  seed_box->setToolTip(
      tr("Place the seed cube on the robot base in the scan: it is the initial "
         "guess for registration. Drag its arrows or ring in the 3D view."));
  auto* seed_form = new QFormLayout(seed_box);
  makePoseRows(seed_box, seed_form, m_seed);
  layout->addWidget(seed_box);

  auto* place_box = new QGroupBox(tr("Robot placement (T_world_base)"), this);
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
  place_form->addRow(to_seed);
  layout->addWidget(place_box);

  auto* run_box = new QGroupBox(tr("Registration"), this);
  auto* run = new QVBoxLayout(run_box);
  m_register = new QPushButton(tr("Register Robot to Scan"), run_box);
  m_register->setToolTip(
      tr("Align the robot model, at its current joints, to the scan, starting "
         "from the seed pose"));
  m_cancel = new QPushButton(tr("Cancel"), run_box);
  m_progress = new QProgressBar(run_box);
  m_progress->setRange(0, 100);
  m_result = new QLabel(run_box);
  m_result->setWordWrap(true);
  m_result->setTextInteractionFlags(Qt::TextSelectableByMouse);
  m_scan = new QLabel(run_box);
  m_scan->setWordWrap(true);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(m_register, 1);
  buttons->addWidget(m_cancel);
  run->addWidget(m_scan);
  run->addLayout(buttons);
  run->addWidget(m_progress);
  run->addWidget(m_result);
  layout->addWidget(run_box);
  m_job = new RegistrationJob(this);
  m_poll = new QTimer(this);
  m_poll->setInterval(100);
  connect(m_poll, &QTimer::timeout, this, &RegistrationPanel::showProgress);
  connect(m_register, &QPushButton::clicked, this, [this] { startRegistration(); });
  connect(m_cancel, &QPushButton::clicked, m_job, &RegistrationJob::cancel);
  connect(m_job, &RegistrationJob::finished, this, &RegistrationPanel::registrationFinished);
  layout->addStretch(1);

  for (QDoubleSpinBox* box : m_seed)
    connect(box, &QDoubleSpinBox::valueChanged, this, &RegistrationPanel::applySeed);
  for (QDoubleSpinBox* box : m_place)
    connect(box, &QDoubleSpinBox::valueChanged, this, &RegistrationPanel::applyPlacement);
  connect(m_scale, &QDoubleSpinBox::valueChanged, &controller,
          [this](double s) { m_controller.placement().setDisplayScale(s); });
  connect(to_seed, &QPushButton::clicked, &controller, [this] {
    m_controller.placement().placeManually(m_controller.placement().seed().T_world_seed());
  });
  connect(&controller.placement(), &PlacementAdapter::seedChanged, this,
          &RegistrationPanel::showSeed);
  connect(&controller.placement(), &PlacementAdapter::placementChanged, this,
          &RegistrationPanel::showPlacement);
  connect(&controller, &SessionController::modelChanged, this, &RegistrationPanel::showPlacement);
  connect(&controller.scans(), &ScanAdapter::scanChanged, this, &RegistrationPanel::showScan);
  showSeed();
  showPlacement();
  showScan();
}

void RegistrationPanel::showSeed() {
  const SeedPose& seed = m_controller.placement().seed();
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
}

void RegistrationPanel::showScan() {
  const ScanData& scan = m_controller.scans().scan();
  m_register->setEnabled(!scan.empty() && m_controller.hasSession() && !m_job->running());
  showProgress();
  m_scan->setText(scan.empty() ? tr("No scan loaded: open one to register the robot to it.")
                               : tr("Scan: %1 — %2 %3")
                                     .arg(QString::fromStdString(scan.file.filename().string()))
                                     .arg(scan.points.size())
                                     .arg(scan.isMesh() ? tr("vertices") : tr("points")));
}

bool RegistrationPanel::startRegistration() {
  std::string error;
  if (!m_job->start(m_controller, error)) {
    m_result->setText(tr("Cannot register: %1").arg(QString::fromStdString(error)));
    return false;
  }
  m_controller.log(SessionController::Info, tr("Registering the robot to the scan…"));
  m_result->setText(tr("Registering…"));
  m_poll->start();
  showScan();
  return true;
}

QString RegistrationPanel::resultText() const { return m_result->text(); }

void RegistrationPanel::showProgress() {
  const bool running = m_job->running();
  m_progress->setVisible(running);
  m_cancel->setVisible(running);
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
    text =
        tr("RMS %1 mm, fitness %2, overlap %3, %4 ms — %5")
            .arg(r.rms_mm, 0, 'f', 1)
            .arg(r.fitness, 0, 'f', 2)
            .arg(r.overlap, 0, 'f', 2)
            .arg(r.total_ms, 0, 'f', 0)
            .arg(r.gate.accepted ? tr("accepted")
                                 : tr("rejected: %1").arg(QString::fromStdString(r.gate.reason)));
  }
  m_result->setText(text);
  const bool accepted = r.status == RegistrationStatus::Ok && r.gate.accepted;
  m_controller.log(accepted ? SessionController::Info : SessionController::Warning,
                   tr("Registration: %1").arg(text));
  if (accepted) {
    m_controller.placement().acceptRegistration(r.T_world_base, text.toStdString());
    if (!result.colors.empty()) m_controller.scans().setColors(result.colors);
  }
  showScan();
}

void RegistrationPanel::applySeed() {
  SeedPose seed;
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
  m_controller.placement().placeManually(T);
}

}  // namespace hg
