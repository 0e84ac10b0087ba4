#pragma once
/// The Registration panel: the seed pose (the cube placed on the robot base in the scan), the
/// robot placement T_world_base with the display scale, and the scan's status. Registration
/// itself (ICP) is not part of this build; the panel says so instead of offering a dead button.

#include <QWidget>

class QDoubleSpinBox;
class QLabel;

namespace hg {

class SessionController;

class RegistrationPanel : public QWidget {
  Q_OBJECT

 public:
  explicit RegistrationPanel(SessionController& controller, QWidget* parent = nullptr);

 private:
  void showSeed();
  void showPlacement();
  void showScan();
  void applySeed();
  void applyPlacement();

  SessionController& m_controller;
  QDoubleSpinBox* m_seed[4] = {};   ///< x, y, z (mm), yaw (deg)
  QDoubleSpinBox* m_place[4] = {};  ///< x, y, z (mm), yaw (deg)
  QDoubleSpinBox* m_scale = nullptr;
  QLabel* m_scan = nullptr;
};

}  // namespace hg
