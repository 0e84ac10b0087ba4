#include "core/session/session_events.hpp"

namespace hg {

void SessionEvents::post(SessionEvent::Kind kind, StopReason reason, std::string message,
                         std::optional<InputId> origin) {
  if (m_events.size() >= kMaxPending) m_events.erase(m_events.begin());
  m_events.push_back(SessionEvent{m_clock.now_s(), kind, reason, std::move(message), origin});
}

std::vector<SessionEvent> SessionEvents::take() {
  std::vector<SessionEvent> events;
  events.swap(m_events);
  return events;
}

}  // namespace hg
