// RsiLink against the controller simulator over UDP on 127.0.0.1 (ephemeral ports), in process:
// timing at 4 and 12 ms, the controller's axes ending on the commanded target, fault injection,
// a controller that stops (Lost, holding) and restarts (Connected, new start pose), the RSI
// timeout of the simulator, and bind failures.
//
// Timing assertions are loose on purpose (late answers < 1 %): the suite runs on loaded 2-core
// CI machines. The benchmark (hg_bench_link) reports the real figures.
#include <gtest/gtest.h>

#include <cerrno>
#include <cstring>
#include <thread>

#include "core/link/rsi_controller_sim.hpp"
#include "core/link/rsi_doctor.hpp"
#include "core/link/rsi_link.hpp"
#include "core/link/udp_socket.hpp"
#include "tests/core/link/link_test_support.hpp"
#include "tests/support/error_text.hpp"
#include "tests/support/robots.hpp"

namespace hg {
namespace {

using test::kDegPerRad;

const KinematicModel& kr5() { return test::kr5().kinematics; }

RsiLinkSettings loopbackSettings(double cycle_s = 0.004) {
  RsiLinkSettings settings;
  settings.bind_address = "127.0.0.1";
  settings.port = 0;
  settings.motion.cycle_s = cycle_s;
  return settings;
}

RsiControllerSimSettings simSettings(int port, double duration_s, double cycle_s = 0.004) {
  RsiControllerSimSettings settings;
  settings.port = port;
  settings.duration_s = duration_s;
  settings.cycle_s = cycle_s;
  for (int i = 0; i < 6; ++i) settings.start_axes_rad[i] = test::kr5Home()[i];
  return settings;
}

/// The controller simulator on its own thread.
class SimThread {
 public:
  SimThread(const RsiControllerSimSettings& settings, const KinematicModel* model = &kr5())
      : m_thread([this, settings, model] {
          m_result = runRsiControllerSim(settings, model, &m_stop);
        }) {}
  ~SimThread() {
    m_stop = true;
    if (m_thread.joinable()) m_thread.join();
  }
  /// The run's counters; a socket that could not be opened fails the test (empty counters).
  const RsiControllerSimResult& join() {
    m_thread.join();
    EXPECT_EQ(test::errorText(m_result), "");
    static const RsiControllerSimResult kNothingRan;
    return m_result ? *m_result : kNothingRan;
  }

 private:
  std::atomic<bool> m_stop{false};
  Result<RsiControllerSimResult> m_result = RsiControllerSimResult{};
  std::thread m_thread;
};

bool waitForState(const RsiLink& link, LinkState state, double timeout_s) {
  return test::waitFor([&] { return link.status().state == state; }, timeout_s);
}

rsi::Axes degrees(const JointVector& q) {
  rsi::Axes axes{};
  for (int i = 0; i < 6; ++i) axes[i] = q[i] * kDegPerRad;
  return axes;
}

JointVector homeJoints() {
  JointVector q(6);
  for (int i = 0; i < 6; ++i) q[i] = test::homeDeg()[i] / kDegPerRad;
  return q;
}

/// The controller's final axes on the target (to the answers' 1e-6 deg resolution).
void expectAxesOn(const rsi::Axes& final_deg, const JointVector& target) {
  const rsi::Axes target_deg = degrees(target);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(final_deg[i], target_deg[i], 1e-6) << "A" << i + 1;
}

void expectSpeedsWithinLimits(const RsiControllerSimResult& result,
                              const RsiLinkSettings& settings) {
  const MotionLimits limits = MotionLimits::fromModel(kr5(), settings.motion);
  for (int i = 0; i < 6; ++i) {
    // One 1e-6 deg quantum per cycle on top of the limit (the answers' resolution).
    const double bound = limits.max_velocity[i] * kDegPerRad + 2e-6 / settings.motion.cycle_s;
    EXPECT_LE(result.max_axis_speed_deg_s[i], bound) << "A" << i + 1;
  }
}

TEST(RsiLoopback, FourMillisecondCyclesReachTheTarget) {
  const RsiLinkSettings settings = loopbackSettings();
  RsiLink link(kr5(), settings);
  std::string error;
  ASSERT_EQ(test::errorText(link.connect()), "");
  EXPECT_EQ(link.status().state, LinkState::Waiting);
  EXPECT_NE(link.status().message.find("waiting for the controller"), std::string::npos);
  ASSERT_GT(link.port(), 0);

  SimThread sim(simSettings(link.port(), 3.0));
  ASSERT_TRUE(waitForState(link, LinkState::Connected, 1.0)) << link.status().message;
  rsi::Axes start{};
  ASSERT_TRUE(link.startPose(start));
  EXPECT_EQ(start, test::homeDeg());
  const JointVector target =
      homeJoints() + (JointVector(6) << 0.05, 0.04, -0.04, 0.1, -0.08, 0.1).finished();
  ASSERT_TRUE(link.setTarget(target));
  const RsiControllerSimResult result = sim.join();
  const RsiStatistics stats = link.rsiStatistics();

  EXPECT_FALSE(result.stopped_on_timeout);
  EXPECT_GE(result.cycles, 700u);
  // Our own late answers (kernel arrival → send > 4 ms) under 2 %; the controller's count may
  // add the cycles in which the simulator thread itself was starved of CPU.
  EXPECT_LT(stats.link.late_answers, stats.link.cycles / 50 + 1) << "our own late answers";
  EXPECT_LT(result.late_answers, result.cycles / 50 + 1 + result.late_sends + result.stalled_cycles)
      << "late answers seen by the controller; its own late sends: " << result.late_sends;
  // Every packet sent reached the link (cycles a starved simulator slept through were not).
  EXPECT_EQ(stats.link.cycles, result.cycles - result.stalled_cycles);
  EXPECT_EQ(stats.link.bad_packets, 0u);
  EXPECT_EQ(stats.link.link_losses, 0u);
  EXPECT_EQ(stats.sessions, 1u);
  EXPECT_EQ(stats.clamped_corrections, 0u);
  EXPECT_EQ(result.bad_answers, 0u);
  EXPECT_LE(stats.link.controller_delay, result.late_answers);
  EXPECT_GT(stats.link.latency_p50_us, 0.0);
  EXPECT_LE(stats.link.latency_p50_us, stats.link.latency_p99_us);
  EXPECT_LE(stats.link.latency_p99_us, stats.link.latency_p999_us);
  EXPECT_LE(stats.link.latency_p999_us, stats.link.latency_max_us);
  expectAxesOn(result.final_axes_deg, target);
  expectSpeedsWithinLimits(result, settings);

  RobotState state;
  ASSERT_TRUE(link.latestState(state));
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(state.commanded[i], target[i], 1e-6 / kDegPerRad);
    EXPECT_NEAR(state.position[i], target[i], 1e-6 / kDegPerRad) << "AIPos caught up";
  }
  RecordProperty("latency_p99_us", std::to_string(stats.link.latency_p99_us));
  RecordProperty("round_trip_p99_us", std::to_string(result.round_trip_p99_us));
}

TEST(RsiLoopback, TwelveMillisecondCycles) {
  const RsiLinkSettings settings = loopbackSettings(0.012);
  RsiLink link(kr5(), settings);
  ASSERT_EQ(test::errorText(link.connect()), "");
  SimThread sim(simSettings(link.port(), 1.5, 0.012));
  ASSERT_TRUE(waitForState(link, LinkState::Connected, 1.0));
  const JointVector target = homeJoints() + JointVector::Constant(6, 0.03);
  ASSERT_TRUE(link.setTarget(target));
  const RsiControllerSimResult result = sim.join();
  EXPECT_EQ(result.cycles, 125u);
  EXPECT_LT(result.late_answers,
            result.cycles / 50 + 2 + result.late_sends + result.stalled_cycles);
  expectAxesOn(result.final_axes_deg, target);
  expectSpeedsWithinLimits(result, settings);
}

TEST(RsiLoopback, SurvivesDroppedDelayedDuplicatedAndGarbagePackets) {
  const RsiLinkSettings settings = loopbackSettings();
  RsiLink link(kr5(), settings);
  ASSERT_EQ(test::errorText(link.connect()), "");
  RsiControllerSimSettings faults = simSettings(link.port(), 3.0);
  faults.drop_probability = 0.02;
  faults.duplicate_probability = 0.02;
  faults.garbage_probability = 0.02;
  faults.delay_s = 0.010;  // 2.5 cycles: arrives after younger packets
  faults.delay_every = 37;
  faults.timeout = 100000;  // keep running whatever happens
  faults.seed = 7;
  SimThread sim(faults);
  ASSERT_TRUE(waitForState(link, LinkState::Connected, 1.0));
  const JointVector target = homeJoints() + JointVector::Constant(6, 0.05);
  ASSERT_TRUE(link.setTarget(target));
  const RsiControllerSimResult result = sim.join();
  const RsiStatistics stats = link.rsiStatistics();

  EXPECT_FALSE(result.stopped_on_timeout);
  EXPECT_GT(result.dropped, 0u);
  EXPECT_GT(result.garbage, 0u);
  EXPECT_GT(result.duplicated, 0u);
  EXPECT_GT(result.delayed, 0u);
  // Every garbage packet is counted (a mangled one may rarely still parse) and answered.
  EXPECT_LE(stats.link.bad_packets, 2 * result.garbage);
  EXPECT_GE(stats.link.bad_packets, result.garbage / 2);
  EXPECT_GE(stats.duplicate_packets, result.duplicated / 2 + result.delayed / 2);
  EXPECT_EQ(stats.link.link_losses, 0u);
  EXPECT_EQ(stats.sessions, 1u);
  // The controller counts the dropped and delayed packets late, and little else (some of the
  // garbage has no IPOC left to echo; a loaded machine adds a few).
  EXPECT_GE(result.late_answers, result.dropped + result.delayed);
  EXPECT_LE(result.late_answers, result.dropped + result.delayed + result.garbage +
                                     result.cycles / 50 + 2 + result.late_sends +
                                     result.stalled_cycles);
  expectAxesOn(result.final_axes_deg, target);
  expectSpeedsWithinLimits(result, settings);
}

TEST(RsiLoopback, AStoppedControllerIsLostAndARestartReconnects) {
  const RsiLinkSettings settings = loopbackSettings();
  RsiLink link(kr5(), settings);
  ASSERT_EQ(test::errorText(link.connect()), "");

  // First session: home, a target, then the controller stops sending.
  {
    SimThread sim(simSettings(link.port(), 1.0));
    ASSERT_TRUE(waitForState(link, LinkState::Connected, 1.0));
    ASSERT_TRUE(link.setTarget(homeJoints() + JointVector::Constant(6, 0.02)));
    sim.join();
  }
  ASSERT_TRUE(waitForState(link, LinkState::Lost, 1.0));
  const LinkStatus lost = link.status();
  EXPECT_EQ(lost.message, "no packet from the controller within the loss timeout");
  EXPECT_FALSE(lost.moving);
  RobotState held, later;
  ASSERT_TRUE(link.latestState(held));
  const std::uint64_t cycles = link.statistics().cycles;
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  ASSERT_TRUE(link.latestState(later));
  EXPECT_EQ(later.commanded, held.commanded) << "holds while lost";
  EXPECT_EQ(link.statistics().cycles, cycles);
  EXPECT_EQ(link.status().state, LinkState::Lost);
  EXPECT_EQ(link.statistics().link_losses, 1u);

  // Second session: RSI_ON again from somewhere else.
  RsiControllerSimSettings restart = simSettings(link.port(), 1.5);
  restart.start_axes_rad = {0.1, -1.4, 1.5, -0.2, 1.3, 0.3};
  SimThread sim(restart);
  ASSERT_TRUE(waitForState(link, LinkState::Connected, 1.0));
  rsi::Axes start{};
  ASSERT_TRUE(link.startPose(start));
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(start[i], restart.start_axes_rad[i] * kDegPerRad, 5e-7);
  EXPECT_EQ(link.rsiStatistics().sessions, 2u);
  ASSERT_TRUE(
      test::waitFor([&] { return link.latestState(later) && later.stamp_s > held.stamp_s; }, 1.0));
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(later.position[i], restart.start_axes_rad[i], 1e-7);
  // The old target is gone: without a new one, the robot holds at its new start pose.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_TRUE(link.latestState(later));
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(later.commanded[i], restart.start_axes_rad[i], 1e-7);
  JointVector target(6);
  for (int i = 0; i < 6; ++i) target[i] = restart.start_axes_rad[i] - 0.02;
  ASSERT_TRUE(link.setTarget(target));
  const RsiControllerSimResult result = sim.join();
  expectAxesOn(result.final_axes_deg, target);
}

TEST(RsiLoopback, AControllerSilentPastTheLossTimeoutResumesWithoutAJump) {
  // Found by the soak (tests/soak): after 100 ms without packets the link took the controller's
  // pose as a fresh start and answered AK = 0, and the controller, still in the same RSI
  // context, jumped back to its start pose. Here the controller's thread stalls 150 ms once the
  // robot stands on its target; it counts the cycles it slept through as a real controller
  // would, and the link resumes the session instead of starting a new one.
  const RsiLinkSettings settings = loopbackSettings();
  RsiLink link(kr5(), settings);
  ASSERT_EQ(test::errorText(link.connect()), "");
  RsiControllerSimSettings stalls = simSettings(link.port(), 2.0);
  stalls.stall_s = 0.150;
  stalls.stall_every = 300;  // once, after 1.2 s
  stalls.timeout = 100000;
  SimThread sim(stalls);
  ASSERT_TRUE(waitForState(link, LinkState::Connected, 1.0));
  const JointVector target = homeJoints() + JointVector::Constant(6, 0.02);
  ASSERT_TRUE(link.setTarget(target));
  const RsiControllerSimResult result = sim.join();
  const RsiStatistics stats = link.rsiStatistics();
  EXPECT_GE(result.stalled_cycles, 20u) << "a 150 ms stall is 37 cycles";
  EXPECT_GE(stats.link.link_losses, 1u);
  // The first start and a resume per loss (a loaded machine may stall the simulator once more).
  EXPECT_GE(stats.sessions, 2u);
  rsi::Axes start{};
  ASSERT_TRUE(link.startPose(start));
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(start[i], test::homeDeg()[i], 5e-7) << "kept";
  expectSpeedsWithinLimits(result, settings);   // no jump back to the start pose
  expectAxesOn(result.final_axes_deg, target);  // still where the robot stood
}

TEST(RsiLoopback, TheSimulatorStopsRsiWhenNobodyAnswers) {
  int port = 0;
  {
    UdpSocket probe;  // a free port, closed again: nobody listens there
    ASSERT_EQ(test::errorText(probe.bind("127.0.0.1", 0)), "");
    port = probe.localPort();
  }
  RsiControllerSimSettings settings = simSettings(port, 5.0);
  settings.timeout = 10;
  const Result<RsiControllerSimResult> ran = runRsiControllerSim(settings);
  ASSERT_EQ(test::errorText(ran), "");
  const RsiControllerSimResult& result = *ran;
  EXPECT_TRUE(result.stopped_on_timeout);
  EXPECT_EQ(result.late_answers, 11u);
  EXPECT_EQ(result.cycles, 11u);
  EXPECT_EQ(result.final_axes_deg, result.start_axes_deg);
  EXPECT_LT(result.elapsed_s, 1.0);
}

TEST(RsiLoopback, AnswersOfTheWrongTypeDoNotCount) {
  RsiLinkSettings settings = loopbackSettings();
  settings.sen_type = "SomethingElse";
  RsiLink link(kr5(), settings);
  ASSERT_EQ(test::errorText(link.connect()), "");
  RsiControllerSimSettings sim = simSettings(link.port(), 5.0);
  sim.timeout = 20;
  const Result<RsiControllerSimResult> ran = runRsiControllerSim(sim);
  ASSERT_EQ(test::errorText(ran), "");
  const RsiControllerSimResult& result = *ran;
  EXPECT_TRUE(result.stopped_on_timeout);
  EXPECT_EQ(result.bad_answers, 21u);
  EXPECT_EQ(result.answers, 0u);
}

TEST(RsiLoopback, ReportsAPortThatCannotBeBound) {
  RsiLink first(kr5(), loopbackSettings());
  std::string error;
  ASSERT_EQ(test::errorText(first.connect()), "");
  RsiLinkSettings same = loopbackSettings();
  same.port = first.port();
  RsiLink second(kr5(), same);
  error = test::errorText(second.connect());
  EXPECT_EQ(error,
            "cannot bind UDP 127.0.0.1:" + std::to_string(same.port) + ": Address already in use");
  EXPECT_EQ(second.status().state, LinkState::Fault);
  EXPECT_EQ(second.status().message, error);
}

TEST(RsiLoopback, RejectsTargetsOutsideTheLimits) {
  RsiLink link(kr5(), loopbackSettings());
  JointVector outside = homeJoints();
  outside[2] = 3.0;
  EXPECT_FALSE(link.setTarget(outside));
  EXPECT_FALSE(link.setTarget(JointVector::Zero(3)));
  EXPECT_EQ(link.statistics().rejected_targets, 2u);
}

TEST(RsiLoopback, TheDoctorAndTheSimulatorRunNothingWhenTheirSocketCannotBeOpened) {
  UdpSocket taken;  // the doctor's port, already bound
  ASSERT_EQ(test::errorText(taken.bind("127.0.0.1", 0)), "");
  const int port = taken.localPort();
  RsiDoctorSettings doctor;
  doctor.bind_address = "127.0.0.1";
  doctor.port = port;
  doctor.duration_s = 0.1;
  const Result<RsiDoctorReport> listened = runRsiDoctor(doctor, kr5());
  ASSERT_FALSE(listened);
  EXPECT_EQ(listened.error().kind, ErrorKind::Io);
  EXPECT_EQ(listened.error().text(),
            "cannot bind UDP 127.0.0.1:" + std::to_string(port) + ": " + std::strerror(EADDRINUSE));
  // UDP to the broadcast address needs SO_BROADCAST, which a controller's socket never sets.
  RsiControllerSimSettings sim = simSettings(49152, 0.1);
  sim.host = "255.255.255.255";
  const Result<RsiControllerSimResult> played = runRsiControllerSim(sim);
  ASSERT_FALSE(played);
  EXPECT_EQ(played.error().kind, ErrorKind::Io);
  EXPECT_EQ(played.error().text(),
            std::string("cannot connect UDP to 255.255.255.255:49152: ") + std::strerror(EACCES));
}

}  // namespace
}  // namespace hg
