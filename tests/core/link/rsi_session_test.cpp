// RsiSession, the RSI answer path without sockets: start pose, AK = commanded − start, the axis
// mapping, the per-cycle and window bounds, holding on bad / repeated / axis-less packets,
// re-arming, measured velocity, lost answers, and no heap allocation per packet.
#include <gtest/gtest.h>

#include <random>

#include "core/common/error.hpp"
#include "core/link/command_mailbox.hpp"
#include "tests/core/link/link_test_support.hpp"
#include "tests/support/error_text.hpp"
#include "tests/support/heap_counter.hpp"
#include "tests/support/robots.hpp"

namespace hg {
namespace {

using test::ControllerStandIn;
using test::homeDeg;
using test::kDegPerRad;
using test::robotPacket;

const KinematicModel& kr5() { return test::kr5().kinematics; }

RsiLinkSettings fastSettings() {
  RsiLinkSettings settings;
  settings.motion.tcp_speed_cap_mps = 0.0;  // joint limits only: moves finish sooner
  return settings;
}

JointVector joints(const rsi::Axes& deg) {
  JointVector q(6);
  for (int i = 0; i < 6; ++i) q[i] = deg[i] / kDegPerRad;
  return q;
}

/// Runs the stand-in until the generator reached its target (or `max_cycles`).
int runUntilReached(ControllerStandIn& controller, int max_cycles = 5000) {
  for (int k = 0; k < max_cycles; ++k)
    if (controller.cycle().motion == MotionStatus::Reached && k > 0) return k;
  return max_cycles;
}

TEST(RsiSession, FirstPacketSetsTheStartPoseFromAspos) {
  RsiSession session(kr5(), fastSettings());
  const rsi::Axes aspos{1.0, -80.0, 85.0, 5.0, 60.0, -10.0};
  rsi::Axes aipos = aspos;
  aipos[0] += 0.01;
  std::array<char, rsi::kMaxAnswerBytes> buffer{};
  const RsiCycle cycle = session.handle(robotPacket(aipos, aspos, 777), 0.0, buffer);
  EXPECT_TRUE(cycle.started);
  EXPECT_TRUE(cycle.state);
  EXPECT_EQ(cycle.ipoc, 777u);
  EXPECT_TRUE(session.started());
  const rsi::SensorAnswer answer = test::parseAnswer(buffer, cycle);
  EXPECT_EQ(answer.ipoc, 777u);
  EXPECT_EQ(answer.type, "ImFree");
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(session.startPose()[i], aspos[i]);
    EXPECT_EQ(answer.correction_deg[i], 0.0) << "A" << i + 1;
    EXPECT_NEAR(session.state().position[i], aipos[i] / kDegPerRad, 1e-12);
  }
}

TEST(RsiSession, CorrectionIsTheCommandedAngleMinusTheStartPose) {
  RsiSession session(kr5(), fastSettings());
  CommandMailbox& mailbox = session.motion().mailbox();
  ControllerStandIn controller(session, homeDeg());
  controller.cycle();
  const JointVector target =
      joints(homeDeg()) + (JointVector(6) << 0.3, -0.2, 0.25, -0.4, 0.35, 0.5).finished();
  mailbox.postTarget(target);
  const int cycles = runUntilReached(controller);
  ASSERT_LT(cycles, 5000) << "never reached the target";
  for (int i = 0; i < 6; ++i) {
    // Ground truth: the target in degrees minus the start pose, to the answer's resolution.
    EXPECT_NEAR(controller.answer().correction_deg[i], target[i] * kDegPerRad - homeDeg()[i],
                0.5e-6)
        << "A" << i + 1;
    EXPECT_NEAR(controller.setpoint()[i], target[i] * kDegPerRad, 0.5e-6 + 1e-9);
    EXPECT_NEAR(session.state().commanded[i], target[i], 1e-12);
  }
}

TEST(RsiSession, AppliesThePerAxisSignAndOffset) {
  RsiLinkSettings settings = fastSettings();
  settings.mapping.sign = {-1, 1, 1, -1, 1, -1};
  settings.mapping.offset_deg = {0, 90, -90, 0, 0, 10};
  RsiSession session(kr5(), settings);
  CommandMailbox& mailbox = session.motion().mailbox();
  const std::array<double, 6> q_start{0.2, -1.0, 1.2, 0.3, 0.8, -0.5};
  rsi::Axes start{};
  for (int i = 0; i < 6; ++i)
    start[i] = std::round((settings.mapping.sign[i] * q_start[i] * kDegPerRad +
                           settings.mapping.offset_deg[i]) *
                          1e6) *
               1e-6;  // as the controller reports it
  ControllerStandIn controller(session, start);
  controller.cycle();
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(session.state().position[i], q_start[i], 1e-6 / kDegPerRad);
  const JointVector target = (JointVector(6) << 0.1, -0.9, 1.0, 0.5, 0.6, -0.2).finished();
  mailbox.postTarget(target);
  ASSERT_LT(runUntilReached(controller), 5000);
  controller.cycle();  // AIPos trails ASPos by a cycle
  controller.cycle();
  for (int i = 0; i < 6; ++i) {
    const double axis =
        settings.mapping.sign[i] * target[i] * kDegPerRad + settings.mapping.offset_deg[i];
    EXPECT_NEAR(controller.answer().correction_deg[i], axis - start[i], 0.5e-6 + 1e-9)
        << "A" << i + 1;
  }
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(session.state().position[i], target[i], 1e-6 / kDegPerRad) << "A" << i + 1;
}

TEST(RsiSession, CorrectionStepsStayWithinTheVelocityLimits) {
  RsiLinkSettings settings;  // TCP cap on (default)
  RsiSession session(kr5(), settings);
  CommandMailbox& mailbox = session.motion().mailbox();
  const MotionLimits& limits = session.limits();
  ControllerStandIn controller(session, homeDeg());
  controller.cycle();
  std::mt19937 rng(11);
  rsi::Axes previous = controller.answer().correction_deg;
  const int targets = test::caseCount(20);
  long cycles = 0, clamps = 0;
  for (int t = 0; t < targets; ++t) {
    // Random targets inside the ±90° window around home (and the joint limits).
    JointVector target = joints(homeDeg());
    for (int i = 0; i < 6; ++i) target[i] += std::uniform_real_distribution<double>(-1.2, 1.2)(rng);
    target = target.cwiseMax(limits.lower).cwiseMin(limits.upper);
    mailbox.postTarget(target);
    const int hold = std::uniform_int_distribution<int>(20, 400)(rng);
    for (int k = 0; k < hold; ++k, ++cycles) {
      const RsiCycle cycle = controller.cycle();
      clamps += cycle.clamped_correction;
      const rsi::Axes& ak = controller.answer().correction_deg;
      for (int i = 0; i < 6; ++i) {
        ASSERT_TRUE(std::isfinite(ak[i]));
        const double step_deg = limits.max_velocity[i] * kDegPerRad * 0.004;
        ASSERT_LE(std::abs(ak[i] - previous[i]), step_deg + 2e-6)
            << "A" << i + 1 << " at cycle " << cycles;
        ASSERT_LE(std::abs(ak[i]), 90.0 + 1e-9);
      }
      previous = ak;
    }
  }
  EXPECT_EQ(clamps, 0) << "the generator's setpoints need no clamping";
}

TEST(RsiSession, TargetsAreClampedIntoTheCorrectionWindow) {
  RsiLinkSettings settings = fastSettings();
  settings.max_correction_deg = {5, 5, 5, 5, 5, 5};
  RsiSession session(kr5(), settings);
  CommandMailbox& mailbox = session.motion().mailbox();
  ControllerStandIn controller(session, homeDeg());
  controller.cycle();
  JointVector target = joints(homeDeg());
  target[0] += 20.0 / kDegPerRad;
  target[4] -= 3.0 / kDegPerRad;  // inside the window
  mailbox.postTarget(target);
  bool clamped = false;
  for (int k = 0; k < 1500; ++k) {
    const RsiCycle cycle = controller.cycle();
    clamped = clamped || cycle.clamped_target;
    EXPECT_FALSE(cycle.clamped_correction);
    ASSERT_LE(controller.answer().correction_deg[0], 5.0 + 1e-9);
  }
  EXPECT_TRUE(clamped);
  EXPECT_NEAR(controller.answer().correction_deg[0], 5.0, 0.5e-6);
  EXPECT_NEAR(controller.answer().correction_deg[4], -3.0, 0.5e-6);
}

TEST(RsiSession, MalformedPacketsHoldTheLastCorrection) {
  RsiSession session(kr5(), fastSettings());
  CommandMailbox& mailbox = session.motion().mailbox();
  ControllerStandIn controller(session, homeDeg());
  controller.cycle();
  mailbox.postTarget(joints(homeDeg()) + JointVector::Constant(6, 0.5));
  for (int k = 0; k < 50; ++k) controller.cycle();
  const rsi::Axes held = session.lastCorrection();
  ASSERT_GT(std::abs(held[0]), 1e-3) << "should be moving";
  std::array<char, rsi::kMaxAnswerBytes> buffer{};

  const std::string broken = "<Rob TYPE=\"KUKA\"><AIPos A1=\"x\"/><IPOC>5555</IPOC></Rob>";
  RsiCycle cycle = session.handle(broken, 1.0, buffer);
  EXPECT_EQ(cycle.status, rsi::ParseStatus::BadNumber);
  EXPECT_FALSE(cycle.state);
  rsi::SensorAnswer answer = test::parseAnswer(buffer, cycle);
  EXPECT_EQ(answer.ipoc, 5555u) << "salvaged IPOC";
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(answer.correction_deg[i], held[i], 0.5e-6);

  cycle = session.handle(std::string("\xff\x01\x02 junk"), 1.0, buffer);
  EXPECT_EQ(cycle.status, rsi::ParseStatus::BinaryGarbage);
  answer = test::parseAnswer(buffer, cycle);
  EXPECT_EQ(answer.ipoc, controller.ipoc() - 4) << "no IPOC to salvage: the last one";
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(answer.correction_deg[i], held[i], 0.5e-6);
  EXPECT_EQ(session.lastCorrection(), held) << "no generator step on bad packets";
}

TEST(RsiSession, BeforeTheFirstStateEverythingAnswersZero) {
  RsiSession session(kr5(), fastSettings());
  std::array<char, rsi::kMaxAnswerBytes> buffer{};
  RsiCycle cycle = session.handle("<Rob TYPE=\"KUKA\"><IPOC>12</IPOC", 0.0, buffer);
  EXPECT_EQ(cycle.status, rsi::ParseStatus::Truncated);
  EXPECT_EQ(test::parseAnswer(buffer, cycle).correction_deg, rsi::Axes{});

  cycle = session.handle("<Rob TYPE=\"KUKA\"><IPOC>13</IPOC></Rob>", 0.0, buffer);  // KR C2
  EXPECT_EQ(cycle.status, rsi::ParseStatus::Ok);
  EXPECT_FALSE(cycle.state);
  EXPECT_FALSE(session.started());
  rsi::SensorAnswer answer = test::parseAnswer(buffer, cycle);
  EXPECT_EQ(answer.ipoc, 13u);
  EXPECT_EQ(answer.correction_deg, rsi::Axes{});

  cycle = session.handle(robotPacket(homeDeg(), homeDeg(), 17), 0.004, buffer);
  EXPECT_TRUE(cycle.started);
  EXPECT_EQ(test::parseAnswer(buffer, cycle).correction_deg, rsi::Axes{});
}

TEST(RsiSession, RepeatedAndReorderedIpocsHoldWithoutAStep) {
  RsiSession session(kr5(), fastSettings());
  CommandMailbox& mailbox = session.motion().mailbox();
  ControllerStandIn controller(session, homeDeg());
  controller.cycle();
  mailbox.postTarget(joints(homeDeg()) + JointVector::Constant(6, 0.3));
  for (int k = 0; k < 30; ++k) controller.cycle();
  const rsi::Axes held = session.lastCorrection();
  std::array<char, rsi::kMaxAnswerBytes> buffer{};
  for (const std::uint64_t ipoc : {controller.ipoc() - 4, controller.ipoc() - 40}) {
    const RsiCycle cycle = session.handle(robotPacket(homeDeg(), homeDeg(), ipoc), 9.0, buffer);
    EXPECT_TRUE(cycle.duplicate) << ipoc;
    EXPECT_FALSE(cycle.state);
    const rsi::SensorAnswer answer = test::parseAnswer(buffer, cycle);
    EXPECT_EQ(answer.ipoc, ipoc);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(answer.correction_deg[i], held[i], 0.5e-6);
    EXPECT_EQ(session.lastCorrection(), held);
  }
}

TEST(RsiSession, RefusesAStartPoseOutsideTheJointLimits) {
  RsiSession session(kr5(), fastSettings());
  CommandMailbox& mailbox = session.motion().mailbox();
  rsi::Axes outside = homeDeg();
  outside[2] = 170.0;  // A3 upper limit is 158°
  std::array<char, rsi::kMaxAnswerBytes> buffer{};
  mailbox.postTarget(joints(homeDeg()));
  for (std::uint64_t ipoc = 1; ipoc < 5; ++ipoc) {
    const RsiCycle cycle = session.handle(robotPacket(outside, outside, ipoc), 0.0, buffer);
    EXPECT_TRUE(cycle.start_rejected);
    EXPECT_FALSE(cycle.started);
    EXPECT_EQ(test::parseAnswer(buffer, cycle).correction_deg, rsi::Axes{});
  }
  EXPECT_FALSE(session.started());
}

TEST(RsiSession, RearmTakesAFreshStartPoseAndDropsOldTargets) {
  RsiSession session(kr5(), fastSettings());
  CommandMailbox& mailbox = session.motion().mailbox();
  ControllerStandIn first(session, homeDeg());
  first.cycle();
  mailbox.postTarget(joints(homeDeg()) + JointVector::Constant(6, 0.2));
  for (int k = 0; k < 20; ++k) first.cycle();
  session.rearm();
  mailbox.postTarget(joints(homeDeg()) + JointVector::Constant(6, -0.2));  // before the restart
  const rsi::Axes second_start{10, -70, 80, 20, 45, 30};
  ControllerStandIn second(session, second_start);
  EXPECT_TRUE(second.cycle().started);
  EXPECT_EQ(session.startPose(), second_start);
  for (int k = 0; k < 100; ++k) {
    second.cycle();
    ASSERT_EQ(second.answer().correction_deg, rsi::Axes{}) << "holds at the new start pose";
  }
}

TEST(RsiSession, MeasuredVelocityComesFromDifferencing) {
  RsiSession session(kr5(), fastSettings());
  std::array<char, rsi::kMaxAnswerBytes> buffer{};
  rsi::Axes actual = homeDeg();
  double stamp = 0.0;
  std::uint64_t ipoc = 1;
  for (int k = 0; k < 5; ++k) {
    session.handle(robotPacket(actual, homeDeg(), ipoc++), stamp, buffer);
    if (k > 0) {
      EXPECT_NEAR(session.state().velocity[1], 0.1 / 0.004 / kDegPerRad, 1e-9);
    }
    actual[1] += 0.1;
    stamp += 0.004 + (k % 2 ? 0.0008 : -0.0008);  // jitter
  }
  // A lost packet: two cycles between the stamps, twice the angle.
  actual[1] += 0.1;
  session.handle(robotPacket(actual, homeDeg(), ipoc++), stamp + 0.004, buffer);
  EXPECT_NEAR(session.state().velocity[1], 0.1 / 0.004 / kDegPerRad, 1e-9);
  EXPECT_NEAR(session.state().velocity[0], 0.0, 1e-12);
}

TEST(RsiSession, AMissedAnswerIsSentAgainSoNoCycleTakesTwoSteps) {
  RsiSession session(kr5(), fastSettings());
  CommandMailbox& mailbox = session.motion().mailbox();
  const double step_deg = session.limits().max_velocity[0] * kDegPerRad * 0.004;
  std::array<char, rsi::kMaxAnswerBytes> buffer{};
  rsi::Axes applied{};  // what the controller applies
  std::uint64_t delay = 0, ipoc = 1;
  auto aspos = [&] {
    rsi::Axes a = homeDeg();
    for (int i = 0; i < 6; ++i) a[i] += applied[i];
    return a;
  };
  session.handle(robotPacket(homeDeg(), homeDeg(), ipoc++, delay), 0, buffer);
  JointVector target = joints(homeDeg());
  target[0] += 1.5;
  mailbox.postTarget(target);
  // Up to full speed on A1, every answer applied.
  for (int k = 0; k < 150; ++k) {
    const RsiCycle cycle = session.handle(robotPacket(aspos(), aspos(), ipoc++, delay), 0, buffer);
    applied = test::parseAnswer(buffer, cycle).correction_deg;
  }
  const rsi::Axes held = applied;
  ASSERT_GT(session.lastCorrection()[0], 0.9 * step_deg * 100) << "should be moving fast";
  // The next answer gets lost: the controller holds and counts it.
  const RsiCycle lost = session.handle(robotPacket(aspos(), aspos(), ipoc++, delay), 0, buffer);
  const rsi::SensorAnswer missed = test::parseAnswer(buffer, lost);
  EXPECT_FALSE(lost.resent);
  ++delay;
  const RsiCycle cycle = session.handle(robotPacket(aspos(), aspos(), ipoc++, delay), 0, buffer);
  const rsi::SensorAnswer answer = test::parseAnswer(buffer, cycle);
  // The controller's cycle is the clock: the missed setpoint goes again, one step from what the
  // controller holds, and the path runs a cycle later (no catch-up step, nothing clamped).
  EXPECT_TRUE(cycle.resent);
  EXPECT_FALSE(cycle.clamped_correction);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(answer.correction_deg[i], missed.correction_deg[i]);
  EXPECT_LE(std::abs(answer.correction_deg[0] - held[0]), step_deg + 3e-6)
      << "the axis may not jump two steps";
  EXPECT_GT(std::abs(answer.correction_deg[0] - held[0]), 0.9 * step_deg);  // at full speed
  // The next packet, answered in time, goes on one step further.
  applied = answer.correction_deg;
  const RsiCycle next = session.handle(robotPacket(aspos(), aspos(), ipoc++, delay), 0, buffer);
  EXPECT_FALSE(next.resent);
  EXPECT_LE(std::abs(test::parseAnswer(buffer, next).correction_deg[0] - applied[0]),
            step_deg + 3e-6);
}

/// A controller that applies every answer in absolute mode and counts missed cycles in Delay, as
/// the KUKA does, for the loss tests below.
struct AbsoluteController {
  rsi::Axes start = homeDeg(), applied{};
  std::uint64_t delay = 0, ipoc = 1;
  std::array<char, rsi::kMaxAnswerBytes> buffer{};
  rsi::Axes pose() const {
    rsi::Axes a = start;
    for (int i = 0; i < 6; ++i) a[i] += applied[i];
    return a;
  }
  RsiCycle cycle(RsiSession& session) {
    const RsiCycle c = session.handle(robotPacket(pose(), pose(), ipoc++, delay), 0, buffer);
    applied = test::parseAnswer(buffer, c).correction_deg;
    return c;
  }
};

TEST(RsiSession, ALossInTheSameRsiContextResumesWithoutAJump) {
  // Found by the soak (tests/soak): 100 ms without packets rearmed the link, which then took
  // the controller's pose as a fresh start and answered AK = 0, but the controller still
  // applied AK relative to its first start: the axes jumped back by the whole correction.
  RsiSession session(kr5(), fastSettings());
  CommandMailbox& mailbox = session.motion().mailbox();
  const double step_deg = session.limits().max_velocity[0] * kDegPerRad * 0.004;
  AbsoluteController controller;
  controller.cycle(session);
  JointVector target = joints(homeDeg());
  target[0] += 1.0;
  mailbox.postTarget(target);
  for (int k = 0; k < 150; ++k) controller.cycle(session);
  const rsi::Axes held = controller.applied;
  ASSERT_GT(held[0], 10.0) << "should have moved";

  session.rearm();         // the link saw 100 ms of silence,
  session.rearm();         // and again before the controller's next packet came
  controller.delay += 25;  // which the controller counted as late answers
  const RsiCycle resumed = controller.cycle(session);
  EXPECT_TRUE(resumed.started);
  EXPECT_TRUE(resumed.resumed);
  EXPECT_EQ(session.startPose(), homeDeg()) << "the controller's start pose is kept";
  for (int k = 0; k < 200; ++k) {
    const rsi::Axes before = controller.applied;
    controller.cycle(session);
    for (int i = 0; i < 6; ++i)
      ASSERT_LE(std::abs(controller.applied[i] - before[i]), step_deg + 1e-6) << "cycle " << k;
  }
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(controller.applied[i], held[i], 1e-6) << "holds there";
}

TEST(RsiSession, ALossFollowedByANewRsiContextStartsAfresh) {
  RsiSession session(kr5(), fastSettings());
  CommandMailbox& mailbox = session.motion().mailbox();
  AbsoluteController controller;
  controller.delay = 7;
  controller.cycle(session);
  JointVector target = joints(homeDeg());
  target[0] += 0.5;
  mailbox.postTarget(target);
  for (int k = 0; k < 100; ++k) controller.cycle(session);
  session.rearm();
  // The controller restarted RSI where the axes stand: new start pose, Delay from zero.
  AbsoluteController restarted;
  restarted.start = controller.pose();
  const RsiCycle started = restarted.cycle(session);
  EXPECT_TRUE(started.started);
  EXPECT_FALSE(started.resumed);
  EXPECT_EQ(session.startPose(), restarted.start);
  EXPECT_EQ(restarted.applied, rsi::Axes{});
}

TEST(RsiSession, RejectsSettingsThatDoNotFit) {
  RsiLinkSettings settings;
  settings.mapping.sign[3] = 0.5;
  try {
    RsiSession session(kr5(), settings);
    FAIL() << "accepted a sign of 0.5";
  } catch (const LoadError& e) {
    EXPECT_STREQ(e.what(), "<input>: RSI link settings: mapping.sign[A4] = 0.5 must be +1 or -1");
  }
  settings = {};
  settings.sen_type = "no spaces";
  EXPECT_EQ(test::errorText(validateRsiLinkSettings(settings, kr5())),
            "sen_type = 'no spaces' must be 1-32 letters, digits or '_'");
  settings = {};
  EXPECT_EQ(test::errorText(validateRsiLinkSettings(settings, test::sevenDof().kinematics)),
            "robot 'seven_dof_test_arm' has 7 joints; RSI drives exactly A1..A6");
  settings.max_correction_deg[1] = 0;
  EXPECT_EQ(test::errorText(validateRsiLinkSettings(settings, kr5())),
            "max_correction_deg[A2] = 0 must be in (0, 360]");
}

TEST(RsiSession, HandleAllocatesNothing) {
  if (!test::heapCounting()) GTEST_SKIP() << "sanitizer build: allocations are not counted";
  RsiSession session(kr5(), RsiLinkSettings{});
  CommandMailbox& mailbox = session.motion().mailbox();
  const std::string good = robotPacket(homeDeg(), homeDeg(), 1);
  std::vector<std::string> packets;
  for (std::uint64_t k = 0; k < 200; ++k)
    packets.push_back(robotPacket(homeDeg(), homeDeg(), 2 + k));
  packets.push_back("<Rob TYPE=\"KUKA\"><IPOC>1");
  packets.push_back("\x01\x02 garbage");
  packets.push_back("<Rob TYPE=\"KUKA\"><IPOC>100000</IPOC></Rob>");
  const JointVector target = joints(homeDeg()) + JointVector::Constant(6, 0.2);
  std::array<char, rsi::kMaxAnswerBytes> buffer{};
  session.handle(good, 0.0, buffer);
  mailbox.postTarget(target);
  const long before = test::heapAllocations();
  double stamp = 0.0;
  for (const std::string& packet : packets) session.handle(packet, stamp += 0.004, buffer);
  EXPECT_EQ(test::heapAllocations() - before, 0);
}

}  // namespace
}  // namespace hg
