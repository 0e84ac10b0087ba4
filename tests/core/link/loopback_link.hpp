#pragma once
/// The example of docs/add-a-robot-link.md: a "loopback" robot whose drives take every command
/// exactly and stand there one cycle later (what it measures now is what it was told the cycle
/// before). It is all a new link needs on top of the cyclic core (core/link/cyclic_link.hpp):
/// open(), close() and one exchange() per cycle. hg_link_tests builds and tests it, so the
/// page's code cannot rot.

#include "core/link/cycle_timer.hpp"
#include "core/link/cyclic_link.hpp"

namespace hg::test {

struct LoopbackLinkSettings {
  MotionSettings motion;   ///< generator limits and cycle
  bool real_time = false;  ///< true: its own thread on the cycle's deadlines; false: step()
  JointVector start;       ///< where the robot stands at connect(), rad
};

class LoopbackLink final : public CyclicLink {
 public:
  /// The model must outlive the link.
  LoopbackLink(const KinematicModel& model, const LoopbackLinkSettings& settings);
  ~LoopbackLink() override;

  /// One cycle on the caller's thread (only when settings.real_time is false).
  void step();

 private:
  Result<void> open() override;
  void close() override;
  CycleOutcome exchange() override;

  const LoopbackLinkSettings m_settings;
  CycleTimer m_timer;    ///< cycle thread only
  JointVector m_drives;  ///< the command the drives hold, rad (cycle thread)
  RobotState m_state;    ///< the measured state being published (cycle thread)
};

}  // namespace hg::test
