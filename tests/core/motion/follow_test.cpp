// The generator as the safety filter of setpoint streams (MotionController::follow()): an exact
// continuation within the limits is commanded unchanged; anything else is refused with the
// check that failed, and the generator brakes within the limits instead.
#include <gtest/gtest.h>

#include "core/motion/motion_controller.hpp"
#include "tests/core/motion/motion_checks.hpp"
#include "tests/support/robots.hpp"

namespace hg {
namespace {

const KinematicModel& kr5() { return test::kr5().kinematics; }

struct Follower {
  explicit Follower(double cap_mps = 0.0)
      : settings(makeSettings(cap_mps)),
        limits(MotionLimits::fromModel(kr5(), settings)),
        controller(kr5(), limits, settings) {
    home = kr5().clampToLimits(Eigen::VectorXd::Zero(6));
    home[1] = -1.2;
    home[2] = 1.2;
    home[4] = 0.8;
    controller.reset(home);
  }
  static MotionSettings makeSettings(double cap_mps) {
    MotionSettings s;
    s.tcp_speed_cap_mps = cap_mps;
    return s;
  }
  /// The constant-jerk continuation of joint `joint` from rest after `cycles` cycles.
  Setpoint ramp(int joint, double jerk, int cycles) const {
    const double t = cycles * settings.cycle_s;
    Setpoint s{home, JointVector::Zero(6), JointVector::Zero(6), {}};
    s.position[joint] += jerk * t * t * t / 6.0;
    s.velocity[joint] = jerk * t * t / 2.0;
    s.acceleration[joint] = jerk * t;
    return s;
  }
  MotionSettings settings;
  MotionLimits limits;
  MotionController controller;
  JointVector home;
};

TEST(Follow, ACycleByCycleContinuationWithinTheLimitsIsCommandedExactly) {
  Follower f;
  const double jerk = 0.9 * f.limits.max_jerk[0];
  for (int k = 1; k <= 12; ++k) {  // 12 cycles at 0.9·j stay below a = j/20 s

    const Setpoint s = f.ramp(0, jerk, k);
    ASSERT_EQ(f.controller.follow(s).result, FollowResult::Followed) << k;
    EXPECT_EQ(f.controller.position(), s.position);
    EXPECT_EQ(f.controller.velocity(), s.velocity);
    EXPECT_EQ(f.controller.acceleration(), s.acceleration);
  }
}

TEST(Follow, RefusesWhatBreaksALimitSaysWhichAndBrakesWithinTheLimits) {
  struct Case {
    const char* name;
    FollowResult expected;
    int joint;
  };
  const Case cases[] = {{"jump", FollowResult::Discontinuous, 2},
                        {"too fast", FollowResult::TooFast, 0},
                        {"acceleration", FollowResult::TooMuchAcceleration, 3},
                        {"outside", FollowResult::OutsideLimits, 1},
                        {"size", FollowResult::WrongSize, -1}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    Follower f;
    for (int k = 1; k <= 8; ++k) f.controller.follow(f.ramp(0, 0.5 * f.limits.max_jerk[0], k));
    Setpoint bad = f.ramp(0, 0.5 * f.limits.max_jerk[0], 9);
    const std::string name = c.name;
    if (name == "jump") bad.position[2] += 1e-3;
    if (name == "too fast") bad.velocity[0] = 1.01 * f.limits.max_velocity[0];
    if (name == "acceleration") bad.acceleration[3] = 1.01 * f.limits.max_acceleration[3];
    if (name == "outside") bad.position[1] = f.limits.upper[1] + 0.01;
    if (name == "size") bad.position.resize(5);
    const JointVector before = f.controller.position();
    const FollowVerdict verdict = f.controller.follow(bad);
    EXPECT_EQ(verdict.result, c.expected);
    EXPECT_EQ(verdict.joint, c.joint);
    EXPECT_NE(f.controller.position(), bad.position.size() == 6 ? bad.position : before);
    // It brakes to rest within the limits from the last good setpoint.
    test::LimitChecker checker(f.limits, f.settings.cycle_s);
    for (int k = 0; k < 2000 && f.controller.status() != MotionStatus::Stopped; ++k) {
      f.controller.step();
      ASSERT_TRUE(checker.check(f.controller.position(), f.controller.velocity(),
                                f.controller.acceleration()))
          << checker.failure();
    }
    EXPECT_EQ(f.controller.status(), MotionStatus::Stopped);
  }
}

TEST(Follow, RefusesASetpointFasterThanTheTcpCap) {
  Follower f(0.005);
  // Within 12 cycles A2 moves the KR 5's TCP faster than 5 mm/s, within its own limits.
  FollowVerdict verdict;
  for (int k = 1; k <= 12 && verdict.result == FollowResult::Followed; ++k)
    verdict = f.controller.follow(f.ramp(1, 0.5 * f.limits.max_jerk[1], k));
  EXPECT_EQ(verdict.result, FollowResult::TcpTooFast);
  EXPECT_STREQ(followResultName(verdict.result), "tcp_too_fast");
}

}  // namespace
}  // namespace hg
