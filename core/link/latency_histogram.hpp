#pragma once
/// A fixed-bucket latency histogram for the cyclic path: record() costs a few instructions and
/// never allocates; percentiles are computed when someone asks.
///
/// Buckets: 1 µs wide below 1024 µs, then 64 per octave (1.6 % resolution) up to 2^34 µs.
/// A percentile is reported as the upper edge of its bucket (never below the true value),
/// capped at the exact maximum.
///
/// Threading: record() from one thread (the link's cycle thread); count(), percentile() and
/// max() from any thread (relaxed atomics: a reader may see a sample in count() before its
/// bucket). reset() must not run concurrently with record().

#include <array>
#include <atomic>
#include <cstdint>

namespace hg {

class LatencyHistogram {
 public:
  static constexpr int kLinearBuckets = 1024;  ///< 1 µs each
  static constexpr int kSubBuckets = 64;       ///< per octave above
  static constexpr int kOctaves = 24;          ///< 2^10 .. 2^34 µs
  static constexpr int kBucketCount = kLinearBuckets + kOctaves * kSubBuckets;

  LatencyHistogram() { reset(); }

  /// Adds one sample, µs (negative and NaN count as 0, huge ones land in the last bucket).
  void record(double latency_us);
  void reset();

  std::uint64_t count() const { return m_count.load(std::memory_order_relaxed); }
  /// The latency below which `fraction` (0..1) of the samples lie, µs; 0 without samples.
  double percentile(double fraction) const;
  /// Largest sample, µs.
  double max() const { return m_max_us.load(std::memory_order_relaxed); }

  /// Bucket of a latency (µs) and the bucket's upper edge (µs): exposed for the tests.
  static int bucketOf(double latency_us);
  static double upperEdge(int bucket);

 private:
  std::array<std::atomic<std::uint64_t>, kBucketCount> m_buckets;
  std::atomic<std::uint64_t> m_count{0};
  std::atomic<double> m_max_us{0.0};
};

}  // namespace hg
