#pragma once
/// The readout of one registration result: RMS (mm), fitness, overlap, explained share, the
/// ambiguity between hypotheses, the time, the gate's verdict, and a plot of the residual RMS
/// per iteration of the final alignment (Qt Charts).

#include <QWidget>

#include "core/registration/robot_registration.hpp"

class QChartView;
class QLabel;
class QLineSeries;

namespace hg {

class RegistrationResults : public QWidget {
  Q_OBJECT

 public:
  explicit RegistrationResults(QWidget* parent = nullptr);
  /// Shows `result` (a finished run: status Ok).
  void show(const RegistrationResult& result);
  void clear();
  /// The points plotted: (iteration, RMS in mm).
  QList<QPointF> plottedRms() const;
  /// The text of one metric row ("rms", "fitness", "overlap", "explained", "ambiguity", "gate").
  QString metric(const QString& name) const;

 private:
  QLabel* label(const QString& name) const;

  QChartView* m_chart = nullptr;
  QLineSeries* m_series = nullptr;
  QLabel* m_no_history = nullptr;
};

}  // namespace hg
