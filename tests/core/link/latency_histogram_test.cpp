// LatencyHistogram against exact order statistics of known samples.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "core/link/latency_histogram.hpp"

namespace hg {
namespace {

/// The exact quantile the histogram approximates: the ceil(p·n)-th smallest sample.
double exactQuantile(std::vector<double> samples, double p) {
  std::sort(samples.begin(), samples.end());
  const auto rank =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(p * samples.size())));
  return samples[rank - 1];
}

TEST(LatencyHistogram, BucketsAreContiguousAndOrdered) {
  double previous_edge = 0.0;
  for (int bucket = 0; bucket < LatencyHistogram::kBucketCount; ++bucket) {
    const double edge = LatencyHistogram::upperEdge(bucket);
    ASSERT_GT(edge, previous_edge) << bucket;
    // The bucket's lower edge maps back to it, its upper edge to the next one.
    ASSERT_EQ(LatencyHistogram::bucketOf(previous_edge), bucket) << previous_edge;
    if (bucket + 1 < LatencyHistogram::kBucketCount) {
      ASSERT_EQ(LatencyHistogram::bucketOf(edge), bucket + 1) << edge;
    }
    // Resolution: 1 µs below 1024 µs, 1/64 of the value above.
    ASSERT_LE(edge - previous_edge, std::max(1.0, previous_edge / 64.0) + 1e-9) << bucket;
    previous_edge = edge;
  }
  EXPECT_EQ(LatencyHistogram::bucketOf(-5.0), 0);
  EXPECT_EQ(LatencyHistogram::bucketOf(NAN), 0);
  EXPECT_EQ(LatencyHistogram::bucketOf(1e300), LatencyHistogram::kBucketCount - 1);
}

TEST(LatencyHistogram, PercentilesBoundTheExactQuantilesWithinABucket) {
  std::mt19937 rng(3);
  std::lognormal_distribution<double> latency(std::log(40.0), 0.8);  // µs, a long tail
  std::vector<double> samples;
  LatencyHistogram histogram;
  for (int i = 0; i < 200000; ++i) {
    samples.push_back(latency(rng));
    histogram.record(samples.back());
  }
  EXPECT_EQ(histogram.count(), samples.size());
  EXPECT_EQ(histogram.max(), *std::max_element(samples.begin(), samples.end()));
  for (const double p : {0.5, 0.9, 0.99, 0.999, 1.0}) {
    const double exact = exactQuantile(samples, p);
    const double reported = histogram.percentile(p);
    EXPECT_GE(reported, exact) << p;  // never optimistic
    EXPECT_LE(reported, exact + std::max(1.0, exact / 64.0) + 1e-9) << p;
  }
  EXPECT_EQ(histogram.percentile(1.0), histogram.max());
}

TEST(LatencyHistogram, EmptyAndReset) {
  LatencyHistogram histogram;
  EXPECT_EQ(histogram.percentile(0.5), 0.0);
  histogram.record(10.5);
  histogram.record(3000.0);
  EXPECT_EQ(histogram.percentile(0.5), 11.0);
  EXPECT_EQ(histogram.percentile(0.99), 3000.0);  // capped at the exact maximum
  histogram.reset();
  EXPECT_EQ(histogram.count(), 0u);
  EXPECT_EQ(histogram.max(), 0.0);
}

}  // namespace
}  // namespace hg
