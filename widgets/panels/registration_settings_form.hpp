#pragma once
/// The registration parameters the operator may change (core/registration RegistrationSettings):
/// the samples drawn from a mesh scan, the crop radius, the MLS radius, the method (ours or the
/// paper's PCL pipeline) and the quality gate's thresholds. Units at the UI: mm and metres.

#include <QGroupBox>

#include "core/registration/robot_registration.hpp"

class QComboBox;
class QDoubleSpinBox;
class QSpinBox;

namespace hg {

class RegistrationSettingsForm : public QGroupBox {
  Q_OBJECT

 public:
  explicit RegistrationSettingsForm(QWidget* parent = nullptr);
  /// The settings as shown (the core defaults for everything not shown).
  RegistrationSettings settings() const;
  void setSettings(const RegistrationSettings& settings);
  QComboBox* methodBox() const { return m_method; }

 private:
  QSpinBox* m_samples = nullptr;
  QDoubleSpinBox* m_crop = nullptr;  ///< m; 0: automatic
  QDoubleSpinBox* m_mls = nullptr;   ///< mm; −1: the method's default, 0: none
  QComboBox* m_method = nullptr;
  QDoubleSpinBox* m_min_fitness = nullptr;
  QDoubleSpinBox* m_max_rms = nullptr;  ///< mm
  QDoubleSpinBox* m_max_ambiguity = nullptr;
  QDoubleSpinBox* m_min_explained = nullptr;
};

}  // namespace hg
