#pragma once
/// One joint of a trajectory over time, commanded against measured (Qt Charts), like the
/// paper's Fig. (right), with a cursor at the replay or scrubber time. Long trajectories are
/// decimated to a min/max envelope per time bucket (decimateMinMax), so 100,000 waypoints plot
/// as a few thousand points without losing a peak.

#include <QPointF>
#include <QWidget>
#include <vector>

#include "core/trajectory/trajectory.hpp"

class QChart;
class QChartView;
class QComboBox;
class QLineSeries;
class QValueAxis;

namespace hg {

/// The points (x[i], y[i]) reduced to at most 2·buckets: per equal-width x bucket its first,
/// minimum, maximum and last point collapse to the minimum and the maximum, in x order. Inputs
/// with at most 2·buckets points come back unchanged.
QList<QPointF> decimateMinMax(const std::vector<double>& x, const std::vector<double>& y,
                              int buckets);

class JointPlot : public QWidget {
  Q_OBJECT

 public:
  explicit JointPlot(QWidget* parent = nullptr);
  /// Plots `trajectory` (copied as series; nothing kept). Null: empty.
  void setTrajectory(const Trajectory* trajectory);
  /// The joint shown (0-based).
  void setJoint(int joint);
  int joint() const;
  /// The cursor at trajectory time t_s.
  void setCursor(double t_s);
  /// The series as plotted (tests): commanded, measured (degrees over seconds).
  QList<QPointF> commanded() const;
  QList<QPointF> measured() const;

  static constexpr int kBuckets = 1000;

 private:
  void replot();

  const Trajectory* m_trajectory = nullptr;
  QComboBox* m_joint = nullptr;
  QChart* m_chart = nullptr;
  QChartView* m_view = nullptr;
  QLineSeries* m_commanded = nullptr;
  QLineSeries* m_measured = nullptr;
  QLineSeries* m_cursor = nullptr;
  QValueAxis* m_x = nullptr;
  QValueAxis* m_y = nullptr;
  double m_low = 0.0, m_high = 1.0;
};

}  // namespace hg
