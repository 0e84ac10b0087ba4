#include "widgets/panels/trajectory_panel.hpp"

#include <QDateTime>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFutureWatcher>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QListWidget>
#include <QMessageBox>
#include <QPushButton>
#include <QSplitter>
#include <QTableView>
#include <QTimer>
#include <QUndoGroup>
#include <QUndoStack>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>
#include <algorithm>
#include <optional>
#include <system_error>

#include "bridge/number_format.hpp"
#include "bridge/replay_controller.hpp"
#include "bridge/session_controller.hpp"
#include "bridge/trajectory_document.hpp"
#include "core/common/atomic_file.hpp"
#include "core/trajectory/edit_commands.hpp"
#include "core/trajectory/interpolation.hpp"
#include "core/trajectory/krl_export.hpp"
#include "core/trajectory/recorder.hpp"
#include "core/trajectory/simplify.hpp"
#include "core/trajectory/trajectory_io.hpp"
#include "widgets/panels/autosave_recovery_dialog.hpp"
#include "widgets/panels/joint_plot.hpp"
#include "widgets/panels/trajectory_replay_bar.hpp"
#include "widgets/panels/trajectory_table_model.hpp"

namespace hg {
namespace {

/// At most this many TCP path points previewed for a selection.
constexpr int kMaxPathPoints = 2000;
constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;
/// Simplify's default tolerance, rad (0.5°).
constexpr double kDefaultSimplifyToleranceRad = 0.5 / kDegPerRad;
/// Recordings keep a waypoint every 20 ms (50 Hz).
constexpr double kRecordPeriodS = 0.02;
/// A recording's ends where no joint moves more than this are standing still (trimmed).
constexpr double kIdleToleranceRad = 1e-4;

TrajectoriesPanel::UnsavedChoice askOnScreen(QWidget* parent, const QString& title) {
  const auto answer = QMessageBox::question(
      parent, TrajectoriesPanel::tr("Unsaved Trajectory"),
      TrajectoriesPanel::tr("%1 has unsaved changes. Save them?").arg(title),
      QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
  return answer == QMessageBox::Save      ? TrajectoriesPanel::UnsavedChoice::Save
         : answer == QMessageBox::Discard ? TrajectoriesPanel::UnsavedChoice::Discard
                                          : TrajectoriesPanel::UnsavedChoice::Cancel;
}

}  // namespace

TrajectoriesPanel::TrajectoriesPanel(SessionController& controller, QWidget* parent)
    : QWidget(parent), m_controller(controller) {
  m_prompt = [this](const QString& title) { return askOnScreen(this, title); };
  m_recovery_prompt = [this](const std::vector<AutosaveEntry>& found) {
    return AutosaveRecoveryDialog::ask(this, found);
  };
  m_autosave_folder = defaultAutosaveFolder();
  m_undo = new QUndoGroup(this);
  m_replay = new ReplayController(controller, this);
  m_model = new TrajectoryTableModel(this);

  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  auto* splitter = new QSplitter(Qt::Vertical, this);
  layout->addWidget(splitter);

  auto* top = new QWidget(splitter);
  auto* top_layout = new QVBoxLayout(top);
  top_layout->setContentsMargins(0, 0, 0, 0);
  m_list = new QListWidget(top);
  m_list->setObjectName("trajectory_list");
  m_list->setToolTip(tr("Trajectories recorded or opened in this session"));
  top_layout->addWidget(m_list, 1);
  auto* buttons = new QGridLayout;
  m_record = new QPushButton(tr("Record"), top);
  m_record->setCheckable(true);
  m_record->setToolTip(tr("Record the robot's motion (commanded and measured joints)"));
  auto* open = new QPushButton(tr("Open…"), top);
  m_save = new QPushButton(tr("Save…"), top);
  auto* undo = new QPushButton(tr("Undo"), top);
  auto* redo = new QPushButton(tr("Redo"), top);
  auto* add_pose = new QPushButton(tr("Add Robot Pose"), top);
  add_pose->setToolTip(tr("Append the robot's measured joints as a waypoint, 1 s after the last"));
  auto* remove = new QPushButton(tr("Delete"), top);
  remove->setToolTip(tr("Delete the selected waypoints"));
  auto* simplify_button = new QPushButton(tr("Simplify"), top);
  simplify_button->setToolTip(
      tr("Drop the waypoints the path does not need: each dropped one lies within the tolerance "
         "of the path through the others (joint space)"));
  auto* retime_button = new QPushButton(tr("Retime"), top);
  retime_button->setToolTip(
      tr("New times within the robot's joint limits and TCP speed cap (needed before a replay)"));
  auto* krl = new QPushButton(tr("Export KRL…"), top);
  auto* csv = new QPushButton(tr("Export CSV…"), top);
  const QList<QPushButton*> grid = {m_record,      open,     m_save, undo,
                                    redo,          add_pose, remove, simplify_button,
                                    retime_button, krl,      csv};
  // Named for tests that click them (tests/widgets/walkthrough_test.cpp).
  const std::pair<QPushButton*, const char*> names[] = {{m_record, "trajectory_record"},
                                                        {open, "trajectory_open"},
                                                        {m_save, "trajectory_save"},
                                                        {undo, "trajectory_undo"},
                                                        {redo, "trajectory_redo"},
                                                        {add_pose, "trajectory_add_pose"},
                                                        {remove, "trajectory_delete"},
                                                        {simplify_button, "trajectory_simplify"},
                                                        {retime_button, "trajectory_retime"},
                                                        {krl, "trajectory_export_krl"},
                                                        {csv, "trajectory_export_csv"}};
  for (const auto& [button, name] : names) button->setObjectName(name);
  // Two columns: four side by side need more than a 1366 × 768 screen's dock.
  for (int i = 0; i < grid.size(); ++i) buttons->addWidget(grid[i], i / 2, i % 2);
  top_layout->addLayout(buttons);
  auto* tolerance_row = new QHBoxLayout;
  m_simplify_tolerance = new QDoubleSpinBox(top);
  m_simplify_tolerance->setObjectName("simplify_tolerance");
  m_simplify_tolerance->setRange(0.01, 10.0);
  m_simplify_tolerance->setDecimals(2);
  m_simplify_tolerance->setSingleStep(0.1);
  m_simplify_tolerance->setSuffix(QStringLiteral(" °"));
  m_simplify_tolerance->setValue(kDefaultSimplifyToleranceRad * kDegPerRad);
  m_simplify_tolerance->setToolTip(
      tr("How far (joint space) a dropped waypoint may lie from the simplified path"));
  auto* tolerance_label = new QLabel(tr("Simplify tolerance:"), top);
  tolerance_label->setBuddy(m_simplify_tolerance);
  tolerance_row->addWidget(tolerance_label);
  tolerance_row->addWidget(m_simplify_tolerance);
  tolerance_row->addStretch(1);
  top_layout->addLayout(tolerance_row);
  // While recording: a red dot, the time since Record and the waypoints so far.
  auto* status = new QHBoxLayout;
  m_record_dot = new QLabel(QStringLiteral("\u25CF"), top);
  m_record_dot->setObjectName("record_dot");
  m_record_dot->setStyleSheet("QLabel { color: #e53935; }");
  m_record_status = new QLabel(top);
  m_record_status->setObjectName("record_status");
  status->addWidget(m_record_dot);
  status->addWidget(m_record_status, 1);
  top_layout->addLayout(status);
  m_record_timer = new QTimer(this);
  m_record_timer->setInterval(250);
  connect(m_record_timer, &QTimer::timeout, this, &TrajectoriesPanel::showRecordingStatus);
  m_edit_buttons = {m_save, add_pose, remove, simplify_button, retime_button, krl, csv};

  m_table = new QTableView(splitter);
  m_table->setObjectName("trajectory_table");
  m_table->setModel(m_model);
  m_table->setSelectionBehavior(QAbstractItemView::SelectRows);
  m_table->setSelectionMode(QAbstractItemView::ExtendedSelection);
  m_table->verticalHeader()->setSectionResizeMode(QHeaderView::Fixed);
  m_table->verticalHeader()->setDefaultSectionSize(m_table->fontMetrics().height() + 6);
  // Every column as wide as its title (a joint's name), the last one taking what is left; in a
  // narrow dock the table scrolls its columns, the panel stays within the dock.
  QHeaderView* columns = m_table->horizontalHeader();
  columns->setSectionResizeMode(QHeaderView::Interactive);
  columns->setStretchLastSection(true);
  const auto fitTitles = [columns] {
    for (int i = 0; i < columns->count(); ++i)
      columns->resizeSection(i, std::max(columns->sectionSizeHint(i), 64));
  };
  connect(m_model, &QAbstractItemModel::modelReset, columns, fitTitles);
  connect(m_model, &QAbstractItemModel::headerDataChanged, columns, fitTitles);

  auto* bottom = new QWidget(splitter);
  auto* bottom_layout = new QVBoxLayout(bottom);
  bottom_layout->setContentsMargins(0, 0, 0, 0);
  m_bar = new TrajectoryReplayBar(*m_replay, bottom);
  bottom_layout->addWidget(m_bar);
  m_plot = new JointPlot(bottom);
  bottom_layout->addWidget(m_plot, 1);

  connect(m_record, &QPushButton::clicked, this, [this](bool on) {
    if (on)
      startRecording();
    else
      stopRecording();
    m_record->setChecked(recording());
  });
  connect(open, &QPushButton::clicked, this, [this] {
    const QString file =
        QFileDialog::getOpenFileName(this, tr("Open Trajectory"), QString(),
                                     tr("Trajectories (*.json *.journal *.csv);;All files (*)"));
    if (!file.isEmpty()) openFileInBackground(file);
  });
  connect(m_save, &QPushButton::clicked, this, [this] { save(); });
  connect(undo, &QPushButton::clicked, m_undo, &QUndoGroup::undo);
  connect(redo, &QPushButton::clicked, m_undo, &QUndoGroup::redo);
  connect(m_undo, &QUndoGroup::canUndoChanged, undo, &QPushButton::setEnabled);
  connect(m_undo, &QUndoGroup::canRedoChanged, redo, &QPushButton::setEnabled);
  undo->setEnabled(false);
  redo->setEnabled(false);
  connect(add_pose, &QPushButton::clicked, this, [this] { addRobotPose(); });
  connect(remove, &QPushButton::clicked, this, [this] { deleteSelected(); });
  connect(simplify_button, &QPushButton::clicked, this,
          [this] { simplify(m_simplify_tolerance->value() / kDegPerRad); });
  connect(retime_button, &QPushButton::clicked, this, [this] { retime(); });
  connect(krl, &QPushButton::clicked, this, [this] {
    const QString dir = QFileDialog::getExistingDirectory(this, tr("Export KRL Into Folder"));
    if (!dir.isEmpty()) exportKrl(dir);
  });
  connect(csv, &QPushButton::clicked, this, [this] {
    const QString file = QFileDialog::getSaveFileName(this, tr("Export CSV"), "trajectory.csv",
                                                      tr("CSV files (*.csv)"));
    if (!file.isEmpty()) exportCsv(file);
  });
  connect(m_list, &QListWidget::currentRowChanged, this, &TrajectoriesPanel::showCurrent);
  connect(m_table->selectionModel(), &QItemSelectionModel::selectionChanged, this,
          &TrajectoriesPanel::updatePreview);
  connect(m_model, &TrajectoryTableModel::editRefused, this, [this](const QString& why) {
    m_controller.log(SessionController::Warning, tr("Edit refused: %1").arg(why));
  });
  connect(m_bar, &TrajectoryReplayBar::message, this,
          [this](const QString& text) { m_controller.log(SessionController::Warning, text); });
  connect(m_bar, &TrajectoryReplayBar::timeChanged, m_plot, &JointPlot::setCursor);
  // The ghost robot previews where the user scrubs; a replay moves the robot itself, so its
  // start and its end (finished, stopped or faulted) take the ghost away.
  connect(m_bar, &TrajectoryReplayBar::scrubbed, this, [this](double t_s) {
    m_preview_time = m_replay->active() ? -1.0 : t_s;
    updatePreview();
  });
  connect(m_replay, &ReplayController::stateChanged, this, [this] {
    if (m_preview_time < 0.0) return;
    m_preview_time = -1.0;
    updatePreview();
  });
  connect(&controller, &SessionController::aboutToChangeModel, this, [this] {
    if (recording()) stopRecording();  // keep what the old session recorded
    // Retime and simplify commands refer to the old model's kinematics.
    for (TrajectoryDocument* document : m_documents) document->undoStack()->clear();
  });
  updateButtons();
}

TrajectoriesPanel::~TrajectoriesPanel() { m_replay->stop(); }

bool TrajectoriesPanel::recording() const { return m_controller.robot().recording(); }

bool TrajectoriesPanel::startRecording() {
  if (!m_controller.robot().connected()) {
    m_controller.log(SessionController::Warning, tr("Recording needs a connected robot."));
    return false;
  }
  RecorderSettings settings;
  settings.name = tr("Recording %1").arg(m_documents.size() + 1).toStdString();
  settings.period_s = kRecordPeriodS;  // 50 Hz on the grid, whatever the poll's jitter
  settings.steady = true;
  // Journalled into the autosave folder so that a crash loses at most the last 0.5 s.
  std::error_code ec;
  std::filesystem::create_directories(m_autosave_folder, ec);
  if (!ec) {
    const QString stamp = QDateTime::currentDateTimeUtc().toString("yyyyMMdd-hhmmss-zzz");
    settings.autosave_file = m_autosave_folder / ("recording-" + stamp.toStdString() + ".jsonl");
  }
  std::string error;
  if (!m_controller.robot().startRecording(settings, error)) {
    m_controller.log(SessionController::Error,
                     tr("Cannot record: %1").arg(QString::fromStdString(error)));
    return false;
  }
  m_recording_journal = settings.autosave_file;
  if (ec)
    m_controller.log(SessionController::Warning,
                     tr("Recording without autosave: cannot create %1: %2")
                         .arg(QString::fromStdString(m_autosave_folder.string()),
                              QString::fromStdString(ec.message())));
  m_controller.log(SessionController::Info, tr("Recording started."));
  m_record->setChecked(true);
  m_record_clock.start();
  m_record_timer->start();
  updateButtons();
  return true;
}

void TrajectoriesPanel::stopRecording() {
  std::optional<Trajectory> trajectory = m_controller.robot().stopRecording();
  m_record->setChecked(false);
  m_record_timer->stop();
  updateButtons();
  const std::filesystem::path journal = std::exchange(m_recording_journal, {});
  if (!trajectory) return;
  const IdleTrim trim = trimIdleEnds(*trajectory, kIdleToleranceRad);
  if (trim.any())
    m_controller.log(SessionController::Info,
                     tr("Recording stopped: %1 waypoints, %2 s (standing still trimmed: %3 s at "
                        "the start, %4 s at the end).")
                         .arg(trajectory->size())
                         .arg(localNumber(trajectory->duration(), 1))
                         .arg(localNumber(trim.front_s, 1))
                         .arg(localNumber(trim.back_s, 1)));
  else
    m_controller.log(SessionController::Info, tr("Recording stopped: %1 waypoints, %2 s.")
                                                  .arg(trajectory->size())
                                                  .arg(localNumber(trajectory->duration(), 1)));
  std::error_code ignored;
  if (trajectory->empty()) {
    if (!journal.empty()) std::filesystem::remove(journal, ignored);
    return;
  }
  // The journal stays until the trajectory is saved or discarded.
  add(std::move(*trajectory), QString())->setAutosaveJournal(journal);
}

int TrajectoriesPanel::recoverAutosaves() {
  const std::vector<AutosaveEntry> found = findRecoverableJournals(m_autosave_folder, true);
  if (found.empty()) return 0;
  const RecoveryChoice choice = m_recovery_prompt(found);
  int recovered = 0;
  for (const std::size_t index : choice.chosen) {
    if (index >= found.size()) continue;
    const AutosaveEntry& entry = found[index];
    const QString file = QString::fromStdString(entry.file.string());
    if (choice.action == RecoveryChoice::Action::Discard) {
      std::error_code ec;
      std::filesystem::remove(entry.file, ec);
      if (ec)
        m_controller.log(
            SessionController::Error,
            tr("Cannot delete %1: %2").arg(file, QString::fromStdString(ec.message())));
      else
        m_controller.log(SessionController::Info, tr("Deleted the recording %1.").arg(file));
      continue;
    }
    if (choice.action != RecoveryChoice::Action::Recover) continue;
    try {
      JournalRecovery recovery = recoverJournal(entry.file);
      const std::size_t waypoints = recovery.trajectory.size();
      add(std::move(recovery.trajectory), QString())->setAutosaveJournal(entry.file);
      ++recovered;
      m_controller.log(SessionController::Info,
                       tr("Recovered %1 waypoints from %2; save the trajectory to keep it.")
                           .arg(waypoints)
                           .arg(file));
    } catch (const std::exception& e) {
      m_controller.log(SessionController::Error, tr("Cannot recover: %1").arg(e.what()));
    }
  }
  return recovered;
}

std::vector<TrajectoryDocument*> TrajectoriesPanel::documents() const { return m_documents; }

TrajectoryDocument* TrajectoriesPanel::current() const {
  const int row = m_list->currentRow();
  return row >= 0 && row < static_cast<int>(m_documents.size()) ? m_documents[row] : nullptr;
}

void TrajectoriesPanel::setCurrent(int row) { m_list->setCurrentRow(row); }

TrajectoryDocument* TrajectoriesPanel::add(Trajectory trajectory, const QString& file) {
  auto* document = new TrajectoryDocument(std::move(trajectory), file, this);
  m_undo->addStack(document->undoStack());
  m_documents.push_back(document);
  connect(document, &TrajectoryDocument::changed, this, [this, document] {
    if (document != current()) return;
    m_plot->setTrajectory(&document->trajectory());
    updatePreview();
  });
  connect(document, &TrajectoryDocument::modifiedChanged, this, &TrajectoriesPanel::refreshList);
  connect(document, &TrajectoryDocument::changed, this, &TrajectoriesPanel::refreshList);
  m_list->addItem(document->title());
  m_list->setCurrentRow(m_list->count() - 1);
  return document;
}

void TrajectoriesPanel::refreshList() {
  for (std::size_t i = 0; i < m_documents.size(); ++i)
    m_list->item(static_cast<int>(i))->setText(m_documents[i]->title());
}

void TrajectoriesPanel::showCurrent() {
  TrajectoryDocument* document = current();
  m_model->setDocument(document);
  if (const Session* session = m_controller.session())
    m_model->setJointLimits(session->robot().kinematics().lower,
                            session->robot().kinematics().upper);
  m_undo->setActiveStack(document ? document->undoStack() : nullptr);
  m_plot->setTrajectory(document ? &document->trajectory() : nullptr);
  m_bar->setDocument(document);
  m_preview_time = -1.0;
  updatePreview();
  updateButtons();
  emit currentChanged();
}

void TrajectoriesPanel::newTrajectory() {
  const Session* session = m_controller.session();
  if (!session) return;
  Trajectory trajectory;
  trajectory.metadata.name = tr("Untitled %1").arg(m_documents.size() + 1).toStdString();
  trajectory.metadata.robot = session->robot().kinematics().robot_name;
  trajectory.metadata.joint_names = session->robot().kinematics().joint_names;
  trajectory.metadata.created_utc = utcTimestamp();
  trajectory.metadata.source = "edit";
  trajectory.waypoints.push_back({0.0, m_controller.measuredJoints(), {}});
  add(std::move(trajectory), QString());
}

namespace {

/// Reads a trajectory file; any thread. `error` set (and an empty trajectory) on failure.
Trajectory readTrajectoryFile(const QString& file, QString& error) {
  try {
    const bool csv = QFileInfo(file).suffix().compare("csv", Qt::CaseInsensitive) == 0;
    return csv ? loadTrajectoryCsv(file.toStdString()) : loadTrajectory(file.toStdString());
  } catch (const std::exception& e) {
    error = QString::fromUtf8(e.what());
  }
  return {};
}

}  // namespace

bool TrajectoriesPanel::openFile(const QString& file) {
  QString error;
  Trajectory trajectory = readTrajectoryFile(file, error);
  if (!error.isEmpty()) {
    m_controller.log(SessionController::Error, tr("Cannot open the trajectory: %1").arg(error));
    return false;
  }
  add(std::move(trajectory), file);
  return true;
}

TrajectoryDocument* TrajectoriesPanel::addFromCell(Trajectory trajectory, const QString& file) {
  TrajectoryDocument* document = add(std::move(trajectory), file);
  if (file.isEmpty()) {
    document->markKeptElsewhere();
    refreshList();
    updateButtons();
  }
  return document;
}

void TrajectoriesPanel::openFileInBackground(const QString& file) {
  struct Read {
    Trajectory trajectory;
    QString error;
  };
  auto* watcher = new QFutureWatcher<Read>(this);
  connect(watcher, &QFutureWatcher<Read>::finished, this, [this, watcher, file] {
    Read read = watcher->future().takeResult();
    watcher->deleteLater();
    if (!read.error.isEmpty()) {
      m_controller.log(SessionController::Error,
                       tr("Cannot open the trajectory: %1").arg(read.error));
      emit opened(file, false);
      return;
    }
    add(std::move(read.trajectory), file);
    emit opened(file, true);
  });
  watcher->setFuture(QtConcurrent::run([file] {
    Read read;
    read.trajectory = readTrajectoryFile(file, read.error);
    return read;
  }));
}

bool TrajectoriesPanel::saveAs(const QString& file) {
  TrajectoryDocument* document = current();
  if (!document) return false;
  try {
    document->save(file);
  } catch (const std::exception& e) {
    m_controller.log(SessionController::Error, tr("Cannot save the trajectory: %1").arg(e.what()));
    return false;
  }
  m_controller.log(SessionController::Info, tr("Saved %1.").arg(file));
  return true;
}

bool TrajectoriesPanel::save() {
  TrajectoryDocument* document = current();
  if (!document) return false;
  QString file = document->file();
  if (file.isEmpty() || QFileInfo(file).suffix().compare("json", Qt::CaseInsensitive) != 0)
    file = QFileDialog::getSaveFileName(this, tr("Save Trajectory"), "trajectory.json",
                                        tr("Trajectories (*.json)"));
  return !file.isEmpty() && saveAs(file);
}

bool TrajectoriesPanel::maybeSave(TrajectoryDocument* document) {
  if (!document->modified()) return true;
  switch (m_prompt(document->title())) {
    case UnsavedChoice::Discard:
      return true;
    case UnsavedChoice::Cancel:
      return false;
    case UnsavedChoice::Save:
      setCurrent(static_cast<int>(std::find(m_documents.begin(), m_documents.end(), document) -
                                  m_documents.begin()));
      return save();
  }
  return false;
}

bool TrajectoriesPanel::confirmClose() {
  if (recording()) stopRecording();
  for (TrajectoryDocument* document : m_documents)
    if (!maybeSave(document)) return false;
  // Saved or discarded, each one: their journals are no longer needed.
  for (TrajectoryDocument* document : m_documents) document->discardAutosave();
  return true;
}

bool TrajectoriesPanel::push(std::unique_ptr<TrajectoryCommand> command) {
  TrajectoryDocument* document = current();
  if (!document) return false;
  const QString why = document->push(std::move(command));
  if (!why.isEmpty()) {
    m_controller.log(SessionController::Warning, tr("Edit refused: %1").arg(why));
    return false;
  }
  return true;
}

bool TrajectoriesPanel::addRobotPose() {
  TrajectoryDocument* document = current();
  if (!document) return false;
  const Trajectory& t = document->trajectory();
  const double time = t.empty() ? 0.0 : t.waypoints.back().t_s + 1.0;
  return push(std::make_unique<InsertWaypointCommand>(
      static_cast<int>(t.size()), Waypoint{time, m_controller.measuredJoints(), {}}));
}

bool TrajectoriesPanel::deleteSelected() {
  const QModelIndexList rows = m_table->selectionModel()->selectedRows();
  if (rows.isEmpty()) return false;
  int first = rows.front().row(), last = first;
  for (const QModelIndex& index : rows) {
    first = std::min(first, index.row());
    last = std::max(last, index.row());
  }
  if (last - first + 1 != rows.size()) {
    m_controller.log(SessionController::Warning,
                     tr("Delete works on one contiguous block of waypoints."));
    return false;
  }
  return push(std::make_unique<DeleteWaypointsCommand>(first, last - first + 1));
}

bool TrajectoriesPanel::simplify(double tolerance_rad) {
  TrajectoryDocument* document = current();
  if (!document) return false;
  SimplifySettings settings;
  settings.tolerance = tolerance_rad;
  const std::size_t before = document->trajectory().size();
  auto command = std::make_unique<SimplifyCommand>(settings);
  const SimplifyCommand& done = *command;  // kept by the document's history
  if (!push(std::move(command))) return false;
  m_controller.log(SessionController::Info,
                   tr("Simplified: %1 → %2 waypoints; each dropped one lies within %3° of the "
                      "path in joint space (the farthest %4°). Undo brings them back.")
                       .arg(before)
                       .arg(done.result().kept.size())
                       .arg(localNumber(tolerance_rad * kDegPerRad, 2))
                       .arg(localNumber(done.result().max_deviation * kDegPerRad, 2)));
  return true;
}

bool TrajectoriesPanel::retime() {
  const Session* session = m_controller.session();
  if (!session) return false;
  MotionSettings motion = session->settings().motion;
  motion.tcp_speed_cap_mps = m_controller.robot().tcpSpeedCap();
  RetimeSettings settings;
  settings.tcp_speed_cap_mps = m_controller.robot().tcpSpeedCap();
  settings.tcp_model = &session->robot().kinematics();
  TrajectoryDocument* document = current();
  if (!document) return false;
  const double before_s = document->trajectory().duration();
  auto command = std::make_unique<RetimeCommand>(
      MotionLimits::fromModel(session->robot().kinematics(), motion), settings);
  const RetimeCommand& done = *command;  // kept by the document's history
  if (!push(std::move(command))) return false;
  m_controller.log(SessionController::Info,
                   tr("Retimed: %1 s → %2 s, within the joint limits and the TCP speed cap of "
                      "%3 mm/s. Undo restores the old times.")
                       .arg(localNumber(before_s, 2))
                       .arg(localNumber(done.result().duration_s, 2))
                       .arg(localNumber(settings.tcp_speed_cap_mps * 1000.0, 0)));
  return true;
}

bool TrajectoriesPanel::exportKrl(const QString& directory) {
  TrajectoryDocument* document = current();
  if (!document) return false;
  KrlSettings settings;
  const Trajectory& trajectory = document->trajectory();
  if (!trajectory.metadata.name.empty()) settings.program_name = trajectory.metadata.name;
  settings.program_name = sanitizeKrlIdentifier(settings.program_name).name;
  if (const Result<void> why = validateKrlExport(trajectory, settings); !why) {
    m_controller.log(SessionController::Error,
                     tr("Cannot export KRL: %1").arg(QString::fromStdString(why.error().text())));
    return false;
  }
  try {
    const KrlProgram program = hg::exportKrl(trajectory, settings);
    writeKrl(program, directory.toStdString());
    if (program.dropped_points > 0)
      m_controller.log(SessionController::Info,
                       tr("Exported KRL program %1 (%2 points; %3 dropped that moved no axis "
                          "more than %4°) to %5.")
                           .arg(QString::fromStdString(program.program_name))
                           .arg(program.points)
                           .arg(program.dropped_points)
                           .arg(localNumber(settings.min_step_deg, 2))
                           .arg(directory));
    else
      m_controller.log(SessionController::Info,
                       tr("Exported KRL program %1 (%2 points) to %3.")
                           .arg(QString::fromStdString(program.program_name))
                           .arg(program.points)
                           .arg(directory));
  } catch (const std::exception& e) {
    m_controller.log(SessionController::Error, tr("Cannot export KRL: %1").arg(e.what()));
    return false;
  }
  return true;
}

bool TrajectoriesPanel::exportCsv(const QString& file) {
  TrajectoryDocument* document = current();
  if (!document) return false;
  try {
    writeFileAtomically(file.toStdString(), trajectoryToCsv(document->trajectory()));
  } catch (const std::exception& e) {
    m_controller.log(SessionController::Error, tr("Cannot export CSV: %1").arg(e.what()));
    return false;
  }
  m_controller.log(SessionController::Info, tr("Exported %1.").arg(file));
  return true;
}

void TrajectoriesPanel::updateButtons() {
  const bool have = current() != nullptr;
  for (QPushButton* button : m_edit_buttons) button->setEnabled(have && !recording());
  m_record->setText(recording() ? tr("Stop Recording") : tr("Record"));
  showRecordingStatus();
}

QString TrajectoriesPanel::recordingStatus() const {
  return recording() ? m_record_status->text() : QString();
}

void TrajectoriesPanel::showRecordingStatus() {
  const bool on = recording();
  m_record_dot->setVisible(on);
  m_record_status->setVisible(on);
  if (!on) {
    m_record_status->clear();
    return;
  }
  const qint64 seconds = m_record_clock.isValid() ? m_record_clock.elapsed() / 1000 : 0;
  const QString elapsed =
      QStringLiteral("%1:%2").arg(seconds / 60).arg(seconds % 60, 2, 10, QLatin1Char('0'));
  m_record_status->setText(
      tr("Recording %1 · %2 waypoints").arg(elapsed).arg(m_controller.robot().recordedWaypoints()));
}

void TrajectoriesPanel::updatePreview() {
  std::vector<Eigen::VectorXd> joints;
  TrajectoryDocument* document = current();
  if (document && !document->trajectory().empty()) {
    const Trajectory& t = document->trajectory();
    QModelIndexList rows = m_table->selectionModel()->selectedRows();
    if (rows.size() > 1) {
      std::sort(rows.begin(), rows.end());
      const int step = std::max<int>(1, static_cast<int>(rows.size()) / kMaxPathPoints);
      for (int i = 0; i < rows.size(); i += step) joints.push_back(t.waypoints[rows[i].row()].q);
      if ((rows.size() - 1) % step != 0) joints.push_back(t.waypoints[rows.back().row()].q);
    } else if (m_preview_time >= 0.0 && validateTrajectory(t).empty()) {
      joints.push_back(
          TrajectoryInterpolant(t).positionAt(t.waypoints.front().t_s + m_preview_time));
    } else if (rows.size() == 1) {
      joints.push_back(t.waypoints[rows.front().row()].q);
    }
  }
  emit previewChanged(joints);
}

}  // namespace hg
