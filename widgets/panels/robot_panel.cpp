#include "widgets/panels/robot_panel.hpp"

#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSlider>
#include <QVBoxLayout>
#include <cmath>

#include "bridge/number_format.hpp"
#include "bridge/session_controller.hpp"

namespace hg {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
constexpr int kSliderSteps = 10;  ///< slider ticks per display unit (0.1° resolution)

double finiteOr(double value, double fallback) { return std::isfinite(value) ? value : fallback; }

}  // namespace

RobotPanel::RobotPanel(SessionController& controller, QWidget* parent)
    : QWidget(parent), m_controller(controller) {
  auto* layout = new QVBoxLayout(this);
  auto* model_box = new QGroupBox(tr("Model"), this);
  auto* model_layout = new QFormLayout(model_box);
  m_model_label = new QLabel(model_box);
  m_model_label->setWordWrap(true);
  m_model_label->setTextInteractionFlags(Qt::TextSelectableByMouse);
  auto* load = new QPushButton(tr("Load Model…"), model_box);
  load->setToolTip(tr("Open a URDF or xacro robot description"));
  m_package_paths = new QLineEdit(model_box);
  m_package_paths->setPlaceholderText(tr("folders separated by ':'"));
  m_package_paths->setToolTip(
      tr("Where package:// URIs and $(find) look, before ROS_PACKAGE_PATH and the model's own "
         "package"));
  m_error = new QLabel(model_box);
  m_error->setWordWrap(true);
  m_error->setStyleSheet("color: #e05050;");
  m_error->hide();
  model_layout->addRow(m_model_label);
  model_layout->addRow(tr("Package paths:"), m_package_paths);
  model_layout->addRow(load);
  model_layout->addRow(m_error);
  layout->addWidget(model_box);

  auto* joints_box = new QGroupBox(tr("Joints (commanded / measured)"), this);
  m_joint_grid = new QGridLayout(joints_box);
  m_joint_grid->setColumnStretch(1, 1);
  layout->addWidget(joints_box);

  auto* bottom = new QHBoxLayout;
  auto* home = new QPushButton(tr("Home"), this);
  home->setObjectName("robot_home");
  home->setToolTip(
      tr("Move to the robot's home pose (the group state \"home\" of its SRDF; without one, every "
         "joint at zero)"));
  bottom->addWidget(home);
  bottom->addStretch(1);
  layout->addLayout(bottom);
  m_tool_pose = new QLabel(this);
  m_tool_pose->setTextInteractionFlags(Qt::TextSelectableByMouse);
  m_tool_pose->setToolTip(
      tr("Tool pose in the robot base frame: X Y Z in mm, A B C in degrees "
         "(KUKA Z-Y-X Euler angles)"));
  layout->addWidget(m_tool_pose);
  layout->addStretch(1);

  connect(load, &QPushButton::clicked, this, &RobotPanel::browse);
  connect(home, &QPushButton::clicked, &controller, [this] { m_controller.guidance().home(); });
  connect(&controller, &SessionController::modelChanged, this, &RobotPanel::rebuild);
  connect(&controller, &SessionController::targetsChanged, this, &RobotPanel::showTargets);
  connect(&controller, &SessionController::stateUpdated, this, &RobotPanel::showMeasured);
  rebuild();
}

bool RobotPanel::loadModel(const QString& file) {
  std::vector<std::filesystem::path> paths;
  for (const QString& p : packagePaths()) paths.emplace_back(p.toStdString());
  std::string error;
  if (!m_controller.loadModel(file.toStdString(), paths, error)) {
    m_error->setText(QString::fromStdString(error));
    m_error->show();
    emit modelLoadFailed(QString::fromStdString(error));
    return false;
  }
  m_error->hide();
  return true;
}

QStringList RobotPanel::packagePaths() const {
  return m_package_paths->text().split(':', Qt::SkipEmptyParts);
}

void RobotPanel::setPackagePaths(const QStringList& paths) {
  m_package_paths->setText(paths.join(':'));
}

QDoubleSpinBox* RobotPanel::jointSpinBox(int index) const {
  return index >= 0 && index < static_cast<int>(m_rows.size()) ? m_rows[index].spin : nullptr;
}

QSlider* RobotPanel::jointSlider(int index) const {
  return index >= 0 && index < static_cast<int>(m_rows.size()) ? m_rows[index].slider : nullptr;
}

double RobotPanel::shownMeasured(int index) const { return m_rows.at(index).measured_value; }

void RobotPanel::browse() {
  const QString file = QFileDialog::getOpenFileName(
      this, tr("Open Robot Model"),
      QFileInfo(QString::fromStdString(m_controller.modelFile().string())).path(),
      tr("Robot descriptions (*.urdf *.xacro *.urdf.xacro);;All files (*)"));
  if (!file.isEmpty()) loadModel(file);
}

void RobotPanel::rebuild() {
  while (QLayoutItem* item = m_joint_grid->takeAt(0)) {
    delete item->widget();
    delete item;
  }
  m_rows.clear();
  const Session* session = m_controller.session();
  if (!session) {
    m_model_label->setText(tr("No robot model loaded."));
    return;
  }
  const KinematicModel& kin = session->robot().kinematics();
  m_model_label->setText(tr("<b>%1</b> — %2 joints<br><small>%3</small>")
                             .arg(QString::fromStdString(session->robot().model().name))
                             .arg(kin.dof())
                             .arg(QString::fromStdString(m_controller.modelFile().string())));
  for (int i = 0; i < kin.dof(); ++i) {
    JointRow row;
    const bool prismatic = kin.joint_types[i] == JointType::Prismatic;
    row.unit = prismatic ? 1000.0 : kRadToDeg;
    const double lo = finiteOr(kin.lower[i] * row.unit, prismatic ? -1000.0 : -360.0);
    const double hi = finiteOr(kin.upper[i] * row.unit, prismatic ? 1000.0 : 360.0);
    auto* name = new QLabel(QString::fromStdString(kin.joint_names[i]), this);
    row.slider = new QSlider(Qt::Horizontal, this);
    row.slider->setRange(static_cast<int>(std::ceil(lo * kSliderSteps)),
                         static_cast<int>(std::floor(hi * kSliderSteps)));
    row.slider->setMinimumWidth(100);
    row.spin = new QDoubleSpinBox(this);
    row.spin->setDecimals(1);
    row.spin->setRange(lo, hi);
    row.spin->setSingleStep(1.0);
    row.spin->setSuffix(prismatic ? tr(" mm") : tr("°"));
    row.spin->setKeyboardTracking(false);
    row.spin->setAccessibleName(QString::fromStdString(kin.joint_names[i]));
    row.spin->setObjectName(QStringLiteral("joint_spin_%1").arg(i + 1));
    row.measured = new QLabel(this);
    row.measured->setMinimumWidth(70);
    row.measured->setAlignment(Qt::AlignRight | Qt::AlignVCenter);
    row.measured->setToolTip(tr("Measured by the robot link"));
    m_joint_grid->addWidget(name, i, 0);
    m_joint_grid->addWidget(row.slider, i, 1);
    m_joint_grid->addWidget(row.spin, i, 2);
    m_joint_grid->addWidget(row.measured, i, 3);
    connect(row.slider, &QSlider::valueChanged, this, [this, i](int value) {
      if (!m_updating) m_rows[i].spin->setValue(static_cast<double>(value) / kSliderSteps);
    });
    connect(row.spin, &QDoubleSpinBox::valueChanged, this,
            [this, i](double value) { commandFromSpin(i, value); });
    m_rows.push_back(row);
  }
  showTargets();
  showMeasured();
}

void RobotPanel::commandFromSpin(int index, double value) {
  if (m_updating) return;
  JointVector q = m_controller.guidance().commandedJoints();
  if (index >= q.size()) return;
  q[index] = value / m_rows[index].unit;
  const Session* session = m_controller.session();
  q = session->robot().kinematics().clampToLimits(Eigen::VectorXd(q));
  m_controller.guidance().commandJoints(q);
}

void RobotPanel::showTargets() {
  const JointVector q = m_controller.guidance().commandedJoints();
  m_updating = true;
  for (int i = 0; i < static_cast<int>(m_rows.size()) && i < q.size(); ++i) {
    JointRow& row = m_rows[i];
    const double value = q[i] * row.unit;
    if (!row.spin->hasFocus() || std::abs(row.spin->value() - value) > 0.05)
      row.spin->setValue(value);
    if (!row.slider->isSliderDown())
      row.slider->setValue(static_cast<int>(std::lround(value * kSliderSteps)));
  }
  m_updating = false;
}

void RobotPanel::showMeasured() {
  const JointVector& q = m_controller.measuredJoints();
  for (int i = 0; i < static_cast<int>(m_rows.size()) && i < q.size(); ++i) {
    m_rows[i].measured_value = q[i] * m_rows[i].unit;
    m_rows[i].measured->setText(locale().toString(m_rows[i].measured_value, 'f', 1) +
                                (m_rows[i].unit == 1000.0 ? tr(" mm") : tr("°")));
  }
  const Session* session = m_controller.session();
  const auto& poses = m_controller.measuredPoses();
  if (!session || session->robot().kinematics().tip_frame >= static_cast<int>(poses.size())) {
    m_tool_pose->clear();
    return;
  }
  const Eigen::Isometry3d& T = poses[session->robot().kinematics().tip_frame];
  const Eigen::Vector3d p = T.translation() * 1000.0;
  const Eigen::Matrix3d& R = T.linear();  // KUKA A, B, C: Z-Y-X Euler angles
  const Eigen::Vector3d abc = Eigen::Vector3d(std::atan2(R(1, 0), R(0, 0)),
                                              std::atan2(-R(2, 0), std::hypot(R(0, 0), R(1, 0))),
                                              std::atan2(R(2, 1), R(2, 2))) *
                              kRadToDeg;
  m_tool_pose->setText(
      tr("Tool (%1): X %2  Y %3  Z %4 mm\nA %5  B %6  C %7°")
          .arg(QString::fromStdString(
              session->robot().kinematics().link_names[session->robot().kinematics().tip_frame]))
          .arg(localNumber(p.x(), 1))
          .arg(localNumber(p.y(), 1))
          .arg(localNumber(p.z(), 1))
          .arg(localNumber(abc[0], 1))
          .arg(localNumber(abc[1], 1))
          .arg(localNumber(abc[2], 1)));
}

}  // namespace hg
