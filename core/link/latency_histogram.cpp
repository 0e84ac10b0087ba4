#include "core/link/latency_histogram.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace hg {

int LatencyHistogram::bucketOf(double latency_us) {
  if (!(latency_us > 0.0)) return 0;
  if (latency_us < kLinearBuckets) return static_cast<int>(latency_us);
  constexpr double kTop = static_cast<double>(std::uint64_t{1} << (10 + kOctaves));
  if (latency_us >= kTop) return kBucketCount - 1;
  const auto value = static_cast<std::uint64_t>(latency_us);
  const int octave = std::bit_width(value) - 1;  // ≥ 10
  const int sub = static_cast<int>((value >> (octave - 6)) & (kSubBuckets - 1));
  return kLinearBuckets + (octave - 10) * kSubBuckets + sub;
}

double LatencyHistogram::upperEdge(int bucket) {
  if (bucket < kLinearBuckets) return bucket + 1.0;
  const int octave = 10 + (bucket - kLinearBuckets) / kSubBuckets;
  const int sub = (bucket - kLinearBuckets) % kSubBuckets;
  return std::ldexp(static_cast<double>(kSubBuckets + sub + 1), octave - 6);
}

void LatencyHistogram::record(double latency_us) {
  if (!(latency_us > 0.0)) latency_us = 0.0;
  m_buckets[bucketOf(latency_us)].fetch_add(1, std::memory_order_relaxed);
  if (latency_us > m_max_us.load(std::memory_order_relaxed))
    m_max_us.store(latency_us, std::memory_order_relaxed);
  m_count.fetch_add(1, std::memory_order_relaxed);
}

void LatencyHistogram::reset() {
  for (auto& bucket : m_buckets) bucket.store(0, std::memory_order_relaxed);
  m_count.store(0, std::memory_order_relaxed);
  m_max_us.store(0.0, std::memory_order_relaxed);
}

double LatencyHistogram::percentile(double fraction) const {
  const std::uint64_t total = count();
  if (total == 0) return 0.0;
  fraction = std::clamp(fraction, 0.0, 1.0);
  const auto rank = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::ceil(fraction * static_cast<double>(total))));
  std::uint64_t seen = 0;
  for (int bucket = 0; bucket < kBucketCount; ++bucket) {
    seen += m_buckets[bucket].load(std::memory_order_relaxed);
    if (seen >= rank) return std::min(upperEdge(bucket), max());
  }
  return max();
}

}  // namespace hg
