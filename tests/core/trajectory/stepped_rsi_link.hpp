#pragma once
// A RobotLink over the real RSI answer path without sockets or real time: every step() the
// controller stand-in sends a `<Rob>` packet to an RsiSession, which answers with its AK, and
// the stand-in applies it as the KUKA controller does (absolute mode, 1e-6° resolution). The
// controller's setpoint trace is the ground truth of what the robot was told.

#include <vector>

#include "core/link/command_mailbox.hpp"
#include "core/link/robot_link.hpp"
#include "core/link/rsi_session.hpp"
#include "core/link/setpoint_source.hpp"
#include "tests/core/link/link_test_support.hpp"

namespace hg::test {

class SteppedRsiLink final : public RobotLink {
 public:
  SteppedRsiLink(const KinematicModel& model, const RsiLinkSettings& settings,
                 const rsi::Axes& start_deg)
      : m_session(model, settings),
        m_mailbox(m_session.motion().mailbox()),
        m_source(m_session.motion().source()),
        m_controller(m_session, start_deg, settings.motion.cycle_s) {}

  Result<void> connect() override {
    step();  // the first packet sets the start pose
    if (!m_session.started())
      return fail(ErrorKind::Unavailable, "", "the first RSI packet did not start the session");
    return ok();
  }
  void disconnect() override { m_source.detach(); }
  bool setTarget(const JointVector& target) override {
    m_mailbox.postTarget(target);
    return true;
  }
  void requestStop() override { m_mailbox.postStop(); }
  void setVelocityScale(double scale) override { m_mailbox.postVelocityScale(scale); }
  void setTcpSpeedCap(double cap_mps) override { m_mailbox.postTcpSpeedCap(cap_mps); }
  bool attachSource(SetpointSource& source) override {
    m_source.attach(source);
    return true;
  }
  void detachSource() override { m_source.detach(); }
  bool latestState(RobotState& out) const override {
    out = m_session.state();
    return out.valid;
  }
  LinkStatus status() const override {
    LinkStatus status;
    status.state = m_session.started() ? LinkState::Connected : LinkState::Waiting;
    status.moving = m_moving;
    return status;
  }
  LinkStatistics statistics() const override { return {}; }

  /// One controller cycle; appends the controller's new setpoints (rad) to the trace.
  void step() {
    const RsiCycle cycle = m_controller.cycle();
    m_moving = cycle.motion == MotionStatus::Moving || cycle.motion == MotionStatus::Stopping;
    Eigen::VectorXd q(rsi::kAxisCount);
    for (int i = 0; i < rsi::kAxisCount; ++i) q[i] = m_controller.setpoint()[i] / kDegPerRad;
    m_trace.push_back(q);
  }
  const std::vector<Eigen::VectorXd>& trace() const { return m_trace; }
  void clearTrace() { m_trace.clear(); }

 private:
  RsiSession m_session;
  CommandMailbox& m_mailbox;
  SourceSlot& m_source;
  ControllerStandIn m_controller;
  bool m_moving = false;
  std::vector<Eigen::VectorXd> m_trace;
};

}  // namespace hg::test
