#include "widgets/panels/latency_meter.hpp"
#include "bridge/number_format.hpp"

#include <QPainter>
#include <algorithm>

namespace hg {

LatencyMeter::LatencyMeter(QWidget* parent) : QWidget(parent) {
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
}

void LatencyMeter::setStatistics(const LinkStatistics& statistics, double deadline_us,
                                 double time_s) {
  m_stats = statistics;
  m_deadline_us = deadline_us > 0 ? deadline_us : 4000;
  if (m_mark_time_s < 0 || statistics.late_answers < m_late_at_mark) {
    m_mark_time_s = time_s;
    m_late_at_mark = statistics.late_answers;
  } else if (time_s - m_mark_time_s >= 1.0) {
    m_late_last_second = statistics.late_answers - m_late_at_mark;
    m_late_at_mark = statistics.late_answers;
    m_mark_time_s = time_s;
  }
  setToolTip(summary());
  QWidget::update();
}

void LatencyMeter::reset() {
  m_stats = {};
  m_mark_time_s = -1;
  m_late_at_mark = 0;
  m_late_last_second = 0;
  QWidget::update();
}

QString LatencyMeter::summary() const {
  return tr("answer latency p50 %1 µs, p99 %2 µs, max %3 µs of %4 µs; late answers %5 of %8 "
            "tolerated (%6 in the last second), controller delay %7")
      .arg(localNumber(m_stats.latency_p50_us, 0))
      .arg(localNumber(m_stats.latency_p99_us, 0))
      .arg(localNumber(m_stats.latency_max_us, 0))
      .arg(localNumber(m_deadline_us, 0))
      .arg(m_stats.late_answers)
      .arg(m_late_last_second)
      .arg(m_stats.controller_delay)
      .arg(m_late_limit);
}

QSize LatencyMeter::sizeHint() const { return {240, 22}; }

void LatencyMeter::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  const QRectF bar = QRectF(rect()).adjusted(1, 4, -1, -4);
  painter.fillRect(bar, palette().base());
  const auto x = [&](double us) {
    return bar.left() + bar.width() * std::clamp(us / m_deadline_us, 0.0, 1.0);
  };
  // Green up to the median, amber up to p99, red when p99 reaches the deadline.
  const bool late = m_stats.latency_p99_us >= m_deadline_us || m_late_last_second > 0 ||
                    m_stats.late_answers * 2 >= static_cast<std::uint64_t>(m_late_limit);
  painter.fillRect(QRectF(bar.topLeft(), QPointF(x(m_stats.latency_p50_us), bar.bottom())),
                   QColor(76, 175, 80));
  painter.fillRect(QRectF(QPointF(x(m_stats.latency_p50_us), bar.top()),
                          QPointF(x(m_stats.latency_p99_us), bar.bottom())),
                   late ? QColor(229, 57, 53) : QColor(255, 179, 0));
  painter.setPen(QPen(palette().text().color(), 2));
  painter.drawLine(QPointF(x(m_stats.latency_max_us), bar.top() - 3),
                   QPointF(x(m_stats.latency_max_us), bar.bottom() + 3));
  painter.setPen(palette().mid().color());
  painter.drawRect(bar);
}

}  // namespace hg
