#include "bridge/trajectory_document.hpp"

#include <QFileInfo>
#include <QUndoCommand>
#include <QUndoStack>

#include "bridge/number_format.hpp"
#include "core/trajectory/trajectory_io.hpp"

namespace hg {

/// A core command on the stack: redo() applies it (QUndoStack::push runs it once), undo()
/// reverts it.
class CoreUndoCommand final : public QUndoCommand {
 public:
  CoreUndoCommand(TrajectoryDocument& document, std::unique_ptr<TrajectoryCommand> command)
      : QUndoCommand(QString::fromStdString(command->description())),
        m_document(document),
        m_command(std::move(command)) {}
  void redo() override {
    m_command->apply(m_document.m_trajectory);
    emit m_document.changed();
  }
  void undo() override {
    m_command->undo(m_document.m_trajectory);
    emit m_document.changed();
  }

 private:
  TrajectoryDocument& m_document;
  std::unique_ptr<TrajectoryCommand> m_command;
};

TrajectoryDocument::TrajectoryDocument(Trajectory trajectory, const QString& file, QObject* parent)
    : QObject(parent),
      m_trajectory(std::move(trajectory)),
      m_file(file),
      m_saved_once(!file.isEmpty()),
      m_undo(new QUndoStack(this)) {
  connect(m_undo, &QUndoStack::cleanChanged, this, &TrajectoryDocument::modifiedChanged);
}

TrajectoryDocument::~TrajectoryDocument() = default;

QString TrajectoryDocument::push(std::unique_ptr<TrajectoryCommand> command) {
  if (const Result<void> why = command->validate(m_trajectory); !why)
    return QString::fromStdString(why.error().text());
  m_undo->push(new CoreUndoCommand(*this, std::move(command)));
  return {};
}

bool TrajectoryDocument::modified() const { return !m_saved_once || !m_undo->isClean(); }

void TrajectoryDocument::save(const QString& file) {
  saveTrajectory(m_trajectory, file.toStdString());
  m_file = file;
  m_saved_once = true;
  m_undo->setClean();
  discardAutosave();
  emit modifiedChanged();
}

void TrajectoryDocument::discardAutosave() {
  if (m_journal.empty()) return;
  std::error_code ignored;  // already gone is fine; a journal that stays is offered again
  std::filesystem::remove(m_journal, ignored);
  m_journal.clear();
}

QString TrajectoryDocument::title() const {
  const QString name = m_trajectory.metadata.name.empty()
                           ? (m_file.isEmpty() ? tr("Untitled") : QFileInfo(m_file).fileName())
                           : QString::fromStdString(m_trajectory.metadata.name);
  return tr("%1%2 — %3 waypoints, %4 s")
      .arg(name, modified() ? QStringLiteral("*") : QString())
      .arg(m_trajectory.size())
      .arg(localNumber(m_trajectory.duration(), 1));
}

}  // namespace hg
