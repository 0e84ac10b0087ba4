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

namespace hg {

RegistrationResults::RegistrationResults(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  auto* form = new QFormLayout;
  const std::pair<const char*, QString> rows[] = {{"rms", tr("RMS:")},
                                                  {"fitness", tr("Fitness:")},
                                                  {"overlap", tr("Overlap:")},
                                                  {"explained", tr("Explained:")},
                                                  {"ambiguity", tr("Ambiguity:")},
                                                  {"time", tr("Time:")},
                                                  {"gate", tr("Quality gate:")}};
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
  auto* y = new QValueAxis;
  y->setTitleText(tr("RMS (mm)"));
  chart->addAxis(x, Qt::AlignBottom);
  chart->addAxis(y, Qt::AlignLeft);
  m_series->attachAxis(x);
  m_series->attachAxis(y);
  chart->setMargins(QMargins(2, 2, 2, 2));
  m_chart = new QChartView(chart, this);
  m_chart->setRenderHint(QPainter::Antialiasing);
  m_chart->setMinimumHeight(160);
  layout->addWidget(m_chart);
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

void RegistrationResults::clear() {
  for (const char* name : {"rms", "fitness", "overlap", "explained", "ambiguity", "time", "gate"})
    label(name)->setText(tr("—"));
  m_series->clear();
  m_chart->setVisible(false);
  m_no_history->setVisible(false);
}

void RegistrationResults::show(const RegistrationResult& r) {
  label("rms")->setText(tr("%1 mm").arg(r.rms_mm, 0, 'f', 2));
  label("fitness")->setText(QString::number(r.fitness, 'f', 3));
  label("overlap")->setText(QString::number(r.overlap, 'f', 3));
  label("explained")->setText(QString::number(r.explained, 'f', 3));
  label("ambiguity")
      ->setText(std::isnan(r.ambiguity) ? tr("not measured by this method")
                                        : QString::number(r.ambiguity, 'f', 3));
  label("time")->setText(tr("%1 ms, %2 hypotheses, %3 iterations")
                             .arg(r.total_ms, 0, 'f', 0)
                             .arg(r.hypotheses)
                             .arg(r.iterations));
  label("gate")->setText(
      r.gate.accepted ? tr("passed") : tr("failed: %1").arg(QString::fromStdString(r.gate.reason)));
  QList<QPointF> points;
  double top = 0.0;
  for (std::size_t i = 0; i < r.residual_history_mm.size(); ++i) {
    points.append(QPointF(static_cast<double>(i + 1), r.residual_history_mm[i]));
    top = std::max(top, r.residual_history_mm[i]);
  }
  m_series->replace(points);
  const auto axes = m_series->attachedAxes();
  if (axes.size() == 2) {
    axes[0]->setRange(1, std::max<qsizetype>(2, points.size()));
    axes[1]->setRange(0.0, top > 0.0 ? top * 1.1 : 1.0);
  }
  m_chart->setVisible(!points.isEmpty());
  m_no_history->setVisible(points.isEmpty());
}

}  // namespace hg
