#include "widgets/panels/autosave_recovery_dialog.hpp"

#include <QDateTime>
#include <QDialogButtonBox>
#include <QFileInfo>
#include <QLabel>
#include <QListWidget>
#include <QMessageBox>
#include <QPushButton>
#include <QVBoxLayout>

namespace hg {
namespace {

using Action = TrajectoriesPanel::RecoveryChoice::Action;

QString rowText(const AutosaveEntry& entry) {
  const QString file = QString::fromStdString(entry.file.filename().string());
  if (!entry.error.empty())
    return AutosaveRecoveryDialog::tr("%1 — cannot be recovered: %2")
        .arg(file, QString::fromStdString(entry.error));
  const QDateTime written = QFileInfo(QString::fromStdString(entry.file.string())).lastModified();
  const QString when = written.isValid() ? written.toString("yyyy-MM-dd hh:mm") : QString();
  const QString name = entry.name.empty() ? file : QString::fromStdString(entry.name);
  return (entry.finished ? AutosaveRecoveryDialog::tr("%1 — %2 waypoints, %3, not saved")
                         : AutosaveRecoveryDialog::tr("%1 — %2 waypoints, %3, interrupted"))
      .arg(name)
      .arg(entry.waypoints)
      .arg(when);
}

}  // namespace

AutosaveRecoveryDialog::AutosaveRecoveryDialog(const std::vector<AutosaveEntry>& found,
                                               QWidget* parent)
    : QDialog(parent) {
  setWindowTitle(tr("Recover Recordings"));
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(
      new QLabel(tr("HandGuide did not close normally. These recordings were not saved:"), this));
  m_list = new QListWidget(this);
  for (const AutosaveEntry& entry : found) {
    auto* item = new QListWidgetItem(rowText(entry), m_list);
    item->setFlags(Qt::ItemIsUserCheckable | Qt::ItemIsEnabled);
    item->setCheckState(entry.error.empty() ? Qt::Checked : Qt::Unchecked);
    item->setToolTip(QString::fromStdString(entry.file.string()));
  }
  layout->addWidget(m_list);
  auto* buttons = new QDialogButtonBox(this);
  QPushButton* recover = buttons->addButton(tr("Recover"), QDialogButtonBox::AcceptRole);
  recover->setToolTip(tr("Open the checked recordings as unsaved trajectories"));
  QPushButton* remove = buttons->addButton(tr("Delete"), QDialogButtonBox::DestructiveRole);
  remove->setToolTip(tr("Delete the checked recordings for good"));
  QPushButton* later = buttons->addButton(tr("Later"), QDialogButtonBox::RejectRole);
  later->setToolTip(tr("Keep them all and ask again at the next start"));
  layout->addWidget(buttons);
  connect(recover, &QPushButton::clicked, this, [this] { choose(Action::Recover); });
  connect(later, &QPushButton::clicked, this, [this] { choose(Action::Later); });
  connect(remove, &QPushButton::clicked, this, [this] {
    const auto answer =
        QMessageBox::question(this, tr("Delete Recordings"),
                              tr("Delete %n checked recording(s)? This cannot be undone.", nullptr,
                                 static_cast<int>(checked().size())));
    if (answer == QMessageBox::Yes) choose(Action::Discard);
  });
  recover->setDefault(true);
}

std::vector<std::size_t> AutosaveRecoveryDialog::checked() const {
  std::vector<std::size_t> rows;
  for (int i = 0; i < m_list->count(); ++i)
    if (m_list->item(i)->checkState() == Qt::Checked) rows.push_back(static_cast<std::size_t>(i));
  return rows;
}

void AutosaveRecoveryDialog::choose(Action action) {
  m_choice.action = action;
  m_choice.chosen = action == Action::Later ? std::vector<std::size_t>{} : checked();
  action == Action::Later ? reject() : accept();
}

TrajectoriesPanel::RecoveryChoice AutosaveRecoveryDialog::ask(
    QWidget* parent, const std::vector<AutosaveEntry>& found) {
  AutosaveRecoveryDialog dialog(found, parent);
  dialog.exec();
  return dialog.choice();
}

}  // namespace hg
