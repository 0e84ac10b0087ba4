#include "widgets/panels/registration_results.hpp"

#include <QChart>
#include <QChartView>
#include <QFormLayout>
#include <QLabel>
#include <QLineSeries>
#include <QVBoxLayout>
#include <QValueAxis>
#include <algorithm>
#include <cmath>

#include "bridge/number_format.hpp"

namespace hg {
namespace {

/// A whole-number tick step that puts at most about eight ticks on 1..`iterations`.
double iterationStep(qsizetype iterations) {
  for (const double step : {1.0, 2.0, 5.0, 10.0, 20.0, 25.0, 50.0, 100.0})
    if (static_cast<double>(iterations - 1) / step <= 8.0) return step;
  return std::ceil(static_cast<double>(iterations - 1) / 800.0) * 100.0;
}

/// `value` and `limit` in the locale, with the digits that tell them apart.
std::pair<QString, QString> told(double value, double limit, int at_least) {
  const int decimals = decimalsToTell(value, limit, at_least);
  return {localNumber(value, decimals), localNumber(limit, decimals)};
}

QValueAxis* axis(QLineSeries* series, Qt::Orientation orientation) {
  for (QAbstractAxis* a : series->attachedAxes())
    if (a->orientation() == orientation) return qobject_cast<QValueAxis*>(a);
  return nullptr;
}

}  // namespace

QString gateReasonText(const RegistrationResult& r, const RegistrationSettings& s) {
  const QualityGate& gate = r.gate;
  if (gate.accepted) return {};
  if (gate.failed == "fitness") {
    const auto [value, limit] = told(r.fitness, s.min_fitness, 2);
    return RegistrationResults::tr("fitness %1 is below %2: the model does not match the scan")
        .arg(value, limit);
  }
  if (gate.failed == "rms") {
    const auto [value, limit] = told(r.rms_mm, s.max_rms_mm, 1);
    return RegistrationResults::tr("RMS %1 mm exceeds %2 mm").arg(value, limit);
  }
  if (gate.failed == "explained") {
    const auto [value, limit] = told(100.0 * r.explained, 100.0 * s.min_explained, 0);
    return RegistrationResults::tr(
               "only %1% of the scan near the robot lies on it (need %2%): misaligned")
        .arg(value, limit);
  }
  if (gate.failed == "ambiguity") {
    const auto [value, limit] = told(100.0 * r.ambiguity, 100.0 * s.max_ambiguity, 0);
    return RegistrationResults::tr("ambiguous: another pose fits %1% as well (limit %2%)")
        .arg(value, limit);
  }
  return QString::fromStdString(gate.reason);  // the run's own message (status)
}

QString secondViewText(const RegistrationResult& r) {
  if (r.advice.empty()) return {};
  const std::optional<RobotSide> side = sideToScan(r.side_coverage);
  if (!side) return QString::fromStdString(r.advice);
  switch (*side) {
    case RobotSide::Right:
      return RegistrationResults::tr(
          "the scan shows the robot's left side only: scan it from its right");
    case RobotSide::Left:
      return RegistrationResults::tr(
          "the scan shows the robot's right side only: scan it from its left");
    case RobotSide::Back:
      return RegistrationResults::tr(
          "the scan shows the robot's front only: scan it from its back");
    case RobotSide::Front:
      return RegistrationResults::tr(
          "the scan shows the robot's back only: scan it from its front");
  }
  return QString::fromStdString(r.advice);
}

RegistrationResults::RegistrationResults(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  auto* form = new QFormLayout;
  const std::pair<const char*, QString> rows[] = {{"rms", tr("RMS:")},
                                                  {"fitness", tr("Fitness:")},
                                                  {"overlap", tr("Overlap:")},
                                                  {"explained", tr("Explained:")},
                                                  {"ambiguity", tr("Ambiguity:")},
                                                  {"bound", tr("95 % bound:")},
                                                  {"time", tr("Time:")},
                                                  {"gate", tr("Quality gate:")},
                                                  {"advice", tr("Second view:")}};
  for (const auto& [name, text] : rows) {
    auto* value = new QLabel(this);
    value->setObjectName(name);
    value->setWordWrap(true);
    value->setTextInteractionFlags(Qt::TextSelectableByMouse);
    form->addRow(text, value);
  }
  layout->addLayout(form);
  m_series = new QLineSeries;
  m_series->setPointsVisible(true);
  auto* chart = new QChart;
  chart->addSeries(m_series);
  chart->legend()->hide();
  chart->setTitle(tr("Residual RMS per ICP iteration (final alignment)"));
  auto* x = new QValueAxis;
  x->setTitleText(tr("iteration"));
  x->setLabelFormat("%d");
  // Whole iterations only: ticks at 1, 1 + step, … (the default five ticks over 1..2 read
  // "1 1 1 1 2").
  x->setTickType(QValueAxis::TicksDynamic);
  x->setTickAnchor(1.0);
  x->setMinorTickCount(0);
  auto* y = new QValueAxis;
  y->setTitleText(tr("point-to-plane residual (mm)"));
  chart->addAxis(x, Qt::AlignBottom);
  chart->addAxis(y, Qt::AlignLeft);
  m_series->attachAxis(x);
  m_series->attachAxis(y);
  chart->setMargins(QMargins(2, 2, 2, 2));
  // The axis labels in the user's locale ("2,5" in German).
  chart->setLocalizeNumbers(true);
  m_chart = new QChartView(chart, this);
  m_chart->setRenderHint(QPainter::Antialiasing);
  m_chart->setMinimumHeight(160);
  m_chart->setFocusPolicy(Qt::NoFocus);
  layout->addWidget(m_chart);
  m_plot_note = new QLabel(this);
  m_plot_note->setObjectName("plot_note");
  m_plot_note->setWordWrap(true);
  layout->addWidget(m_plot_note);
  m_no_history =
      new QLabel(tr("The paper's pipeline (PCL's ICP) reports no residual per iteration."), this);
  m_no_history->setWordWrap(true);
  layout->addWidget(m_no_history);
  clear();
}

QLabel* RegistrationResults::label(const QString& name) const { return findChild<QLabel*>(name); }

QString RegistrationResults::metric(const QString& name) const {
  const QLabel* value = label(name);
  return value ? value->text() : QString();
}

QList<QPointF> RegistrationResults::plottedRms() const { return m_series->points(); }

double RegistrationResults::iterationAxisMin() const {
  return axis(m_series, Qt::Horizontal)->min();
}

double RegistrationResults::iterationAxisMax() const {
  return axis(m_series, Qt::Horizontal)->max();
}

double RegistrationResults::iterationTickInterval() const {
  return axis(m_series, Qt::Horizontal)->tickInterval();
}

void RegistrationResults::clear() {
  for (const char* name :
       {"rms", "fitness", "overlap", "explained", "ambiguity", "bound", "time", "gate", "advice"})
    label(name)->setText(tr("—"));
  m_series->clear();
  m_chart->setVisible(false);
  m_plot_note->setVisible(false);
  m_no_history->setVisible(false);
}

void RegistrationResults::show(const RegistrationResult& r, const RegistrationSettings& settings) {
  label("rms")->setText(tr("%1 mm").arg(localNumber(r.rms_mm, 2)));
  label("fitness")->setText(localNumber(r.fitness, 3));
  label("overlap")->setText(localNumber(r.overlap, 3));
  label("explained")->setText(localNumber(r.explained, 3));
  label("ambiguity")
      ->setText(std::isnan(r.ambiguity) ? tr("not measured by this method")
                                        : localNumber(r.ambiguity, 3));
  label("bound")->setText(r.bound_mm > 0.0
                              ? tr("%1 mm, %2° (the collision stop against the scan adds it)")
                                    .arg(localNumber(r.bound_mm, 1), localNumber(r.bound_deg, 2))
                              : tr("none from this method"));
  label("time")->setText(tr("%1 ms, %2 hypotheses, %3 iterations")
                             .arg(localNumber(r.total_ms, 0))
                             .arg(r.hypotheses)
                             .arg(r.iterations));
  label("gate")->setText(r.gate.accepted ? tr("passed")
                                         : tr("failed: %1").arg(gateReasonText(r, settings)));
  label("advice")->setText(r.advice.empty() ? tr("not needed") : secondViewText(r));
  // The series holds the final alignment's own residual (point to plane, over the pairs it
  // kept), not the closest-point RMS above, and only the iterations of that last stage.
  QList<QPointF> points;
  double top = 0.0;
  for (std::size_t i = 0; i < r.residual_history_mm.size(); ++i) {
    points.append(QPointF(static_cast<double>(i + 1), r.residual_history_mm[i]));
    top = std::max(top, r.residual_history_mm[i]);
  }
  m_series->replace(points);
  if (QValueAxis* x = axis(m_series, Qt::Horizontal)) {
    x->setRange(1.0, static_cast<double>(std::max<qsizetype>(2, points.size())));
    x->setTickInterval(iterationStep(std::max<qsizetype>(2, points.size())));
  }
  if (QValueAxis* y = axis(m_series, Qt::Vertical)) {
    y->setRange(0.0, top > 0.0 ? top * 1.1 : 1.0);
    y->applyNiceNumbers();
  }
  m_plot_note->setText(
      tr("The %1 iterations of the final alignment, as its point-to-plane residual. The RMS "
         "above is the closest-point distance over the inliers; its iteration count includes "
         "the search's refinements.")
          .arg(points.size()));
  m_chart->setVisible(!points.isEmpty());
  m_plot_note->setVisible(!points.isEmpty());
  m_no_history->setVisible(points.isEmpty());
}

}  // namespace hg
