#pragma once
/// The dialog the app shows at start when recordings were left in the autosave folder by a
/// crash (or a kill): one checkable row per journal (its name, waypoints, when it was written and
/// whether the recording had ended; a journal that cannot be read shows why, unchecked), and
/// Recover / Delete / Later. Delete asks once more, since it cannot be undone.

#include <QDialog>
#include <vector>

#include "core/trajectory/autosave.hpp"
#include "widgets/panels/trajectory_panel.hpp"

class QListWidget;

namespace hg {

class AutosaveRecoveryDialog : public QDialog {
  Q_OBJECT

 public:
  AutosaveRecoveryDialog(const std::vector<AutosaveEntry>& found, QWidget* parent = nullptr);

  /// The rows checked now (indices into `found`).
  std::vector<std::size_t> checked() const;
  /// What the user chose (Later until a button was pressed).
  const TrajectoriesPanel::RecoveryChoice& choice() const { return m_choice; }
  QListWidget* list() const { return m_list; }
  /// Presses a button as the user would (tests); Delete skips the second question.
  void choose(TrajectoriesPanel::RecoveryChoice::Action action);

  /// Shows the dialog modally and returns the choice.
  static TrajectoriesPanel::RecoveryChoice ask(QWidget* parent,
                                               const std::vector<AutosaveEntry>& found);

 private:
  QListWidget* m_list = nullptr;
  TrajectoriesPanel::RecoveryChoice m_choice;
};

}  // namespace hg
