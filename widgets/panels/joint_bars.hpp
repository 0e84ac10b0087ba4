#pragma once
/// A small bar display of one guidance frame: per joint, the requested step (outline) and the
/// applied step (filled: green moved, red clamped at a limit, grey skipped on the axis).

#include <QWidget>
#include <vector>

#include "core/guidance/link_push_pull.hpp"

namespace hg {

class JointBars : public QWidget {
  Q_OBJECT

 public:
  explicit JointBars(QWidget* parent = nullptr);

  /// Shows a frame's report for a chain of `dof` joints named `names`.
  void setReport(const LinkPushPullReport& report, const QStringList& names);
  void clear();

  QSize sizeHint() const override { return {240, 90}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  struct Bar {
    double requested = 0.0, applied = 0.0;  ///< rad
    bool moved = false, clamped = false, skipped = false;
  };
  std::vector<Bar> m_bars;
  QStringList m_names;
};

}  // namespace hg
