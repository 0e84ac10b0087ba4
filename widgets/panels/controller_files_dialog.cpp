#include "widgets/panels/controller_files_dialog.hpp"

#include <QComboBox>
#include <QDesktopServices>
#include <QDialogButtonBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QUrl>
#include <QVBoxLayout>
#include <numbers>

#include "bridge/resource_paths.hpp"
#include "bridge/session_controller.hpp"
#include "core/common/error.hpp"
#include "core/kuka/kuka_package.hpp"
#include "core/link/rsi_doctor.hpp"
#include "widgets/panels/spin_boxes.hpp"

namespace hg {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

/// The RSI field's address when it names one the controller can send to, else this machine's
/// first address off the loopback (the first at all when there is none).
QString defaultAddress(const QString& field, const std::vector<LocalAddress>& local) {
  const std::string host = field.trimmed().toStdString();
  if (isIpv4Address(host) && host != "0.0.0.0" && host != "255.255.255.255")
    return QString::fromStdString(host);
  for (const LocalAddress& a : local)
    if (a.address.rfind("127.", 0) != 0) return QString::fromStdString(a.address);
  return local.empty() ? QString() : QString::fromStdString(local.front().address);
}

}  // namespace

ControllerFilesDialog::ControllerFilesDialog(SessionController& controller,
                                             const ControllerFilesDefaults& defaults,
                                             QWidget* parent)
    : QDialog(parent), m_controller(controller) {
  setWindowTitle(tr("KUKA Controller Files"));
  auto* layout = new QVBoxLayout(this);
  auto* intro = new QLabel(
      tr("The files a KR C4 needs to be guided by HandGuide over RSI: the ETHERNET "
         "configuration, the RSI context, the KRL program and INSTALL.txt, which says where each "
         "file goes."),
      this);
  intro->setWordWrap(true);
  layout->addWidget(intro);

  auto* form = new QFormLayout;
  const std::vector<LocalAddress> local = localIpv4Addresses();
  m_address = new QComboBox(this);
  m_address->setEditable(true);
  for (const LocalAddress& a : local) {
    m_address->addItem(QString::fromStdString(a.address));
    m_address->setItemData(m_address->count() - 1, QString::fromStdString(a.interface_name),
                           Qt::ToolTipRole);
  }
  m_address->setEditText(defaultAddress(defaults.host, local));
  m_address->setToolTip(
      tr("This PC's address on the RSI network: the controller sends its packets there "
         "(IP_NUMBER)"));
  m_port = new QSpinBox(this);
  m_port->setRange(1, 65535);
  m_port->setValue(defaults.port);
  m_port->setToolTip(tr("The UDP port the RSI server listens on (PORT)"));
  m_version = new QComboBox(this);
  m_version->addItem(tr("RSI 4.x (KSS 8.5 and later)"), 4);
  m_version->addItem(tr("RSI 3.x (KSS 8.2, 8.3)"), 3);
  m_cycle = new QComboBox(this);
  m_cycle->addItem(tr("4 ms (#IPO_FAST)"), 4);
  m_cycle->addItem(tr("12 ms (#IPO)"), 12);
  m_cycle->setCurrentIndex(defaults.cycle_ms == 12 ? 1 : 0);
  form->addRow(tr("PC address:"), m_address);
  form->addRow(tr("Port:"), m_port);
  form->addRow(tr("RSI version:"), m_version);
  form->addRow(tr("Cycle:"), m_cycle);

  // The start pose: the robot's joints now, editable; core checks them against the limits.
  const Session* session = controller.session();
  const JointVector q = controller.measuredJoints();
  const int joints = session ? static_cast<int>(session->robot().kinematics().dof()) : 0;
  for (int i = 0; i < joints; ++i) {
    QDoubleSpinBox* box = makeSpinBox(this, -720.0, 720.0, 1.0, 2, tr(" °"));
    box->setValue(i < q.size() ? q[i] * kDegPerRad : 0.0);
    form->addRow(tr("Start %1:")
                     .arg(QString::fromStdString(
                         session->robot().kinematics().joint_names[static_cast<std::size_t>(i)])),
                 box);
    m_start.push_back(box);
  }

  m_folder = new QLineEdit(this);
  m_folder->setPlaceholderText(tr("the folder to write the files to"));
  auto* choose = new QPushButton(tr("Choose…"), this);
  auto* folder_row = new QHBoxLayout;
  folder_row->addWidget(m_folder, 1);
  folder_row->addWidget(choose);
  form->addRow(tr("Output folder:"), folder_row);
  layout->addLayout(form);

  m_problem = new QLabel(this);
  m_problem->setWordWrap(true);
  m_problem->setTextInteractionFlags(Qt::TextSelectableByMouse);
  m_problem->setStyleSheet("color: #c0392b;");
  m_problem->hide();
  m_result = new QLabel(this);
  m_result->setWordWrap(true);
  m_result->setTextInteractionFlags(Qt::TextSelectableByMouse);
  m_result->hide();
  layout->addWidget(m_problem);
  layout->addWidget(m_result);

  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, this);
  m_write = buttons->addButton(tr("Write Files"), QDialogButtonBox::ActionRole);
  m_open = buttons->addButton(tr("Open Folder"), QDialogButtonBox::ActionRole);
  m_open->setEnabled(false);
  layout->addWidget(buttons);

  connect(choose, &QPushButton::clicked, this, &ControllerFilesDialog::chooseFolder);
  connect(m_write, &QPushButton::clicked, this, [this] { writeFiles(); });
  connect(m_open, &QPushButton::clicked, this, [this] {
    QDesktopServices::openUrl(QUrl::fromLocalFile(QDir::cleanPath(m_folder->text().trimmed())));
  });
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
}

void ControllerFilesDialog::chooseFolder() {
  const QString folder = QFileDialog::getExistingDirectory(
      this, tr("Folder for the Controller Files"),
      m_folder->text().trimmed().isEmpty() ? QDir::homePath() : m_folder->text().trimmed());
  if (!folder.isEmpty()) m_folder->setText(folder);
}

bool ControllerFilesDialog::writeFiles() {
  const auto fail = [this](const QString& problem) {
    m_problem->setText(problem);
    m_problem->show();
    m_result->hide();
    m_open->setEnabled(false);
    m_written.clear();
    return false;
  };
  const Session* session = m_controller.session();
  if (!session) return fail(tr("Open a robot model first."));
  const QString folder = m_folder->text().trimmed();
  if (folder.isEmpty()) return fail(tr("Choose the output folder."));

  KukaPackageSettings settings;
  settings.pc_address = m_address->currentText().trimmed().toStdString();
  settings.port = m_port->value();
  settings.rsi_version = m_version->currentData().toInt();
  settings.cycle_ms = m_cycle->currentData().toInt();
  settings.start.resize(static_cast<Eigen::Index>(m_start.size()));
  for (std::size_t i = 0; i < m_start.size(); ++i)
    settings.start[static_cast<Eigen::Index>(i)] = m_start[i]->value() / kDegPerRad;
  settings.robot_name = session->robot().model().name;
  if (m_controller.modelFile() != bundledKr5Urdf())
    settings.model_file = m_controller.modelFile().string();
  const KinematicModel& model = session->robot().kinematics();
  if (const Result<void> problem = validateKukaPackage(model, settings); !problem)
    return fail(QString::fromStdString(problem.error().text()));

  std::vector<std::filesystem::path> written;
  try {
    written = writeKukaPackage(generateKukaPackage(model, settings),
                               std::filesystem::path(QDir::cleanPath(folder).toStdString()));
  } catch (const LoadError& e) {
    return fail(QString::fromStdString(e.what()));
  }
  m_written.clear();
  QString install;
  QStringList lines;
  for (const std::filesystem::path& file : written) {
    m_written << QString::fromStdString(file.string());
    lines << QString::fromStdString(file.filename().string());
    if (file.filename() == "INSTALL.txt") install = m_written.back();
  }
  m_problem->clear();
  m_problem->hide();
  m_result->setText(tr("Wrote %n file(s) to %1:\n%2\n\nRead %3 first: it says where each file "
                       "goes on the controller and how to start HandGuide for it.",
                       nullptr, static_cast<int>(m_written.size()))
                        .arg(QDir::cleanPath(folder), lines.join('\n'), install));
  m_result->show();
  m_open->setEnabled(true);
  return true;
}

QString ControllerFilesDialog::problemText() const { return m_problem->text(); }

}  // namespace hg
