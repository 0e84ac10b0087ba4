#include "core/motion/clearance_feed.hpp"

#include <thread>

#include "core/motion/cycle_clearance.hpp"

namespace hg {
namespace {

/// Seqlock writer: odd while writing; `fill(words)` stores the values (relaxed).
template <std::size_t N, class Fill>
void seqWrite(std::atomic<std::uint64_t>& seq, std::array<std::atomic<double>, N>& words,
              Fill fill) {
  const std::uint64_t s = seq.load(std::memory_order_relaxed);
  seq.store(s + 1, std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_release);
  fill(words);
  seq.store(s + 2, std::memory_order_release);
}

/// Seqlock reader: copies the words into `copy`; false when a write overlapped (or none yet).
template <std::size_t N>
bool seqRead(const std::atomic<std::uint64_t>& seq, const std::array<std::atomic<double>, N>& words,
             std::array<double, N>& copy, std::uint64_t& sequence) {
  const std::uint64_t before = seq.load(std::memory_order_acquire);
  if (before == 0 || (before & 1U) != 0) return false;
  for (std::size_t i = 0; i < N; ++i) copy[i] = words[i].load(std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_acquire);
  if (seq.load(std::memory_order_relaxed) != before) return false;
  sequence = before;
  return true;
}

void put(std::atomic<double>& word, double value) { word.store(value, std::memory_order_relaxed); }

}  // namespace

namespace {
void writeVerdict(std::atomic<std::uint64_t>& seq, std::array<std::atomic<double>, 5>& words,
                  const ClearanceVerdict& v) {
  seqWrite(seq, words, [&v](auto& w) {
    put(w[0], v.scale);
    put(w[1], v.blocked ? 1.0 : 0.0);
    put(w[2], static_cast<double>(v.object_a));
    put(w[3], static_cast<double>(v.object_b));
    put(w[4], v.distance_m);
  });
}

ClearanceVerdict readVerdictWords(const std::atomic<std::uint64_t>& seq,
                                  const std::array<std::atomic<double>, 5>& words) {
  std::array<double, 5> w{};
  std::uint64_t sequence = 0;
  for (int attempt = 0; attempt < 100; ++attempt) {
    if (!seqRead(seq, words, w, sequence)) {
      if (seq.load(std::memory_order_relaxed) == 0) return {};
      continue;
    }
    return {w[0], w[1] != 0.0, static_cast<int>(w[2]), static_cast<int>(w[3]), w[4]};
  }
  return {};
}

}  // namespace

ClearanceFeed::ClearanceFeed() = default;

void ClearanceFeed::publishPosition(const JointVector& q) {
  seqWrite(m_position_seq, m_position, [&q](auto& w) {
    put(w[0], static_cast<double>(q.size()));
    for (int i = 0; i < q.size(); ++i) put(w[1 + i], q[i]);
  });
}

bool ClearanceFeed::readPosition(JointVector& q) const {
  std::array<double, kMaxJoints + 1> copy{};
  std::uint64_t sequence = 0;
  for (int attempt = 0; attempt < 100; ++attempt) {
    if (!seqRead(m_position_seq, m_position, copy, sequence)) {
      if (m_position_seq.load(std::memory_order_relaxed) == 0) return false;
      continue;
    }
    const int n = static_cast<int>(copy[0]);
    q.resize(n);
    for (int i = 0; i < n; ++i) q[i] = copy[1 + i];
    return true;
  }
  return false;
}

void ClearanceFeed::publishSnapshot(const ClearanceSnapshot& s) {
  seqWrite(m_snapshot_seq, m_snapshot, [&s](auto& w) {
    put(w[0], s.valid ? 1.0 : 0.0);
    put(w[1], s.slow_down_m);
    put(w[2], s.reach_m);
    put(w[3], static_cast<double>(s.count) + 16.0 * static_cast<double>(s.q.size()));
    for (int i = 0; i < s.q.size(); ++i) put(w[4 + i], s.q[i]);
    for (int k = 0; k < s.count; ++k) {
      const ClearancePair& p = s.pairs[k];
      const int base = 4 + kMaxJoints + k * kPairWords;
      put(w[base], p.distance_m);
      put(w[base + 1], p.stop_m);
      put(w[base + 2], static_cast<double>(p.object_a));
      put(w[base + 3], static_cast<double>(p.object_b));
      put(w[base + 4], p.slow_down_m);
      put(w[base + 5], p.for_operator ? 1.0 : 0.0);
      for (int i = 0; i < p.gradient.size(); ++i) put(w[base + 6 + i], p.gradient[i]);
    }
  });
}

bool ClearanceFeed::readSnapshot(ClearanceSnapshot& out, std::uint64_t& out_sequence) const {
  if (m_snapshot_seq.load(std::memory_order_acquire) == out_sequence) return false;
  std::array<double, kSnapshotWords> w{};
  std::uint64_t sequence = 0;
  if (!seqRead(m_snapshot_seq, m_snapshot, w, sequence)) return false;
  const int packed = static_cast<int>(w[3]);
  const int dof = packed / 16;
  out.valid = w[0] != 0.0;
  out.slow_down_m = w[1];
  out.reach_m = w[2];
  out.count = packed % 16;
  out.q.resize(dof);
  for (int i = 0; i < dof; ++i) out.q[i] = w[4 + i];
  for (int k = 0; k < out.count; ++k) {
    ClearancePair& p = out.pairs[k];
    const int base = 4 + kMaxJoints + k * kPairWords;
    p.distance_m = w[base];
    p.stop_m = w[base + 1];
    p.object_a = static_cast<int>(w[base + 2]);
    p.object_b = static_cast<int>(w[base + 3]);
    p.slow_down_m = w[base + 4];
    p.for_operator = w[base + 5] != 0.0;
    p.gradient.resize(dof);
    for (int i = 0; i < dof; ++i) p.gradient[i] = w[base + 6 + i];
  }
  out_sequence = sequence;
  return true;
}

void ClearanceFeed::publishVerdict(const ClearanceVerdict& v) {
  const bool slow = v.scale < 1.0;
  if (slow && !m_was_slow) m_slowdowns.fetch_add(1, std::memory_order_relaxed);
  if (v.blocked && !m_was_blocked) {
    writeVerdict(m_stop_seq, m_stop, v);
    m_stops.fetch_add(1, std::memory_order_relaxed);
  }
  m_was_slow = slow;
  m_was_blocked = v.blocked;
  writeVerdict(m_verdict_seq, m_verdict, v);
}

ClearanceVerdict ClearanceFeed::readVerdict() const {
  return readVerdictWords(m_verdict_seq, m_verdict);
}

ClearanceVerdict ClearanceFeed::lastStop() const { return readVerdictWords(m_stop_seq, m_stop); }

void ClearanceFeed::installCycleCheck(std::shared_ptr<CycleClearanceCheck> check) {
  const std::lock_guard lock(m_check_mutex);
  CycleClearanceCheck* const old = m_check.exchange(check.get(), std::memory_order_seq_cst);
  // The reader publishes its hazard before it re-reads m_check: once the hazard is not `old`,
  // it never will be again.
  while (old != nullptr && old != check.get() &&
         m_check_in_use.load(std::memory_order_seq_cst) == old)
    std::this_thread::yield();
  m_check_owner.swap(check);  // the old check goes with `check`
}

bool ClearanceFeed::measureCycle(const JointVector& q, CycleClearance& out) {
  out.count = 0;
  CycleClearanceCheck* check = m_check.load(std::memory_order_seq_cst);
  while (true) {
    if (check == nullptr) {
      m_check_in_use.store(nullptr, std::memory_order_release);
      return false;
    }
    m_check_in_use.store(check, std::memory_order_seq_cst);
    CycleClearanceCheck* const again = m_check.load(std::memory_order_seq_cst);
    if (again == check) break;
    check = again;
  }
  check->measure(q, out);
  m_check_in_use.store(nullptr, std::memory_order_release);
  return true;
}

}  // namespace hg
