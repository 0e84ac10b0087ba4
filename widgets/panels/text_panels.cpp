#include "widgets/panels/text_panels.hpp"

#include <QFileDialog>
#include <QFontDatabase>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QVBoxLayout>

#include "core/trajectory/recorder.hpp"
#include "core/trajectory/trajectory_io.hpp"

#include "widgets/session_controller.hpp"

namespace hg {

LogPanel::LogPanel(SessionController& controller, QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  m_text = new QPlainTextEdit(this);
  m_text->setReadOnly(true);
  m_text->setMaximumBlockCount(5000);
  m_text->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
  for (const QString& line : controller.messages()) m_text->appendPlainText(line);
  layout->addWidget(m_text);
  connect(&controller, &SessionController::messageLogged, m_text,
          [this](int, const QString& line) { m_text->appendPlainText(line); });
}

QString LogPanel::text() const { return m_text->toPlainText(); }

TrajectoriesPanel::TrajectoriesPanel(SessionController& controller, QWidget* parent)
    : QWidget(parent), m_controller(controller) {
  auto* layout = new QVBoxLayout(this);
  m_list = new QListWidget(this);
  m_list->setToolTip(tr("Trajectories recorded or opened in this session"));
  auto* buttons = new QHBoxLayout;
  m_record = new QPushButton(tr("Record"), this);
  m_record->setCheckable(true);
  m_record->setToolTip(tr("Record the robot's commanded and measured joints every 50 ms"));
  auto* open = new QPushButton(tr("Open…"), this);
  m_save = new QPushButton(tr("Save…"), this);
  buttons->addWidget(m_record);
  buttons->addWidget(open);
  buttons->addWidget(m_save);
  auto* note = new QLabel(tr("Replay and editing come with the trajectory editor."), this);
  note->setWordWrap(true);
  layout->addLayout(buttons);
  layout->addWidget(m_list, 1);
  layout->addWidget(note);
  connect(m_record, &QPushButton::toggled, this, [this](bool on) {
    if (on && !recording() && !startRecording()) m_record->setChecked(false);
    if (!on && recording()) stopRecording();
  });
  connect(open, &QPushButton::clicked, this, [this] {
    const QString file =
        QFileDialog::getOpenFileName(this, tr("Open Trajectory"), QString(),
                                     tr("Trajectories (*.json *.journal);;All files (*)"));
    if (!file.isEmpty()) openFile(file);
  });
  connect(m_save, &QPushButton::clicked, this, [this] {
    const QString file = QFileDialog::getSaveFileName(
        this, tr("Save Trajectory"), "trajectory.json", tr("Trajectories (*.json)"));
    if (!file.isEmpty()) saveSelected(file);
  });
  connect(m_list, &QListWidget::currentRowChanged, this, &TrajectoriesPanel::updateButtons);
  connect(&controller, &SessionController::aboutToChangeModel, this, [this] {
    if (recording()) stopRecording();  // keep what the old session recorded
  });
  updateButtons();
}

TrajectoriesPanel::~TrajectoriesPanel() = default;

bool TrajectoriesPanel::recording() const { return m_controller.recording(); }

bool TrajectoriesPanel::startRecording() {
  if (!m_controller.robot().connected()) {
    m_controller.log(SessionController::Warning, tr("Recording needs a connected robot."));
    return false;
  }
  RecorderSettings settings;
  settings.name = tr("Recording %1").arg(m_trajectories.size() + 1).toStdString();
  std::string error;
  if (!m_controller.startRecording(settings, error)) {
    m_controller.log(SessionController::Error,
                     tr("Cannot record: %1").arg(QString::fromStdString(error)));
    return false;
  }
  m_controller.log(SessionController::Info, tr("Recording started."));
  m_record->setChecked(true);
  updateButtons();
  return true;
}

void TrajectoriesPanel::stopRecording() {
  std::optional<Trajectory> trajectory = m_controller.stopRecording();
  m_record->setChecked(false);
  if (!trajectory) return;
  m_controller.log(SessionController::Info,
                   tr("Recording stopped: %1 waypoints.").arg(trajectory->size()));
  if (!trajectory->empty()) add(std::move(*trajectory));
  updateButtons();
}

bool TrajectoriesPanel::openFile(const QString& file) {
  try {
    add(loadTrajectory(file.toStdString()));
  } catch (const std::exception& e) {
    m_controller.log(SessionController::Error, tr("Cannot open the trajectory: %1").arg(e.what()));
    return false;
  }
  return true;
}

bool TrajectoriesPanel::saveSelected(const QString& file) {
  const int row = m_list->currentRow();
  if (row < 0 || row >= static_cast<int>(m_trajectories.size())) return false;
  try {
    saveTrajectory(m_trajectories[row], file.toStdString());
  } catch (const std::exception& e) {
    m_controller.log(SessionController::Error, tr("Cannot save the trajectory: %1").arg(e.what()));
    return false;
  }
  m_controller.log(SessionController::Info, tr("Saved %1.").arg(file));
  return true;
}

void TrajectoriesPanel::add(Trajectory trajectory) {
  m_list->addItem(tr("%1 — %2 waypoints, %3 s")
                      .arg(QString::fromStdString(trajectory.metadata.name))
                      .arg(trajectory.size())
                      .arg(trajectory.duration(), 0, 'f', 1));
  m_trajectories.push_back(std::move(trajectory));
  m_list->setCurrentRow(m_list->count() - 1);
}

void TrajectoriesPanel::updateButtons() {
  m_save->setEnabled(m_list->currentRow() >= 0 && !recording());
  m_record->setText(recording() ? tr("Stop Recording") : tr("Record"));
}

}  // namespace hg
