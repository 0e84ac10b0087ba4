#pragma once
/// What the robot does while it is guided, live: its TCP speed against the cap (a bar that turns
/// red within 5 % of it) and the last 10 s of every joint's measured angle, as percent of the
/// joint's range, so that a joint running into its limit shows (Qt Charts). Fed from the
/// controller's state updates; the chart redraws at most 10 times a second of session time.

#include <QWidget>
#include <deque>
#include <vector>

#include "core/motion/joint_vector.hpp"

class QChart;
class QChartView;
class QLabel;
class QLineSeries;
class QProgressBar;
class QValueAxis;

namespace hg {

class SessionController;

class LiveMotionView : public QWidget {
  Q_OBJECT

 public:
  explicit LiveMotionView(SessionController& controller, QWidget* parent = nullptr);

  /// "132 mm/s of 250 mm/s" (tests read it).
  QString speedText() const;
  /// The plotted series of joint `joint` (seconds before now, percent of its range).
  QList<QPointF> jointSeries(int joint) const;

  static constexpr double kWindowS = 10.0;

 private:
  struct Sample {
    double t_s;
    JointVector q;
  };
  void rebuildSeries();
  void sample();
  void replot();

  SessionController& m_controller;
  QProgressBar* m_speed = nullptr;
  QLabel* m_speed_text = nullptr;
  QChart* m_chart = nullptr;
  QChartView* m_view = nullptr;
  QValueAxis* m_x = nullptr;
  QValueAxis* m_y = nullptr;
  std::vector<QLineSeries*> m_series;
  std::deque<Sample> m_samples;
  double m_plotted_s = -1e300;  ///< session time of the last redraw
};

}  // namespace hg
