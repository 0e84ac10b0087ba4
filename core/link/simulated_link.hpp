#pragma once
/// The simulated KR 5: HandGuide's default robot and the reference RobotLink. Its measured state
/// lags the command like a real arm's does: each joint follows the generator's setpoint through a
/// second-order response (natural frequency and damping per joint, as the paper's plots show
/// inertia filtering the commands). Runs in real time on its own thread, or stepped in tests.
///
/// Real time: a thread ("hg-sim") steps on absolute steady-clock deadlines (cycle_timer.hpp: no
/// drift; after a late wake-up it catches up, after more than 25 missed cycles it counts them
/// late and resyncs). Statistics: latency = deadline → step done, late = over one cycle.
/// Stepped: step() on the caller's thread. Either way commands reach the cycle through the
/// cyclic core's mailbox (cyclic_link.hpp), and the measured joints stop at the joint limits.
/// connect() puts the arm at rest where the last session left it and drops pending commands.

#include "core/kinematics/kinematic_model.hpp"
#include "core/link/cycle_timer.hpp"
#include "core/link/cyclic_link.hpp"
#include "core/link/second_order_response.hpp"

namespace hg {

struct SimulatedLinkSettings {
  MotionSettings motion;              ///< generator limits and cycle (default 4 ms)
  double natural_frequency_hz = 6.0;  ///< joint response bandwidth
  double damping_ratio = 0.8;         ///< < 1: slight overshoot, as a real servo
  bool real_time = true;              ///< false: nothing runs until step() is called
  JointVector initial_joints;         ///< empty: the model's zero clamped into the limits
};

class SimulatedLink final : public CyclicLink {
 public:
  /// Throws LoadError when initial_joints do not fit the model. The model must outlive the link.
  SimulatedLink(const KinematicModel& model, const SimulatedLinkSettings& settings = {});
  ~SimulatedLink() override;

  bool simulated() const override { return true; }

  /// Advances one cycle (only when settings.real_time is false). Returns the generator status.
  MotionStatus step();

 private:
  Result<void> open() override;
  void close() override {}
  CycleOutcome exchange() override;

  const SimulatedLinkSettings m_settings;
  SecondOrderResponse m_response;  ///< cycle thread only
  CycleTimer m_timer;              ///< cycle thread only
  JointVector m_position;          ///< cycle thread; control thread while no cycle runs
  std::uint64_t m_steps = 0;
  MotionStatus m_last_status = MotionStatus::Reached;
  RobotState m_state;  ///< cycle thread: the state being published
};

}  // namespace hg
