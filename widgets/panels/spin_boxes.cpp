#include "widgets/panels/spin_boxes.hpp"

#include <QDoubleSpinBox>

namespace hg {

QDoubleSpinBox* makeSpinBox(QWidget* parent, double lo, double hi, double step, int decimals,
                            const QString& suffix) {
  auto* box = new QDoubleSpinBox(parent);
  box->setRange(lo, hi);
  box->setSingleStep(step);
  box->setDecimals(decimals);
  box->setSuffix(suffix);
  box->setKeyboardTracking(false);
  return box;
}

}  // namespace hg
