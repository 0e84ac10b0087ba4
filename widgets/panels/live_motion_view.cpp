#include "widgets/panels/live_motion_view.hpp"

#include <QChart>
#include <QChartView>
#include <QFormLayout>
#include <QLabel>
#include <QLineSeries>
#include <QProgressBar>
#include <QVBoxLayout>
#include <QValueAxis>
#include <algorithm>

#include "bridge/number_format.hpp"
#include "bridge/session_controller.hpp"
#include "core/session/session.hpp"

namespace hg {
namespace {

constexpr double kPlotIntervalS = 0.1;  ///< at most 10 redraws a second
constexpr double kNearCap = 0.95;       ///< the bar turns red from here

}  // namespace

LiveMotionView::LiveMotionView(SessionController& controller, QWidget* parent)
    : QWidget(parent), m_controller(controller) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  auto* form = new QFormLayout;
  m_speed = new QProgressBar(this);
  m_speed->setObjectName("live_tcp_speed");
  m_speed->setTextVisible(false);
  m_speed->setMaximumHeight(m_speed->fontMetrics().height());
  m_speed_text = new QLabel(this);
  m_speed_text->setObjectName("live_tcp_speed_text");
  auto* speed_row = new QVBoxLayout;
  speed_row->addWidget(m_speed);
  speed_row->addWidget(m_speed_text);
  form->addRow(tr("TCP speed:"), speed_row);
  layout->addLayout(form);

  m_chart = new QChart;
  m_chart->legend()->setAlignment(Qt::AlignRight);
  m_chart->setMargins(QMargins(2, 2, 2, 2));
  m_x = new QValueAxis;
  m_x->setRange(-kWindowS, 0.0);
  m_x->setTitleText(tr("s"));
  m_x->setLabelFormat("%.0f");
  m_y = new QValueAxis;
  m_y->setRange(0.0, 100.0);
  m_y->setTitleText(tr("% of range"));
  m_y->setLabelFormat("%.0f");
  m_chart->addAxis(m_x, Qt::AlignBottom);
  m_chart->addAxis(m_y, Qt::AlignLeft);
  m_view = new QChartView(m_chart, this);
  m_view->setObjectName("live_joint_plot");
  m_view->setMinimumHeight(140);
  m_view->setToolTip(
      tr("The last 10 s of each joint's measured angle, from its lower (0 %) to its upper "
         "limit (100 %)"));
  layout->addWidget(m_view, 1);

  connect(&controller, &SessionController::modelChanged, this, &LiveMotionView::rebuildSeries);
  connect(&controller, &SessionController::stateUpdated, this, &LiveMotionView::sample);
  rebuildSeries();
}

QString LiveMotionView::speedText() const { return m_speed_text->text(); }

QList<QPointF> LiveMotionView::jointSeries(int joint) const {
  if (joint < 0 || joint >= static_cast<int>(m_series.size())) return {};
  return m_series[joint]->points();
}

void LiveMotionView::rebuildSeries() {
  for (QLineSeries* series : m_series) {
    m_chart->removeSeries(series);
    delete series;
  }
  m_series.clear();
  m_samples.clear();
  const Session* session = m_controller.session();
  if (!session) return;
  for (const std::string& name : session->robot().kinematics().joint_names) {
    auto* series = new QLineSeries;
    series->setName(QString::fromStdString(name));
    m_chart->addSeries(series);
    series->attachAxis(m_x);
    series->attachAxis(m_y);
    m_series.push_back(series);
  }
}

void LiveMotionView::sample() {
  const Session* session = m_controller.session();
  if (!session) return;
  const double speed_mm_s = m_controller.measuredTcpSpeed() * 1000.0;
  const double cap_mm_s = m_controller.robot().tcpSpeedCap() * 1000.0;
  const bool capped = cap_mm_s > 0.0;
  m_speed->setRange(0, capped ? static_cast<int>(std::lround(cap_mm_s)) : 1000);
  m_speed->setValue(std::clamp(static_cast<int>(std::lround(speed_mm_s)), 0, m_speed->maximum()));
  const bool near_cap = capped && speed_mm_s >= kNearCap * cap_mm_s;
  m_speed->setStyleSheet(near_cap ? "QProgressBar::chunk { background: #e53935; }" : QString());
  m_speed_text->setText(
      capped ? tr("%1 mm/s of %2 mm/s").arg(localNumber(speed_mm_s, 0), localNumber(cap_mm_s, 0))
             : tr("%1 mm/s (no cap)").arg(localNumber(speed_mm_s, 0)));

  const double now = sessionNow_s(*session);
  if (!m_samples.empty() && now < m_samples.back().t_s) m_samples.clear();  // a new clock
  m_samples.push_back({now, m_controller.measuredJoints()});
  while (!m_samples.empty() && m_samples.front().t_s < now - kWindowS) m_samples.pop_front();
  if (now - m_plotted_s >= kPlotIntervalS || now < m_plotted_s) replot();
}

void LiveMotionView::replot() {
  const Session* session = m_controller.session();
  if (!session || m_samples.empty()) return;
  m_plotted_s = m_samples.back().t_s;
  const KinematicModel& kin = session->robot().kinematics();
  const double now = m_samples.back().t_s;
  for (std::size_t j = 0; j < m_series.size(); ++j) {
    const double low = kin.lower[static_cast<int>(j)], high = kin.upper[static_cast<int>(j)];
    const double range = high > low ? high - low : 1.0;
    QList<QPointF> points;
    points.reserve(static_cast<qsizetype>(m_samples.size()));
    for (const Sample& s : m_samples)
      if (static_cast<int>(j) < s.q.size())
        points.append(QPointF(s.t_s - now, 100.0 * (s.q[static_cast<int>(j)] - low) / range));
    m_series[j]->replace(points);
  }
}

}  // namespace hg
