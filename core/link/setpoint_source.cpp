#include "core/link/setpoint_source.hpp"

#include <thread>

namespace hg {

void SourceSlot::attach(SetpointSource& source) {
  detach();
  m_source.store(&source);
}

void SourceSlot::detach() {
  SetpointSource* const old = m_source.exchange(nullptr);
  if (old == nullptr) return;
  while (m_in_use.load() == old) std::this_thread::yield();  // at most one cycle's next()
}

void SourceSlot::end(const FollowVerdict& verdict) {
  SetpointSource* const source = m_source.load();
  if (source == nullptr) return;
  m_in_use.store(source);
  if (m_source.load() == source) {
    source->refused(verdict);
    SetpointSource* expected = source;
    m_source.compare_exchange_strong(expected, nullptr);
  }
  m_in_use.store(nullptr);
}

bool SourceSlot::cycle(MotionController& controller, double cycle_s, bool stop_requested,
                       const JointVector& lower, const JointVector& upper) {
  SetpointSource* const source = m_source.load();
  if (source == nullptr) return false;
  m_in_use.store(source);
  if (m_source.load() != source) {  // detached meanwhile
    m_in_use.store(nullptr);
    return false;
  }
  const auto end = [&](const FollowVerdict* verdict) {
    if (verdict != nullptr) source->refused(*verdict);
    SetpointSource* expected = source;
    m_source.compare_exchange_strong(expected, nullptr);
    m_in_use.store(nullptr);
  };
  if (stop_requested) {
    const FollowVerdict verdict{FollowResult::StopRequested, -1};
    end(&verdict);
    controller.requestStop();
    controller.step();
    return true;
  }
  if (!source->next(cycle_s, m_setpoint)) {
    end(nullptr);
    controller.step();  // holds the last setpoint
    return true;
  }
  FollowVerdict verdict;
  const JointVector& q = m_setpoint.position;
  if (q.size() == lower.size() && q.size() == upper.size())
    for (int i = 0; i < q.size() && verdict.result == FollowResult::Followed; ++i)
      if (!(q[i] >= lower[i] && q[i] <= upper[i])) verdict = {FollowResult::OutsideLimits, i};
  if (verdict.result == FollowResult::Followed) {
    verdict = controller.follow(m_setpoint);
  } else {
    controller.requestStop();
    controller.step();
  }
  if (verdict.result != FollowResult::Followed)
    end(&verdict);
  else
    m_in_use.store(nullptr);
  return true;
}

}  // namespace hg
