#include "widgets/panels/trajectory_replay_bar.hpp"

#include <QGridLayout>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSlider>
#include <QSpinBox>
#include <algorithm>
#include <cmath>

#include "bridge/replay_controller.hpp"
#include "bridge/trajectory_document.hpp"

namespace hg {

TrajectoryReplayBar::TrajectoryReplayBar(ReplayController& replay, QWidget* parent)
    : QWidget(parent), m_replay(replay) {
  auto* layout = new QGridLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  m_scrubber = new QSlider(Qt::Horizontal, this);
  m_scrubber->setRange(0, kScrubSteps);
  m_scrubber->setToolTip(tr("Timeline: preview a time, or move the paused robot there"));
  m_play = new QPushButton(tr("Play"), this);
  m_play->setToolTip(tr("Move slowly to the first waypoint, then play after your confirmation"));
  m_confirm = new QPushButton(tr("Confirm Start"), this);
  m_confirm->setToolTip(tr("The robot is at the first waypoint: play the trajectory from here"));
  m_pause = new QPushButton(tr("Pause"), this);
  m_back = new QPushButton(tr("◀ Step"), this);
  m_back->setToolTip(tr("Paused: move to the previous waypoint"));
  m_forward = new QPushButton(tr("Step ▶"), this);
  m_forward->setToolTip(tr("Paused: move to the next waypoint"));
  m_stop = new QPushButton(tr("Stop"), this);
  m_speed = new QSpinBox(this);
  m_speed->setRange(1, 100);
  m_speed->setValue(100);
  m_speed->setSuffix(tr(" %"));
  m_speed->setToolTip(tr("Speed override: the share of the trajectory's own speed"));
  m_state = new QLabel(this);
  m_state->setWordWrap(true);
  // Two columns under the timeline, so the bar fits a 1366 × 768 screen's dock.
  layout->addWidget(m_scrubber, 0, 0, 1, 2);
  int cell = 0;
  for (QWidget* w : std::initializer_list<QWidget*>{m_play, m_pause, m_confirm, m_stop, m_back,
                                                    m_forward, m_speed}) {
    layout->addWidget(w, 1 + cell / 2, cell % 2);
    ++cell;
  }
  layout->addWidget(m_state, 1 + (cell + 1) / 2, 0, 1, 2);
  m_scrubber->setObjectName("replay_timeline");
  m_play->setObjectName("replay_play");
  m_confirm->setObjectName("replay_confirm");
  m_pause->setObjectName("replay_pause");
  m_back->setObjectName("replay_step_back");
  m_forward->setObjectName("replay_step_forward");
  m_stop->setObjectName("replay_stop");
  m_speed->setObjectName("replay_speed");
  m_state->setObjectName("replay_state");

  connect(m_play, &QPushButton::clicked, this, [this] { play(); });
  connect(m_confirm, &QPushButton::clicked, this, [this] { m_replay.confirmStart(); });
  connect(m_pause, &QPushButton::clicked, this, [this] { m_replay.pause(); });
  connect(m_back, &QPushButton::clicked, this, [this] { m_replay.step(-1); });
  connect(m_forward, &QPushButton::clicked, this, [this] { m_replay.step(+1); });
  connect(m_stop, &QPushButton::clicked, this, [this] { m_replay.stop(); });
  connect(m_speed, &QSpinBox::valueChanged, this,
          [this](int percent) { m_replay.setSpeedOverride(percent / 100.0); });
  connect(m_scrubber, &QSlider::valueChanged, this, [this] {
    if (m_following) return;
    const double t = scrubTime();
    const ReplayState state = m_replay.state();
    if (state == ReplayState::Paused || state == ReplayState::Stepping) m_replay.scrub(t);
    emit timeChanged(t);
    emit scrubbed(t);
  });
  connect(&m_replay, &ReplayController::stateChanged, this, &TrajectoryReplayBar::showState);
  connect(&m_replay, &ReplayController::timeChanged, this, [this](double t_s) {
    m_following = true;
    setScrubTime(t_s);
    m_following = false;
    emit timeChanged(t_s);
  });
  showState();
}

void TrajectoryReplayBar::setDocument(TrajectoryDocument* document) {
  m_document = document;
  showState();
}

double TrajectoryReplayBar::duration() const {
  return m_document ? m_document->trajectory().duration() : 0.0;
}

double TrajectoryReplayBar::scrubTime() const {
  return duration() * m_scrubber->value() / kScrubSteps;
}

void TrajectoryReplayBar::setScrubTime(double t_s) {
  const double d = duration();
  const int value =
      d > 0.0 ? static_cast<int>(std::lround(std::clamp(t_s / d, 0.0, 1.0) * kScrubSteps)) : 0;
  if (m_following) {
    const QSignalBlocker block(m_scrubber);
    m_scrubber->setValue(value);
  } else {
    m_scrubber->setValue(value);
  }
}

bool TrajectoryReplayBar::play() {
  if (m_replay.state() == ReplayState::Paused) return m_replay.resume();
  if (!m_document || m_document->trajectory().empty()) {
    emit message(tr("Select a trajectory to replay."));
    return false;
  }
  if (!m_replay.start(m_document->trajectory(), m_speed->value() / 100.0)) {
    emit message(tr("Cannot replay: %1").arg(m_replay.message()));
    return false;
  }
  return true;
}

QString TrajectoryReplayBar::stateText() const { return m_state->text(); }

void TrajectoryReplayBar::showState() {
  const ReplayState state = m_replay.state();
  const bool paused = state == ReplayState::Paused || state == ReplayState::Stepping;
  m_play->setEnabled(m_document && (!m_replay.active() || state == ReplayState::Paused));
  m_confirm->setEnabled(state == ReplayState::AwaitingConfirmation);
  m_pause->setEnabled(state == ReplayState::Playing);
  m_back->setEnabled(paused);
  m_forward->setEnabled(paused);
  m_stop->setEnabled(m_replay.active());
  m_state->setText(m_replay.stateText());
  if (state == ReplayState::Fault) emit message(m_replay.stateText());
}

}  // namespace hg
