#pragma once
/// The Trajectories panel: the recordings and opened files (Record / Stop), the editable waypoint
/// table of the selected one (undo and redo through QUndoStack wrapping the core's edit
/// commands), its joint plot (commanded against measured), the replay controls with the
/// timeline, and the actions: add the robot's pose as a waypoint, delete, simplify, retime,
/// export KRL and CSV. A selection of waypoints is previewed in the 3D view (previewChanged).
/// The File menu's New / Open / Save / Save As call newTrajectory(), openFile(), save() and
/// saveAs(); closing asks about unsaved changes (confirmClose()). Recordings are journalled in
/// the autosave folder until saved or discarded; recoverAutosaves() offers what a crash left
/// there (the app calls it at start).

#include <QElapsedTimer>
#include <QWidget>
#include <filesystem>
#include <functional>
#include <vector>

#include "core/trajectory/autosave.hpp"
#include "core/trajectory/trajectory.hpp"

class QDoubleSpinBox;
class QLabel;
class QListWidget;
class QPushButton;
class QTableView;
class QTimer;
class QUndoGroup;

namespace hg {

class JointPlot;
class ReplayController;
class SessionController;
class TrajectoryDocument;
class TrajectoryReplayBar;
class TrajectoryTableModel;

class TrajectoriesPanel : public QWidget {
  Q_OBJECT

 public:
  /// What to do with unsaved changes.
  enum class UnsavedChoice { Save, Discard, Cancel };
  using UnsavedPrompt = std::function<UnsavedChoice(const QString& title)>;
  /// What to do with recordings a crash left: recover or discard the chosen ones, or keep all
  /// of them for the next start.
  struct RecoveryChoice {
    enum class Action { Recover, Discard, Later } action = Action::Later;
    std::vector<std::size_t> chosen;  ///< indices into the offered entries
  };
  using RecoveryPrompt = std::function<RecoveryChoice(const std::vector<AutosaveEntry>& found)>;

  explicit TrajectoriesPanel(SessionController& controller, QWidget* parent = nullptr);
  ~TrajectoriesPanel() override;

  /// Starts recording the robot's state (commanded and measured joints, every 50 ms) through
  /// the Session's recorder tap, journalled into the autosave folder.
  bool startRecording();
  /// Ends the recording and adds it to the list.
  void stopRecording();
  bool recording() const;
  /// What shows beside the red dot while recording ("Recording 0:42 · 840 waypoints", updated
  /// four times a second); empty when not recording.
  QString recordingStatus() const;

  /// The trajectories in the list, in order.
  std::vector<TrajectoryDocument*> documents() const;
  TrajectoryDocument* current() const;
  void setCurrent(int row);
  /// A new trajectory holding the robot's measured pose as its one waypoint.
  void newTrajectory();
  /// Opens a trajectory file (JSON, a recorder journal, or CSV) into the list.
  bool openFile(const QString& file);
  /// Adds a trajectory that a cell file brought, already read: `file` is the file it refers
  /// to, or empty for a document stored inline in the cell (listed unmodified, without a file).
  TrajectoryDocument* addFromCell(Trajectory trajectory, const QString& file);
  /// The same with the file read and parsed on a worker thread (the File menu and the Open
  /// button use it, so a 100,000-waypoint file does not stall the GUI); opened() follows.
  void openFileInBackground(const QString& file);
  /// Saves the current trajectory to its file (asks for one when it has none); false on error
  /// or when cancelled.
  bool save();
  bool saveAs(const QString& file);
  /// The old name of saveAs() for the selected trajectory.
  bool saveSelected(const QString& file) { return saveAs(file); }
  /// Asks about every modified trajectory; false when the user cancels.
  bool confirmClose();
  /// Replaces the Save / Discard / Cancel question (tests).
  void setUnsavedPrompt(UnsavedPrompt prompt) { m_prompt = std::move(prompt); }

  /// Where recordings are journalled (default: defaultAutosaveFolder()).
  void setAutosaveFolder(std::filesystem::path folder) { m_autosave_folder = std::move(folder); }
  const std::filesystem::path& autosaveFolder() const { return m_autosave_folder; }
  /// Offers the journals left in the autosave folder (findRecoverableJournals, finished ones
  /// included) through the recovery prompt: recovered ones open as unsaved trajectories that
  /// keep their journal until saved, discarded ones are deleted. Returns how many were
  /// recovered; nothing is asked when the folder holds none.
  int recoverAutosaves();
  /// Replaces the recovery dialog (tests).
  void setRecoveryPrompt(RecoveryPrompt prompt) { m_recovery_prompt = std::move(prompt); }

  /// Appends the robot's measured joints as a waypoint 1 s after the last one.
  bool addRobotPose();
  /// Deletes the selected waypoints (one contiguous block).
  bool deleteSelected();
  /// Simplifies (joint-space RDP, `tolerance_rad`) / retimes the current trajectory for the
  /// robot's limits and TCP cap (quintic, so it can be replayed).
  bool simplify(double tolerance_rad = 0.01);
  bool retime();
  bool exportKrl(const QString& directory);
  bool exportCsv(const QString& file);

  QTableView* table() const { return m_table; }
  TrajectoryTableModel* model() const { return m_model; }
  QUndoGroup* undoGroup() const { return m_undo; }
  JointPlot* plot() const { return m_plot; }
  TrajectoryReplayBar* replayBar() const { return m_bar; }
  ReplayController* replay() const { return m_replay; }

 signals:
  /// The waypoints to preview in the 3D view (ghost robots and the TCP path), in joint space;
  /// empty: none.
  void previewChanged(const std::vector<Eigen::VectorXd>& joints);
  void currentChanged();
  /// openFileInBackground() is done: the file is in the list (ok) or the error was logged.
  void opened(const QString& file, bool ok);

 private:
  TrajectoryDocument* add(Trajectory trajectory, const QString& file);
  bool push(std::unique_ptr<class TrajectoryCommand> command);
  bool maybeSave(TrajectoryDocument* document);
  void refreshList();
  void updateButtons();
  void updatePreview();
  void showCurrent();
  void showRecordingStatus();

  SessionController& m_controller;
  std::vector<TrajectoryDocument*> m_documents;  ///< children of this panel
  QListWidget* m_list = nullptr;
  QPushButton* m_record = nullptr;
  QLabel* m_record_dot = nullptr;
  QLabel* m_record_status = nullptr;
  QDoubleSpinBox* m_simplify_tolerance = nullptr;  ///< degrees
  QTimer* m_record_timer = nullptr;
  QElapsedTimer m_record_clock;  ///< since Record
  QPushButton* m_save = nullptr;
  std::vector<QPushButton*> m_edit_buttons;
  QTableView* m_table = nullptr;
  TrajectoryTableModel* m_model = nullptr;
  QUndoGroup* m_undo = nullptr;
  JointPlot* m_plot = nullptr;
  ReplayController* m_replay = nullptr;
  TrajectoryReplayBar* m_bar = nullptr;
  UnsavedPrompt m_prompt;
  RecoveryPrompt m_recovery_prompt;
  std::filesystem::path m_autosave_folder;
  std::filesystem::path m_recording_journal;  ///< of the recording in progress
  double m_preview_time = -1.0;               ///< the scrubber's preview time, s; < 0: none
};

}  // namespace hg
