#pragma once
/// "Controller Files…": the KUKA controller's side of an RSI connection (docs/kuka.md), as
/// `handguide-cli kuka-package` writes it, for a user who never opens a terminal. It takes the
/// PC's address (this machine's addresses offered), the port, the RSI version, the cycle, the
/// start pose (degrees, the robot's joints when it opened) and the output folder, writes the
/// package through core (generateKukaPackage, writeKukaPackage) and lists the files written and
/// where INSTALL.txt is. Problems are shown in the dialog in core's words; the entries stay.

#include <QDialog>
#include <QStringList>
#include <vector>

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;

namespace hg {

class SessionController;

/// What the Connections panel's RSI fields hold when the dialog opens.
struct ControllerFilesDefaults {
  QString host;      ///< the RSI address field; used when it is a concrete IPv4 address
  int port = 49152;  ///< the RSI port field
  int cycle_ms = 4;  ///< the RSI cycle field, 4 or 12
};

class ControllerFilesDialog : public QDialog {
  Q_OBJECT

 public:
  /// Needs a loaded model (`controller.session()`).
  ControllerFilesDialog(SessionController& controller, const ControllerFilesDefaults& defaults,
                        QWidget* parent = nullptr);

  /// Writes the package; false with the problem shown (nothing written when the settings
  /// are invalid).
  bool writeFiles();

  // The fields, for tests.
  QComboBox* addressBox() const { return m_address; }
  QSpinBox* portBox() const { return m_port; }
  QComboBox* versionBox() const { return m_version; }
  QComboBox* cycleBox() const { return m_cycle; }
  /// The start pose's joint `i`, degrees.
  QDoubleSpinBox* startBox(int i) const { return m_start[static_cast<std::size_t>(i)]; }
  QLineEdit* folderEdit() const { return m_folder; }
  QPushButton* writeButton() const { return m_write; }
  QPushButton* openFolderButton() const { return m_open; }
  /// The problem shown, or "" after a successful write.
  QString problemText() const;
  /// The files the last successful write made (absolute paths, the package's order).
  const QStringList& writtenFiles() const { return m_written; }

 private:
  void chooseFolder();

  SessionController& m_controller;
  QComboBox* m_address = nullptr;
  QSpinBox* m_port = nullptr;
  QComboBox* m_version = nullptr;
  QComboBox* m_cycle = nullptr;
  std::vector<QDoubleSpinBox*> m_start;
  QLineEdit* m_folder = nullptr;
  QPushButton* m_write = nullptr;
  QPushButton* m_open = nullptr;
  QLabel* m_problem = nullptr;
  QLabel* m_result = nullptr;
  QStringList m_written;
};

}  // namespace hg
