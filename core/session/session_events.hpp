#pragma once
/// The session's events as its parts say them: one queue, stamped with the session's clock,
/// that the driver empties once per step (Session::takeEvents()). Bounded: a driver that never
/// reads does not grow it (the oldest go first).
///
/// Threading: the session's owner thread, like the Session.

#include <optional>
#include <string>
#include <vector>

#include "core/session/session_clock.hpp"
#include "core/session/session_types.hpp"

namespace hg {

class SessionEvents {
 public:
  /// `clock` stamps every event and must outlive the queue.
  explicit SessionEvents(const SessionClock& clock) : m_clock(clock) {}
  SessionEvents(const SessionEvents&) = delete;
  SessionEvents& operator=(const SessionEvents&) = delete;

  /// Queues one event at the clock's now.
  void post(SessionEvent::Kind kind, StopReason reason, std::string message,
            std::optional<InputId> origin = std::nullopt);
  /// The events since the last call, oldest first.
  std::vector<SessionEvent> take();
  /// The session's clock, s.
  double now_s() const { return m_clock.now_s(); }

  /// The most events kept between two take()s.
  static constexpr std::size_t kMaxPending = 1000;

 private:
  const SessionClock& m_clock;
  std::vector<SessionEvent> m_events;
};

}  // namespace hg
