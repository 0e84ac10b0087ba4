#pragma once
/// The panels' numeric fields: one way to make a QDoubleSpinBox.

class QDoubleSpinBox;
class QString;
class QWidget;

namespace hg {

/// A spin box over [lo, hi] with the step, the decimals and a unit suffix; it reports a value
/// when editing ends (no keyboard tracking).
QDoubleSpinBox* makeSpinBox(QWidget* parent, double lo, double hi, double step, int decimals,
                            const QString& suffix);

}  // namespace hg
