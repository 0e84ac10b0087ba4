#pragma once
/// The clock a Session reads for its safety rules (the input watchdog, event stamps, recording).
/// Real drivers use the steady clock; tests inject a ManualSessionClock and step the simulated
/// robot with it, so every timing rule is tested without sleeping.

#include <chrono>

namespace hg {

class SessionClock {
 public:
  virtual ~SessionClock() = default;
  /// Seconds on a monotonic clock (any origin).
  virtual double now_s() const = 0;
};

/// std::chrono::steady_clock in seconds.
class SteadySessionClock final : public SessionClock {
 public:
  double now_s() const override {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
};

/// A clock that moves only when told to (tests).
class ManualSessionClock final : public SessionClock {
 public:
  double now_s() const override { return m_now_s; }
  void advance(double seconds) { m_now_s += seconds; }
  void set(double seconds) { m_now_s = seconds; }

 private:
  double m_now_s = 0.0;
};

}  // namespace hg
