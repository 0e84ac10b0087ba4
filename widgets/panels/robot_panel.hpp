#pragma once
/// The Robot panel: load a model (URDF or xacro, with package paths), one slider and spin box
/// per joint bounded by its limits (degrees; millimetres for prismatic joints) showing the
/// commanded and the measured value, the tool pose and a home button.

#include <QWidget>
#include <vector>

class QDoubleSpinBox;
class QGridLayout;
class QLabel;
class QLineEdit;
class QSlider;

namespace hg {

class SessionController;

class RobotPanel : public QWidget {
  Q_OBJECT

 public:
  explicit RobotPanel(SessionController& controller, QWidget* parent = nullptr);

  /// Loads a model with the panel's package paths; false (and the reason shown) on failure.
  bool loadModel(const QString& file);
  /// Package folders, separated by ':' in the line edit.
  QStringList packagePaths() const;
  void setPackagePaths(const QStringList& paths);

  /// The joint spin box of joint `index` (tests and keyboard focus).
  QDoubleSpinBox* jointSpinBox(int index) const;
  QSlider* jointSlider(int index) const;
  /// The measured value shown for joint `index`, in display units.
  double shownMeasured(int index) const;

 signals:
  void modelLoadFailed(const QString& message);

 private:
  struct JointRow {
    QSlider* slider = nullptr;
    QDoubleSpinBox* spin = nullptr;
    QLabel* measured = nullptr;
    double unit = 1.0;  ///< display units per SI unit (deg/rad or mm/m)
    double measured_value = 0.0;
  };

  void rebuild();
  void showTargets();
  void showMeasured();
  void commandFromSpin(int index, double value);
  void browse();

  SessionController& m_controller;
  QLabel* m_model_label = nullptr;
  QLineEdit* m_package_paths = nullptr;
  QLabel* m_error = nullptr;
  QGridLayout* m_joint_grid = nullptr;
  QLabel* m_tool_pose = nullptr;
  std::vector<JointRow> m_rows;
  bool m_updating = false;
};

}  // namespace hg
