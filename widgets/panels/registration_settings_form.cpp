#include "widgets/panels/registration_settings_form.hpp"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QSpinBox>

#include "widgets/panels/spin_boxes.hpp"

namespace hg {
namespace {

QDoubleSpinBox* spin(QWidget* parent, double low, double high, int decimals, double step,
                     const QString& suffix = {}) {
  return makeSpinBox(parent, low, high, step, decimals, suffix);
}

}  // namespace

RegistrationSettingsForm::RegistrationSettingsForm(QWidget* parent)
    : QGroupBox(tr("Parameters"), parent) {
  auto* form = new QFormLayout(this);
  m_method = new QComboBox(this);
  m_method->addItem(tr("Ours (search, point-to-plane ICP)"),
                    static_cast<int>(RegistrationMethod::Ours));
  m_method->addItem(tr("Paper (PCL MLS + ICP)"), static_cast<int>(RegistrationMethod::Paper));
  m_method->setToolTip(
      tr("Ours searches around the seed and survives a rough seed; the paper's pipeline runs "
         "PCL's ICP from the seed as it is"));
  form->addRow(tr("Method:"), m_method);
  m_samples = new QSpinBox(this);
  m_samples->setRange(1000, 1000000);
  m_samples->setSingleStep(1000);
  m_samples->setToolTip(tr("Points drawn from a mesh scan (point clouds are used as they are)"));
  form->addRow(tr("Samples:"), m_samples);
  m_crop = spin(this, 0.0, 20.0, 2, 0.1, tr(" m"));
  m_crop->setSpecialValueText(tr("automatic"));
  m_crop->setToolTip(tr("The scan is cropped to this radius around the seed"));
  form->addRow(tr("Crop radius:"), m_crop);
  m_mls = spin(this, -1.0, 500.0, 0, 5.0, tr(" mm"));
  m_mls->setSpecialValueText(tr("method default"));
  m_mls->setToolTip(tr("Moving-least-squares smoothing radius; 0 mm: no smoothing"));
  form->addRow(tr("MLS radius:"), m_mls);
  m_min_fitness = spin(this, 0.0, 1.0, 2, 0.05);
  m_min_fitness->setToolTip(tr("Least share of the visible model points with a scan point near"));
  form->addRow(tr("Gate: min. fitness:"), m_min_fitness);
  m_max_rms = spin(this, 0.5, 100.0, 1, 0.5, tr(" mm"));
  form->addRow(tr("Gate: max. RMS:"), m_max_rms);
  m_max_ambiguity = spin(this, 0.0, 1.0, 2, 0.05);
  m_max_ambiguity->setToolTip(
      tr("Largest support of the runner-up pose over the best one (ours only)"));
  form->addRow(tr("Gate: max. ambiguity:"), m_max_ambiguity);
  m_min_explained = spin(this, 0.0, 1.0, 2, 0.05);
  m_min_explained->setToolTip(
      tr("Least share of the scan near the posed robot that lies on its surface"));
  form->addRow(tr("Gate: min. explained:"), m_min_explained);
  setSettings(RegistrationSettings{});
}

RegistrationSettings RegistrationSettingsForm::settings() const {
  RegistrationSettings s;
  s.method = static_cast<RegistrationMethod>(m_method->currentData().toInt());
  s.scene_points = static_cast<std::size_t>(m_samples->value());
  s.crop_radius_m = m_crop->value();
  s.mls_radius_m = m_mls->value() < 0.0 ? -1.0 : m_mls->value() / 1000.0;
  s.min_fitness = m_min_fitness->value();
  s.max_rms_mm = m_max_rms->value();
  s.max_ambiguity = m_max_ambiguity->value();
  s.min_explained = m_min_explained->value();
  return s;
}

void RegistrationSettingsForm::setSettings(const RegistrationSettings& s) {
  m_method->setCurrentIndex(m_method->findData(static_cast<int>(s.method)));
  m_samples->setValue(static_cast<int>(s.scene_points));
  m_crop->setValue(s.crop_radius_m);
  m_mls->setValue(s.mls_radius_m < 0.0 ? -1.0 : s.mls_radius_m * 1000.0);
  m_min_fitness->setValue(s.min_fitness);
  m_max_rms->setValue(s.max_rms_mm);
  m_max_ambiguity->setValue(s.max_ambiguity);
  m_min_explained->setValue(s.min_explained);
}

}  // namespace hg
