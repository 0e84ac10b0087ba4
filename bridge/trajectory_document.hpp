#pragma once
/// One trajectory being edited in the app: the core Trajectory, its file, and a QUndoStack whose
/// commands wrap the core's undoable edits (core/trajectory/edit_commands.hpp), so undo and redo
/// restore the waypoints bitwise as the core promises. Modified = not at the stack's clean state
/// (or never saved). A recording (or one recovered after a crash) keeps its recorder journal in
/// the autosave folder until it is saved or discarded: then discardAutosave() removes it, so a
/// journal left there at the next start is work a crash would otherwise have lost.
///
/// Threading: GUI thread only.

#include <QObject>
#include <QString>
#include <filesystem>
#include <memory>

#include "core/trajectory/edit_commands.hpp"
#include "core/trajectory/trajectory.hpp"

class QUndoStack;

namespace hg {

class TrajectoryDocument : public QObject {
  Q_OBJECT

 public:
  /// `file` empty: not saved yet (modified until saved).
  explicit TrajectoryDocument(Trajectory trajectory, const QString& file = {},
                              QObject* parent = nullptr);
  /// The trajectory is kept where it came from though it has no file of its own (a cell's
  /// inline document): not modified until edited; Save asks for a file.
  void markKeptElsewhere() { m_saved_once = true; }
  ~TrajectoryDocument() override;

  const Trajectory& trajectory() const { return m_trajectory; }
  QUndoStack* undoStack() const { return m_undo; }
  /// Validates `command` and applies it as an undoable step; returns the core's validation
  /// message (empty: applied).
  QString push(std::unique_ptr<TrajectoryCommand> command);
  const QString& file() const { return m_file; }
  bool modified() const;
  /// Writes the trajectory as JSON (atomic save) and marks the document clean. Throws on errors
  /// (the message names the file).
  void save(const QString& file);
  /// The autosave journal that holds this trajectory until it is saved (empty: none).
  const std::filesystem::path& autosaveJournal() const { return m_journal; }
  void setAutosaveJournal(std::filesystem::path journal) { m_journal = std::move(journal); }
  /// Removes the autosave journal (after a save, or when the user discards the trajectory).
  void discardAutosave();
  /// "name — 120 waypoints, 6.0 s" with a "*" when modified.
  QString title() const;

 signals:
  /// The waypoints changed (an edit, undo or redo).
  void changed();
  void modifiedChanged();

 private:
  friend class CoreUndoCommand;
  Trajectory m_trajectory;
  QString m_file;
  bool m_saved_once = false;
  std::filesystem::path m_journal;
  QUndoStack* m_undo = nullptr;
};

}  // namespace hg
