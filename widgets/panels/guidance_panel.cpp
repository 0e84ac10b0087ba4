#include "widgets/panels/guidance_panel.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QLabel>
#include <QSignalBlocker>
#include <QVBoxLayout>
#include <cmath>

#include "bridge/number_format.hpp"
#include "bridge/session_controller.hpp"
#include "widgets/panels/joint_bars.hpp"
#include "widgets/panels/live_motion_view.hpp"
#include "widgets/panels/spin_boxes.hpp"

namespace hg {
namespace {

QDoubleSpinBox* spinBox(QWidget* parent, double lo, double hi, double step, int decimals,
                        const QString& suffix = {}) {
  return makeSpinBox(parent, lo, hi, step, decimals, suffix);
}

/// "joint_a3" → "A3": short labels for the bars.
QString shortName(const std::string& joint) {
  QString name = QString::fromStdString(joint);
  if (name.startsWith("joint_")) name = name.mid(6);
  return name.size() <= 3 ? name.toUpper() : name.left(4);
}

}  // namespace

GuidancePanel::GuidancePanel(SessionController& controller, QWidget* parent)
    : QWidget(parent), m_controller(controller) {
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  m_mode = new QComboBox(this);
  m_mode->addItem(tr("Link push/pull"));
  m_mode->addItem(tr("End-effector drag"));
  m_mode->setToolTip(
      tr("Push/pull: press on a link and drag it. End-effector drag: drag the "
         "sphere at the tool, or its rings to rotate it."));
  m_gain = spinBox(this, 0.05, 5.0, 0.1, 2);
  m_gain->setToolTip(tr("Motion scaling factor K (paper Eq. 4)"));
  m_zone = spinBox(this, 1.0, 3.0, 0.05, 2);
  m_zone->setToolTip(tr("Inflation of each link's convex hull into its active zone"));
  m_tcp_cap = spinBox(this, 0.0, 2000.0, 10.0, 0, tr(" mm/s"));
  m_tcp_cap->setSpecialValueText(tr("off"));
  m_tcp_cap->setToolTip(tr("TCP speed cap while guiding (ISO 10218 reduced speed: 250 mm/s)"));
  form->addRow(tr("Mode:"), m_mode);
  form->addRow(tr("Gain K:"), m_gain);
  form->addRow(tr("Zone factor:"), m_zone);
  form->addRow(tr("TCP speed cap:"), m_tcp_cap);
  layout->addLayout(form);

  auto* filter_box = new QGroupBox(tr("Hand filter"), this);
  auto* filter = new QFormLayout(filter_box);
  m_one_euro = new QCheckBox(tr("One Euro filter"), filter_box);
  m_min_cutoff = spinBox(filter_box, 0.01, 30.0, 0.1, 2, tr(" Hz"));
  m_beta = spinBox(filter_box, 0.0, 100.0, 0.5, 2);
  m_deadband = spinBox(filter_box, 0.0, 50.0, 0.5, 1, tr(" mm"));
  m_max_jump = spinBox(filter_box, 1.0, 1000.0, 5.0, 0, tr(" mm"));
  m_max_jump->setToolTip(tr("A larger jump between two hand frames is ignored as a glitch"));
  filter->addRow(m_one_euro);
  filter->addRow(tr("Min. cutoff:"), m_min_cutoff);
  filter->addRow(tr("Beta:"), m_beta);
  filter->addRow(tr("Deadband:"), m_deadband);
  filter->addRow(tr("Max. jump:"), m_max_jump);
  layout->addWidget(filter_box);

  auto* feedback_box = new QGroupBox(tr("Last frame"), this);
  auto* feedback = new QVBoxLayout(feedback_box);
  m_bars = new JointBars(feedback_box);
  m_feedback = new QLabel(tr("Nothing held."), feedback_box);
  m_feedback->setWordWrap(true);
  feedback->addWidget(m_bars);
  feedback->addWidget(m_feedback);
  layout->addWidget(feedback_box);
  auto* live_box = new QGroupBox(tr("Live"), this);
  auto* live = new QVBoxLayout(live_box);
  m_live = new LiveMotionView(controller, live_box);
  live->addWidget(m_live);
  layout->addWidget(live_box, 1);

  connect(m_mode, &QComboBox::currentIndexChanged, &controller, [this](int index) {
    m_controller.setMode(index == 1 ? GuidanceMode::EndEffectorDrag : GuidanceMode::LinkPushPull);
  });
  connect(m_gain, &QDoubleSpinBox::valueChanged, &controller,
          [this](double v) { m_controller.guidance().setGain(v); });
  connect(m_zone, &QDoubleSpinBox::valueChanged, &controller,
          [this](double v) { m_controller.guidance().setZoneFactor(v); });
  connect(m_tcp_cap, &QDoubleSpinBox::valueChanged, &controller,
          [this](double v) { m_controller.robot().setTcpSpeedCap(v / 1000.0); });
  connect(m_one_euro, &QCheckBox::toggled, this, &GuidancePanel::applyFilter);
  for (QDoubleSpinBox* box : {m_min_cutoff, m_beta, m_deadband, m_max_jump})
    connect(box, &QDoubleSpinBox::valueChanged, this, &GuidancePanel::applyFilter);
  connect(&controller, &SessionController::modelChanged, this, &GuidancePanel::showSettings);
  connect(&controller, &SessionController::modeChanged, this, &GuidancePanel::showSettings);
  connect(&controller.guidance(), &GuidanceAdapter::settingsChanged, this,
          &GuidancePanel::showSettings);
  connect(&controller.robot(), &RobotLinkAdapter::speedCapChanged, this,
          &GuidancePanel::showSettings);
  connect(&controller, &SessionController::guidanceFrame, this, &GuidancePanel::showFrame);
  connect(&controller, &SessionController::dragResult, this, &GuidancePanel::showDrag);
  showSettings();
}

QString GuidancePanel::feedbackText() const { return m_feedback->text(); }

void GuidancePanel::showSettings() {
  const Session* session = m_controller.session();
  const QSignalBlocker blockers[] = {
      QSignalBlocker(m_mode),     QSignalBlocker(m_gain),       QSignalBlocker(m_zone),
      QSignalBlocker(m_one_euro), QSignalBlocker(m_min_cutoff), QSignalBlocker(m_beta),
      QSignalBlocker(m_deadband), QSignalBlocker(m_max_jump),   QSignalBlocker(m_tcp_cap)};
  m_mode->setCurrentIndex(m_controller.mode() == GuidanceMode::EndEffectorDrag ? 1 : 0);
  m_tcp_cap->setValue(std::max(0.0, m_controller.robot().tcpSpeedCap() * 1000.0));
  setEnabled(session != nullptr);
  if (!session) return;
  const GuidanceSettings& s = session->guidance().settings();
  m_gain->setValue(s.push_pull.gain);
  m_zone->setValue(s.zone_factor);
  m_one_euro->setChecked(s.filter.one_euro);
  m_min_cutoff->setValue(s.filter.min_cutoff_hz);
  m_beta->setValue(s.filter.beta);
  m_deadband->setValue(s.filter.deadband_m * 1000.0);
  m_max_jump->setValue(std::isfinite(s.filter.max_jump_m) ? s.filter.max_jump_m * 1000.0 : 1000.0);
  for (QDoubleSpinBox* box : {m_min_cutoff, m_beta}) box->setEnabled(s.filter.one_euro);
}

void GuidancePanel::applyFilter() {
  const Session* session = m_controller.session();
  if (!session) return;
  HandFilterSettings filter = session->guidance().settings().filter;
  filter.one_euro = m_one_euro->isChecked();
  filter.min_cutoff_hz = m_min_cutoff->value();
  filter.beta = m_beta->value();
  filter.deadband_m = m_deadband->value() / 1000.0;
  filter.max_jump_m = m_max_jump->value() / 1000.0;
  m_controller.guidance().setFilterSettings(filter);
}

void GuidancePanel::showFrame(const GuidanceOutput& output) {
  const Session* session = m_controller.session();
  if (!session) return;
  const KinematicModel& kin = session->robot().kinematics();
  if (output.held_frame < 0) {
    m_feedback->setText(tr("Nothing held."));
    return;
  }
  const QString link = QString::fromStdString(kin.link_names[output.held_frame]);
  if (output.sample != HandSample::Accepted) {
    m_feedback->setText(tr("Held %1: hand frame ignored (%2).")
                            .arg(link, output.sample == HandSample::Jump ? tr("jump too large")
                                                                         : tr("not finite")));
    return;
  }
  if (output.report.steps == 0) {
    m_feedback->setText(tr("Holding %1.").arg(link));
    return;
  }
  QStringList names, moved, clamped, skipped;
  for (int j = 0; j < kin.dof(); ++j) names << shortName(kin.joint_names[j]);
  for (int i = 0; i < output.report.steps; ++i) {
    const JointStep& step = output.report.joints[i];
    const QString name = names.value(step.joint);
    if (step.clamped) clamped << name;
    if (step.skipped_on_axis)
      skipped << name;
    else if (step.applied_rad != 0.0)
      moved << name;
  }
  m_bars->setReport(output.report, names);
  const QString none = tr("none");
  m_feedback->setText(tr("Held %1 — moved: %2; clamped: %3; skipped: %4; residual %5 mm")
                          .arg(link, moved.isEmpty() ? none : moved.join(", "),
                               clamped.isEmpty() ? none : clamped.join(", "),
                               skipped.isEmpty() ? none : skipped.join(", "))
                          .arg(localNumber(output.report.residual_m * 1000.0, 2)));
}

void GuidancePanel::showDrag(const EndEffectorDragResult& result) {
  QString state = result.reached        ? tr("reached")
                  : result.out_of_reach ? tr("out of reach: nearest pose taken")
                                        : tr("moving");
  if (result.near_singularity) state += tr(", near a singularity (damped)");
  m_feedback->setText(
      tr("End-effector drag: %1 (error %2 mm, %3°; %4)")
          .arg(state)
          .arg(localNumber(result.position_error_m * 1000.0, 1))
          .arg(localNumber(result.orientation_error_rad * 57.29577951308232, 1))
          .arg(result.closed_form ? tr("closed form") : tr("damped least squares")));
}

}  // namespace hg
