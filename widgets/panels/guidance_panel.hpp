#pragma once
/// The Guidance panel: mode (link push/pull or end-effector drag), gain K, zone factor, hand
/// filter settings, the TCP speed cap, per-frame feedback (which joints moved, which were
/// clamped) as a small bar display, and the live TCP speed and joint plot (LiveMotionView).

#include <QWidget>

#include "core/guidance/guidance_engine.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;

namespace hg {

class JointBars;
class LiveMotionView;
class SessionController;

class GuidancePanel : public QWidget {
  Q_OBJECT

 public:
  explicit GuidancePanel(SessionController& controller, QWidget* parent = nullptr);

  QComboBox* modeBox() const { return m_mode; }
  QDoubleSpinBox* gainBox() const { return m_gain; }
  QDoubleSpinBox* tcpCapBox() const { return m_tcp_cap; }
  /// The feedback line under the bars ("Held link_3: moved A3, A2 …").
  QString feedbackText() const;
  /// The live TCP speed and joint plot.
  LiveMotionView* live() const { return m_live; }

 private:
  void showSettings();
  void applyFilter();
  void showFrame(const GuidanceOutput& output);
  void showDrag(const EndEffectorDragResult& result);

  SessionController& m_controller;
  QComboBox* m_mode = nullptr;
  QDoubleSpinBox* m_gain = nullptr;
  QDoubleSpinBox* m_zone = nullptr;
  QCheckBox* m_one_euro = nullptr;
  QDoubleSpinBox* m_min_cutoff = nullptr;
  QDoubleSpinBox* m_beta = nullptr;
  QDoubleSpinBox* m_deadband = nullptr;
  QDoubleSpinBox* m_max_jump = nullptr;
  QDoubleSpinBox* m_tcp_cap = nullptr;
  JointBars* m_bars = nullptr;
  QLabel* m_feedback = nullptr;
  LiveMotionView* m_live = nullptr;
};

}  // namespace hg
