#pragma once
/// A live meter of the robot link's answer latency against the controller's deadline (the RSI
/// cycle: an answer later than that is a late packet, which the controller counts and, past its
/// limit, stops on): a bar from 0 to the deadline with the median, the 99th percentile and the
/// maximum marked, and the late answers counted since connect and in the last second against
/// the number of late packets the controller tolerates before it stops RSI.

#include <QWidget>
#include <cstdint>

#include "core/link/robot_link.hpp"

namespace hg {

class LatencyMeter : public QWidget {
  Q_OBJECT

 public:
  explicit LatencyMeter(QWidget* parent = nullptr);

  /// New statistics at `time_s` (any monotonic clock) against `deadline_us`.
  void setStatistics(const LinkStatistics& statistics, double deadline_us, double time_s);
  /// The controller's late-packet limit (KUKA RSI's tolerated late answers).
  void setLateLimit(int limit) { m_late_limit = limit; }
  int lateLimit() const { return m_late_limit; }
  /// Forgets the last second's late answers (a new link).
  void reset();

  /// What the meter shows, as text (also its tooltip).
  QString summary() const;
  /// Late answers in the last second (the difference of the counters over ≥ 1 s).
  std::uint64_t lateLastSecond() const { return m_late_last_second; }

  QSize sizeHint() const override;

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  LinkStatistics m_stats;
  double m_deadline_us = 4000;
  int m_late_limit = 100;
  std::uint64_t m_late_at_mark = 0;
  double m_mark_time_s = -1;
  std::uint64_t m_late_last_second = 0;
};

}  // namespace hg
