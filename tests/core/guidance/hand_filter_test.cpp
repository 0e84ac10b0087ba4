// Input conditioning: bad frames are ignored and counted; the One Euro filter's jitter
// reduction at rest and lag at 0.5 m/s (figures printed for the README).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "core/guidance/hand_filter.hpp"

namespace hg {
namespace {

TEST(HandFilter, RejectsNotFiniteAndJumpsAndCountsThem) {
  HandFilter filter;
  Eigen::Vector3d out;
  EXPECT_EQ(filter.filter(0.0, Eigen::Vector3d(0, 0, 1), out), HandSample::Accepted);
  EXPECT_EQ(filter.filter(0.01, Eigen::Vector3d(std::nan(""), 0, 1), out), HandSample::NotFinite);
  EXPECT_EQ(filter.filter(0.02, Eigen::Vector3d(0.2, 0, 1), out), HandSample::Jump);
  EXPECT_EQ(filter.filter(0.03, Eigen::Vector3d(0.01, 0, 1), out), HandSample::Accepted);
  EXPECT_EQ(out, Eigen::Vector3d(0.01, 0, 1));  // filter off: passes through exactly
  EXPECT_EQ(filter.rejectedNotFinite(), 1u);
  EXPECT_EQ(filter.rejectedJumps(), 1u);
}

struct FilterFigures {
  double raw_jitter_mm, filtered_jitter_mm, lag_mm;
};

FilterFigures measure(const HandFilterSettings& settings) {
  HandFilter filter(settings);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.002);  // 2 mm tracking noise, 60 Hz
  const double dt = 1.0 / 60;
  Eigen::Vector3d out;
  double raw_sq = 0, filtered_sq = 0;
  int n = 0;
  for (int i = 0; i < 600; ++i) {  // 10 s at rest
    const Eigen::Vector3d raw(noise(rng), noise(rng), noise(rng));
    filter.filter(i * dt, raw, out);
    if (i < 60) continue;
    raw_sq += raw.squaredNorm();
    filtered_sq += out.squaredNorm();
    ++n;
  }
  double lag = 0;
  int m = 0;
  for (int i = 0; i < 180; ++i) {  // then 3 s at 0.5 m/s along x, noise-free
    const double t = (600 + i) * dt;
    const Eigen::Vector3d raw(0.5 * i * dt, 0, 0);
    filter.filter(t, raw, out);
    if (i < 60) continue;
    lag += (raw - out).norm();
    ++m;
  }
  return {1000 * std::sqrt(raw_sq / n), 1000 * std::sqrt(filtered_sq / n), 1000 * lag / m};
}

TEST(HandFilter, OneEuroReducesJitterAtRestWithBoundedLag) {
  HandFilterSettings settings;
  settings.one_euro = true;
  const FilterFigures f = measure(settings);
  std::printf(
      "one-euro (min_cutoff %.1f Hz, beta %.2f): jitter at rest %.2f mm -> %.2f mm, "
      "lag at 0.5 m/s %.1f mm\n",
      settings.min_cutoff_hz, settings.beta, f.raw_jitter_mm, f.filtered_jitter_mm, f.lag_mm);
  EXPECT_LT(f.filtered_jitter_mm, 0.5 * f.raw_jitter_mm);
  EXPECT_LT(f.lag_mm, 25.0);
  HandFilterSettings off;
  const FilterFigures none = measure(off);
  EXPECT_NEAR(none.filtered_jitter_mm, none.raw_jitter_mm, 1e-9);
  EXPECT_NEAR(none.lag_mm, 0.0, 1e-9);
}

TEST(HandFilter, DeadbandSuppressesTremorAndFollowsRealMotion) {
  HandFilterSettings settings;
  settings.deadband_m = 0.005;
  HandFilter filter(settings);
  Eigen::Vector3d out;
  filter.filter(0, Eigen::Vector3d::Zero(), out);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> tremor(-0.002, 0.002);
  for (int i = 1; i < 100; ++i) {
    filter.filter(i * 0.01, Eigen::Vector3d(tremor(rng), tremor(rng), tremor(rng)), out);
    EXPECT_EQ(out, Eigen::Vector3d::Zero());
  }
  filter.filter(1.0, Eigen::Vector3d(0.04, 0, 0), out);
  EXPECT_NEAR(out.x(), 0.035, 1e-12);  // trails by the deadband
}

}  // namespace
}  // namespace hg
