#include "widgets/panels/rsi_doctor_box.hpp"

#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QLocale>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>
#include <algorithm>
#include <exception>

#include "bridge/session_controller.hpp"
#include "core/common/error.hpp"

namespace hg {

RsiDoctorBox::RsiDoctorBox(SessionController& controller, const QLineEdit& host,
                           const QSpinBox& port, QWidget* parent)
    : QWidget(parent), m_controller(controller), m_host(host), m_port(port) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  auto* form = new QFormLayout;
  form->setRowWrapPolicy(QFormLayout::WrapLongRows);
  m_seconds = new QDoubleSpinBox(this);
  m_seconds->setRange(0.5, 3600.0);
  m_seconds->setDecimals(1);
  m_seconds->setValue(RsiDoctorSettings{}.duration_s);
  m_seconds->setSuffix(tr(" s"));
  m_seconds->setToolTip(
      tr("How long to listen for the controller: start the KRL program on it meanwhile"));
  m_config = new QLineEdit(this);
  m_config->setPlaceholderText(tr("optional"));
  m_config->setToolTip(
      tr("The controller's ETHERNET configuration file (Controller Files writes it): its "
         "IP_NUMBER, PORT, SENTYPE and elements are checked too"));
  m_browse = new QPushButton(tr("Choose…"), this);
  auto* config_row = new QHBoxLayout;
  config_row->addWidget(m_config, 1);
  config_row->addWidget(m_browse);
  form->addRow(tr("Listen for:"), m_seconds);
  form->addRow(tr("ETHERNET file:"), config_row);
  layout->addLayout(form);
  m_test = new QPushButton(tr("Test Connection"), this);
  m_test->setToolTip(
      tr("Listen on the RSI address and port, answer the controller with zero corrections (the "
         "robot holds its pose) and say what is wrong with the connection"));
  m_progress = new QProgressBar(this);
  m_progress->setRange(0, 1000);
  m_progress->setTextVisible(false);
  m_progress->hide();
  m_result = new QLabel(this);
  m_result->setWordWrap(true);
  m_result->setTextInteractionFlags(Qt::TextSelectableByMouse);
  m_result->hide();
  layout->addWidget(m_test);
  layout->addWidget(m_progress);
  layout->addWidget(m_result);

  m_tick.setInterval(100);
  connect(&m_tick, &QTimer::timeout, this, [this] {
    const double done = m_clock.elapsed() / 1000.0 / std::max(m_duration_s, 1e-3);
    m_progress->setValue(static_cast<int>(1000 * std::clamp(done, 0.0, 1.0)));
  });
  connect(m_browse, &QPushButton::clicked, this, [this] {
    const QString file = QFileDialog::getOpenFileName(
        this, tr("The Controller's ETHERNET Configuration"), m_config->text(),
        tr("ETHERNET configuration (*.xml);;All files (*)"));
    if (!file.isEmpty()) m_config->setText(file);
  });
  connect(m_test, &QPushButton::clicked, this, [this] {
    if (running())
      cancel();
    else
      start();
  });
  connect(&m_watcher, &QFutureWatcher<Result<RsiDoctorReport>>::finished, this, [this] {
    m_tick.stop();
    m_running = false;
    if (m_cancelled)
      showLines({tr("Test cancelled after %1 s: nothing judged.")
                     .arg(QLocale().toString(m_clock.elapsed() / 1000.0, 'f', 1))});
    else
      showResult(m_watcher.result());
    updateControls();
    emit runningChanged(false);
    emit finished();
  });
  connect(&controller, &SessionController::modelChanged, this, &RsiDoctorBox::updateControls);
  updateControls();
}

RsiDoctorBox::~RsiDoctorBox() {
  if (m_stop) m_stop->store(true);
  m_watcher.waitForFinished();
}

bool RsiDoctorBox::start() {
  if (running()) return false;
  const Session* session = m_controller.session();
  if (!session) {
    showLines({tr("Open a robot model first: the doctor checks the axes against its limits.")});
    return false;
  }
  RsiDoctorSettings settings;
  settings.bind_address = m_host.text().trimmed().toStdString();
  settings.port = m_port.value();
  settings.duration_s = m_seconds->value();
  const RobotLinkAdapter& robot = m_controller.robot();
  if (robot.connected() && robot.spec().kind == LinkSpec::Kind::Rsi &&
      robot.spec().port == settings.port) {
    showLines({tr("The RSI server serves on port %1 now: disconnect it first, the test would "
                  "have to listen on the same port.")
                   .arg(settings.port)});
    return false;
  }
  const QString config = m_config->text().trimmed();
  try {
    if (!config.isEmpty()) settings.config = loadRsiEthernetConfig(config.toStdString());
  } catch (const LoadError& e) {
    showLines({QString::fromStdString(e.what())});
    return false;
  }
  if (const Result<void> problem = validateRsiDoctorSettings(settings); !problem) {
    showLines({QString::fromStdString(problem.error().text())});
    return false;
  }
  m_running = true;
  m_stop = std::make_shared<std::atomic<bool>>(false);
  m_cancelled = false;
  m_duration_s = settings.duration_s;
  m_watcher.setFuture(QtConcurrent::run([settings, model = session->robot().kinematics(),
                                         stop = m_stop]() -> Result<RsiDoctorReport> {
    const std::string listen = settings.bind_address + ":" + std::to_string(settings.port);
    try {
      Result<RsiDoctorReport> ran = runRsiDoctor(settings, model, stop.get());
      if (!ran) return fail(ran.error().kind, listen, ran.error().message);
      return ran;
    } catch (const std::exception& e) {
      return fail(ErrorKind::InvalidArgument, listen, e.what());
    }
  }));
  m_clock.start();
  m_progress->setValue(0);
  m_tick.start();
  showLines({tr("Listening on %1:%2 for %3 s: start the KRL program on the controller now.")
                 .arg(m_host.text().trimmed())
                 .arg(settings.port)
                 .arg(QLocale().toString(settings.duration_s, 'f', 1))});
  updateControls();
  emit runningChanged(true);
  return true;
}

void RsiDoctorBox::cancel() {
  if (!running() || !m_stop) return;
  m_cancelled = true;
  m_stop->store(true);
}

void RsiDoctorBox::showResult(const Result<RsiDoctorReport>& ran) {
  if (!ran) {
    showLines({tr("Cannot listen on %1: %2")
                   .arg(QString::fromStdString(ran.error().where),
                        QString::fromStdString(ran.error().message))});
    return;
  }
  const RsiDoctorReport& report = *ran;
  QStringList lines{QString::fromStdString(report.verdict)};
  for (const std::string& line : report.details) lines << QString::fromStdString(line);
  showLines(lines);
}

void RsiDoctorBox::showLines(const QStringList& lines) {
  m_lines = lines;
  QStringList shown = lines;
  if (!shown.isEmpty()) shown.front() = "<b>" + shown.front().toHtmlEscaped() + "</b>";
  for (qsizetype i = 1; i < shown.size(); ++i) shown[i] = shown[i].toHtmlEscaped();
  m_result->setText(shown.join("<br>"));
  m_result->setVisible(!lines.isEmpty());
}

void RsiDoctorBox::updateControls() {
  const bool busy = running();
  m_test->setText(busy ? tr("Cancel") : tr("Test Connection"));
  m_test->setEnabled(busy || m_controller.hasSession());
  m_seconds->setEnabled(!busy);
  m_config->setEnabled(!busy);
  m_browse->setEnabled(!busy);
  m_progress->setVisible(busy);
}

}  // namespace hg
