#pragma once
/// The Registration panel: the seed pose (the cube placed on the robot base in the scan), the
/// robot placement T_world_base with the display scale, the scan's status, and registration of
/// the robot to the scan from the seed (on a worker thread, with progress and cancel). An
/// accepted result becomes T_world_base and colours the scan by distance to the model.

#include <QWidget>

class QDoubleSpinBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QTimer;

namespace hg {

class RegistrationJob;
class SessionController;
struct RegistrationJobResult;

class RegistrationPanel : public QWidget {
  Q_OBJECT

 public:
  explicit RegistrationPanel(SessionController& controller, QWidget* parent = nullptr);

  /// Starts registration (the "Register" button); false when it cannot start (reason shown).
  bool startRegistration();
  RegistrationJob* job() const { return m_job; }
  /// The result line ("rms 3.1 mm, fitness 0.93, accepted …").
  QString resultText() const;

 private:
  void showSeed();
  void showPlacement();
  void showScan();
  void applySeed();
  void applyPlacement();
  void showProgress();
  void registrationFinished(const RegistrationJobResult& result);

  SessionController& m_controller;
  QDoubleSpinBox* m_seed[4] = {};   ///< x, y, z (mm), yaw (deg)
  QDoubleSpinBox* m_place[4] = {};  ///< x, y, z (mm), yaw (deg)
  QDoubleSpinBox* m_scale = nullptr;
  QLabel* m_scan = nullptr;
  QPushButton* m_register = nullptr;
  QPushButton* m_cancel = nullptr;
  QProgressBar* m_progress = nullptr;
  QLabel* m_result = nullptr;
  QTimer* m_poll = nullptr;
  RegistrationJob* m_job = nullptr;
};

}  // namespace hg
