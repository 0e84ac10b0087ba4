#pragma once
/// The clock of a link that keeps its own time (the simulator, ROS): absolute steady-clock
/// deadlines one cycle apart, so the cycle does not drift. After a late wake-up the next
/// deadlines catch up; after more than 25 missed cycles (a debugger, an overloaded machine) the
/// missed ones are counted and the schedule restarts.
///
/// Threading: one thread (the link's cycle thread).

#include <chrono>
#include <cstdint>
#include <thread>

namespace hg {

class CycleTimer {
 public:
  using Clock = std::chrono::steady_clock;

  /// When a wait() ended: the deadline it waited for, and the cycles given up before it.
  struct Tick {
    Clock::time_point deadline;
    std::uint64_t missed = 0;
  };

  explicit CycleTimer(double cycle_s)
      : m_period(
            std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(cycle_s))) {}

  /// Starts the schedule now (the first deadline is one cycle away).
  void start() {
    m_start = Clock::now();
    m_index = 0;
  }
  /// Sleeps until the next deadline.
  Tick wait() {
    ++m_index;
    Tick tick{deadline(), 0};
    std::this_thread::sleep_until(tick.deadline);
    const Clock::time_point woke = Clock::now();
    if (woke - tick.deadline > m_period * kMaxCatchUpCycles) {
      tick.missed = static_cast<std::uint64_t>((woke - tick.deadline) / m_period);
      m_index += tick.missed;
      tick.deadline = deadline();
    }
    return tick;
  }

 private:
  static constexpr int kMaxCatchUpCycles = 25;
  Clock::time_point deadline() const {
    return m_start + m_period * static_cast<Clock::rep>(m_index);
  }

  const Clock::duration m_period;
  Clock::time_point m_start;
  std::uint64_t m_index = 0;
};

}  // namespace hg
