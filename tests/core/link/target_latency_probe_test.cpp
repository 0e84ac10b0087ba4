// The end-to-end latency probe on the cyclic core (target_latency_probe.hpp), with the loopback
// link stepped by hand: a target stamped with a known arrival is recorded at the first cycle
// whose command it changed, within the bracket of the clock read just before and after that
// cycle; targets that change nothing, refused targets and unstamped targets record nothing.
#include <gtest/gtest.h>

#include "tests/core/link/loopback_link.hpp"
#include "tests/support/error_text.hpp"
#include "tests/support/robots.hpp"

namespace hg {
namespace {

const KinematicModel& kr5() { return test::kr5().kinematics; }

test::LoopbackLinkSettings stepped() {
  test::LoopbackLinkSettings settings;
  settings.start = kr5().clampToLimits(Eigen::VectorXd::Zero(kr5().dof()));
  return settings;
}

/// The histogram reports a bucket's upper edge: 1 µs wide below 1024 µs, 1/64 octave above.
double bucketSlack_us(double us) { return us < 1024 ? 1.0 : us / 64.0; }

TEST(TargetLatencyProbe, AKnownDelayIsRecordedAtTheFirstChangedCommand) {
  for (const double delay_s : {0.0005, 0.004, 0.020}) {
    test::LoopbackLink link(kr5(), stepped());  // one histogram per delay
    ASSERT_EQ(test::errorText(link.connect()), "");
    link.step();  // at rest: the probe has seen the command
    const TargetLatencyProbe& probe = link.latencyProbe();
    const double arrival_s = TargetLatencyProbe::nowSeconds() - delay_s;
    link.latencyProbe().stampNext(arrival_s);
    JointVector target = stepped().start;
    target[0] += 0.3 + delay_s;
    ASSERT_TRUE(link.setTarget(target));
    const std::uint64_t before = probe.latency().count();
    ASSERT_EQ(before, 0u);
    const double t0 = TargetLatencyProbe::nowSeconds();
    link.step();  // delivers the target; the generator's first step changes the command
    const double t1 = TargetLatencyProbe::nowSeconds();
    ASSERT_EQ(probe.latency().count(), before + 1) << "delay " << delay_s;
    const double low_us = 1e6 * (t0 - arrival_s), high_us = 1e6 * (t1 - arrival_s);
    EXPECT_GE(probe.latency().max(), low_us) << "the answer comes after the arrival";
    EXPECT_LE(probe.latency().percentile(1.0), high_us + bucketSlack_us(high_us));
    EXPECT_GE(low_us, 1e6 * delay_s);
    for (int k = 0; k < 50; ++k) link.step();
    EXPECT_EQ(probe.latency().count(), before + 1) << "recorded once per target";
  }
}

TEST(TargetLatencyProbe, TargetsThatChangeNothingOrAreRefusedRecordNothing) {
  test::LoopbackLink link(kr5(), stepped());
  ASSERT_EQ(test::errorText(link.connect()), "");
  for (int k = 0; k < 3; ++k) link.step();
  TargetLatencyProbe& probe = link.latencyProbe();

  probe.stampNext(TargetLatencyProbe::nowSeconds());
  ASSERT_TRUE(link.setTarget(stepped().start));  // where it stands: no command changes
  for (int k = 0; k < 10; ++k) link.step();
  EXPECT_EQ(probe.latency().count(), 0u);

  JointVector bad = stepped().start;
  bad[2] = NAN;
  probe.stampNext(TargetLatencyProbe::nowSeconds());
  EXPECT_FALSE(link.setTarget(bad));  // refused: its stamp is used up with it
  JointVector target = stepped().start;
  target[1] += 0.2;
  ASSERT_TRUE(link.setTarget(target));  // unstamped
  for (int k = 0; k < 10; ++k) link.step();
  EXPECT_EQ(probe.latency().count(), 0u);

  // Two stamped targets before one cycle: the newer one's arrival counts, once.
  const double older_s = TargetLatencyProbe::nowSeconds() - 1.0;
  probe.stampNext(older_s);
  target[1] -= 0.4;
  ASSERT_TRUE(link.setTarget(target));
  const double newer_s = TargetLatencyProbe::nowSeconds();
  probe.stampNext(newer_s);
  target[1] -= 0.1;
  ASSERT_TRUE(link.setTarget(target));
  link.step();
  EXPECT_EQ(probe.latency().count(), 1u);
  EXPECT_LT(probe.latency().max(), 1e6 * 0.5) << "the newer arrival, not the superseded one";
}

}  // namespace
}  // namespace hg
