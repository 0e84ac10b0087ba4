#include "widgets/panels/joint_plot.hpp"

#include <QChart>
#include <QChartView>
#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineSeries>
#include <QVBoxLayout>
#include <QValueAxis>
#include <algorithm>
#include <limits>

namespace hg {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

}  // namespace

QList<QPointF> decimateMinMax(const std::vector<double>& x, const std::vector<double>& y,
                              int buckets) {
  QList<QPointF> out;
  const std::size_t n = std::min(x.size(), y.size());
  if (n <= static_cast<std::size_t>(2 * buckets) || buckets < 1) {
    out.reserve(static_cast<qsizetype>(n));
    for (std::size_t i = 0; i < n; ++i) out.append(QPointF(x[i], y[i]));
    return out;
  }
  out.reserve(2 * buckets);
  const double x0 = x.front(), width = (x.back() - x.front()) / buckets;
  std::size_t i = 0;
  for (int b = 0; b < buckets && i < n; ++b) {
    const double end =
        b + 1 == buckets ? std::numeric_limits<double>::infinity() : x0 + width * (b + 1);
    std::size_t low = i, high = i;
    for (; i < n && x[i] < end; ++i) {
      if (y[i] < y[low]) low = i;
      if (y[i] > y[high]) high = i;
    }
    if (i == low && i == high) continue;  // an empty bucket
    const std::size_t first = std::min(low, high), second = std::max(low, high);
    out.append(QPointF(x[first], y[first]));
    if (second != first) out.append(QPointF(x[second], y[second]));
  }
  return out;
}

JointPlot::JointPlot(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  auto* row = new QHBoxLayout;
  row->addWidget(new QLabel(tr("Joint:"), this));
  m_joint = new QComboBox(this);
  row->addWidget(m_joint, 1);
  layout->addLayout(row);
  m_commanded = new QLineSeries;
  m_commanded->setName(tr("commanded"));
  m_measured = new QLineSeries;
  m_measured->setName(tr("measured"));
  m_cursor = new QLineSeries;
  m_cursor->setName(tr("now"));
  m_chart = new QChart;
  for (QLineSeries* s : {m_commanded, m_measured, m_cursor}) {
    s->setUseOpenGL(false);
    m_chart->addSeries(s);
  }
  m_x = new QValueAxis;
  m_x->setTitleText(tr("t (s)"));
  m_y = new QValueAxis;
  m_y->setTitleText(tr("angle (°)"));
  m_chart->addAxis(m_x, Qt::AlignBottom);
  m_chart->addAxis(m_y, Qt::AlignLeft);
  for (QLineSeries* s : {m_commanded, m_measured, m_cursor}) {
    s->attachAxis(m_x);
    s->attachAxis(m_y);
  }
  m_chart->setMargins(QMargins(2, 2, 2, 2));
  m_view = new QChartView(m_chart, this);
  m_view->setMinimumHeight(180);
  layout->addWidget(m_view, 1);
  connect(m_joint, &QComboBox::currentIndexChanged, this, [this] { replot(); });
}

void JointPlot::setTrajectory(const Trajectory* trajectory) {
  m_trajectory = trajectory;
  const int keep = m_joint->currentIndex();
  {
    const QSignalBlocker block(m_joint);
    m_joint->clear();
    if (trajectory)
      for (const std::string& name : trajectory->metadata.joint_names)
        m_joint->addItem(QString::fromStdString(name));
    if (keep >= 0 && keep < m_joint->count()) m_joint->setCurrentIndex(keep);
  }
  replot();
}

void JointPlot::setJoint(int joint) { m_joint->setCurrentIndex(joint); }
int JointPlot::joint() const { return m_joint->currentIndex(); }
QList<QPointF> JointPlot::commanded() const { return m_commanded->points(); }
QList<QPointF> JointPlot::measured() const { return m_measured->points(); }

void JointPlot::replot() {
  const int j = m_joint->currentIndex();
  if (!m_trajectory || m_trajectory->empty() || j < 0) {
    m_commanded->clear();
    m_measured->clear();
    m_cursor->clear();
    return;
  }
  const auto& waypoints = m_trajectory->waypoints;
  std::vector<double> t, q, measured_t, measured;
  t.reserve(waypoints.size());
  q.reserve(waypoints.size());
  for (const Waypoint& w : waypoints) {
    t.push_back(w.t_s);
    q.push_back(w.q[j] / kDeg);
    if (w.measured.size() > j) {
      measured_t.push_back(w.t_s);
      measured.push_back(w.measured[j] / kDeg);
    }
  }
  m_commanded->replace(decimateMinMax(t, q, kBuckets));
  m_measured->replace(decimateMinMax(measured_t, measured, kBuckets));
  const auto [low, high] = std::minmax_element(q.begin(), q.end());
  double lo = *low, hi = *high;
  for (double m : measured) lo = std::min(lo, m), hi = std::max(hi, m);
  const double pad = std::max(1.0, 0.05 * (hi - lo));
  m_low = lo - pad;
  m_high = hi + pad;
  m_x->setRange(t.front(), std::max(t.back(), t.front() + 1e-3));
  m_y->setRange(m_low, m_high);
}

void JointPlot::setCursor(double t_s) {
  if (!m_trajectory || m_trajectory->empty()) return;
  const double t = m_trajectory->waypoints.front().t_s + t_s;
  m_cursor->replace(QList<QPointF>{QPointF(t, m_low), QPointF(t, m_high)});
}

}  // namespace hg
