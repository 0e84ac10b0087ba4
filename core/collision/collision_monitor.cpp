#include "core/collision/collision_monitor.hpp"

#include <pthread.h>

#include <chrono>

namespace hg {

using Clock = std::chrono::steady_clock;

CollisionMonitor::CollisionMonitor(std::unique_ptr<CollisionWorld> world,
                                   std::shared_ptr<ClearanceFeed> feed,
                                   const CollisionMonitorSettings& settings)
    : m_world(std::move(world)), m_feed(std::move(feed)), m_settings(settings) {}

CollisionMonitor::~CollisionMonitor() { stop(); }

void CollisionMonitor::start() {
  if (m_thread.joinable()) return;
  m_running.store(true, std::memory_order_release);
  m_thread = std::thread([this] { run(); });
}

void CollisionMonitor::stop() {
  m_running.store(false, std::memory_order_release);
  if (m_thread.joinable()) m_thread.join();
  m_feed->publishSnapshot(ClearanceSnapshot{});  // invalid: the motion layer stops scaling
  m_feed->installCycleCheck(nullptr);
}

bool CollisionMonitor::updateNow() { return queryOnce(); }

std::unique_ptr<CollisionWorld> CollisionMonitor::replaceWorld(
    std::unique_ptr<CollisionWorld> world) {
  const std::lock_guard lock(m_world_mutex);
  std::swap(m_world, world);
  m_cycle_check.reset();
  m_feed->installCycleCheck(nullptr);
  return world;
}

void CollisionMonitor::setCycleCheck(std::shared_ptr<CycleClearanceCheck> check) {
  const std::lock_guard lock(m_world_mutex);
  m_cycle_check = std::move(check);
  if (!m_cycle_check) m_feed->installCycleCheck(nullptr);
}

std::shared_ptr<CycleClearanceCheck> CollisionMonitor::cycleCheck() const {
  const std::lock_guard lock(m_world_mutex);
  return m_cycle_check;
}

bool CollisionMonitor::queryOnce() {
  JointVector q;
  if (!m_feed->readPosition(q)) return false;
  const Eigen::VectorXd qd = q;
  const auto start = Clock::now();
  std::unique_lock world_lock(m_world_mutex);
  {
    const std::lock_guard lock(m_mutex);
    m_world->setOperator(m_operator);
  }
  ClearanceReport report = m_world->query(qd);
  m_feed->publishSnapshot(m_world->snapshot(report, qd));
  m_feed->installCycleCheck(m_cycle_check);  // with its world's snapshot
  world_lock.unlock();
  const double ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  const std::lock_guard lock(m_mutex);
  CollisionStatistics& s = m_statistics;
  ++s.queries;
  s.min_scene_m = std::min(s.min_scene_m, report.scene_m);
  s.min_self_m = std::min(s.min_self_m, report.self_m);
  s.min_operator_m = std::min(s.min_operator_m, report.operator_m);
  s.last_query_ms = ms;
  s.max_query_ms = std::max(s.max_query_ms, ms);
  s.mean_query_ms += (ms - s.mean_query_ms) / static_cast<double>(s.queries);
  m_latest = std::move(report);
  return true;
}

void CollisionMonitor::run() {
  pthread_setname_np(pthread_self(), "hg-collision");
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / std::max(m_settings.rate_hz, 1.0)));
  auto next = Clock::now();
  while (m_running.load(std::memory_order_acquire)) {
    queryOnce();
    next += period;
    const auto now = Clock::now();
    if (next < now) next = now;  // a slow query: go on at once, never in a burst
    std::this_thread::sleep_until(next);
  }
}

void CollisionMonitor::setOperator(const OperatorObstacles& obstacles) {
  const std::lock_guard lock(m_mutex);
  m_operator = obstacles;
}

ClearanceReport CollisionMonitor::latest() const {
  const std::lock_guard lock(m_mutex);
  return m_latest;
}

CollisionStatistics CollisionMonitor::statistics() const {
  const std::lock_guard lock(m_mutex);
  return m_statistics;
}

}  // namespace hg
