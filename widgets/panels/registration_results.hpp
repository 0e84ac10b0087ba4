#pragma once
/// The readout of one registration result: RMS (mm), fitness, overlap, explained share, the
/// ambiguity between hypotheses, the 95 % error bound, the time, the gate's verdict, the second
/// view a one-sided scan needs, and a plot of the ICP's point-to-plane residual per iteration of
/// the final alignment (Qt Charts). Numbers are in the user's locale (bridge/number_format.hpp).

#include <QWidget>

#include "core/registration/robot_registration.hpp"

class QChartView;
class QLabel;
class QLineSeries;

namespace hg {

/// The second view a rejected `result` asks for (RegistrationResult::advice), in the interface
/// language; empty when it asks for none.
QString secondViewText(const RegistrationResult& result);

/// Why the gate failed `result`, in the interface language, with enough digits to tell each
/// value from its limit in `settings` ("fitness 0.297 is below 0.300"); empty when it passed.
QString gateReasonText(const RegistrationResult& result, const RegistrationSettings& settings);

class RegistrationResults : public QWidget {
  Q_OBJECT

 public:
  explicit RegistrationResults(QWidget* parent = nullptr);
  /// Shows `result` (a finished run: status Ok), judged against `settings`.
  void show(const RegistrationResult& result, const RegistrationSettings& settings = {});
  void clear();
  /// The points plotted: (iteration, RMS in mm).
  QList<QPointF> plottedRms() const;
  /// The iteration axis' range and tick interval, as shown.
  double iterationAxisMin() const;
  double iterationAxisMax() const;
  double iterationTickInterval() const;
  /// The text of one metric row ("rms", "fitness", "overlap", "explained", "ambiguity", "bound",
  /// "time", "gate", "advice") or of the note under the plot ("plot_note").
  QString metric(const QString& name) const;

 private:
  QLabel* label(const QString& name) const;

  QChartView* m_chart = nullptr;
  QLineSeries* m_series = nullptr;
  QLabel* m_plot_note = nullptr;
  QLabel* m_no_history = nullptr;
};

}  // namespace hg
