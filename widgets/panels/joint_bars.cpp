#include "widgets/panels/joint_bars.hpp"

#include <QPainter>
#include <algorithm>
#include <cmath>

namespace hg {

JointBars::JointBars(QWidget* parent) : QWidget(parent) {
  setMinimumHeight(70);
  setToolTip(
      tr("Last guidance frame per joint: outline = requested step, fill = applied step "
         "(green moved, red clamped at a limit, grey skipped: hand on the axis)"));
}

void JointBars::setReport(const LinkPushPullReport& report, const QStringList& names) {
  m_names = names;
  m_bars.assign(names.size(), Bar{});
  for (int i = 0; i < report.steps; ++i) {
    const JointStep& step = report.joints[i];
    if (step.joint < 0 || step.joint >= static_cast<int>(m_bars.size())) continue;
    Bar& bar = m_bars[step.joint];
    bar.requested = step.requested_rad;
    bar.applied = step.applied_rad;
    bar.clamped = step.clamped;
    bar.skipped = step.skipped_on_axis;
    bar.moved = step.applied_rad != 0.0;
  }
  update();
}

void JointBars::clear() {
  for (Bar& bar : m_bars) bar = Bar{};
  update();
}

void JointBars::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  const QRectF area = rect().adjusted(4, 4, -4, -18);
  p.fillRect(rect(), palette().base());
  const int n = std::max<int>(1, static_cast<int>(m_bars.size()));
  double scale = 1e-6;
  for (const Bar& bar : m_bars)
    scale = std::max({scale, std::abs(bar.requested), std::abs(bar.applied)});
  const double mid = area.center().y();
  p.setPen(palette().color(QPalette::Mid));
  p.drawLine(QPointF(area.left(), mid), QPointF(area.right(), mid));
  const double slot = area.width() / n;
  for (int i = 0; i < static_cast<int>(m_bars.size()); ++i) {
    const Bar& bar = m_bars[i];
    const double x = area.left() + slot * i + slot * 0.2, w = slot * 0.6;
    auto span = [&](double value) {
      const double h = value / scale * area.height() / 2;
      return QRectF(x, h > 0 ? mid - h : mid, w, std::abs(h));
    };
    const QColor fill = bar.clamped ? QColor(220, 70, 60)
                        : bar.moved ? QColor(80, 190, 90)
                                    : QColor(140, 140, 140);
    p.fillRect(span(bar.applied), fill);
    p.setPen(QPen(palette().color(QPalette::Text), 1, Qt::DashLine));
    p.drawRect(span(bar.requested));
    if (bar.skipped) p.fillRect(QRectF(x, mid - 2, w, 4), QColor(140, 140, 140));
    p.setPen(palette().color(QPalette::Text));
    const QString label = i < m_names.size() ? m_names[i] : QString::number(i + 1);
    p.drawText(QRectF(area.left() + slot * i, area.bottom() + 2, slot, 14), Qt::AlignCenter, label);
  }
}

}  // namespace hg
