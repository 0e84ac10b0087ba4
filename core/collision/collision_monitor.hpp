#pragma once
/// The collision worker: a thread ("hg-collision") that reads the setpoint the motion layer
/// commands (ClearanceFeed::readPosition()), measures every clearance there with the
/// CollisionWorld and publishes the snapshot the 4 ms path scales the speed with, at
/// `rate_hz` (≥ 50 Hz; a query takes a few ms). It also keeps the smallest clearances seen and
/// the query times, for summaries and the viewport. With its world's snapshot it installs the
/// world's scan check for every controller cycle (setCycleCheck(), built beside the world:
/// CollisionScene) in the feed; stop() withdraws both.
///
/// Threading: start(), stop(), replaceWorld(), setCycleCheck(), world() and updateNow() from
/// the owner's thread;
/// setOperator(), latest() and statistics() from any thread. world() may be changed only while
/// stopped; a running worker is given a new world with replaceWorld().

#include <atomic>
#include <memory>
#include <mutex>
#include <thread>

#include "core/collision/collision_world.hpp"
#include "core/motion/clearance_feed.hpp"
#include "core/motion/cycle_clearance.hpp"

namespace hg {

struct CollisionMonitorSettings {
  double rate_hz = 100.0;  ///< queries per second (the worker sleeps between them)
};

struct CollisionStatistics {
  std::uint64_t queries = 0;
  double min_scene_m = std::numeric_limits<double>::infinity();  ///< smallest seen
  double min_self_m = std::numeric_limits<double>::infinity();
  double min_operator_m = std::numeric_limits<double>::infinity();
  double last_query_ms = 0.0, max_query_ms = 0.0, mean_query_ms = 0.0;
};

class CollisionMonitor {
 public:
  CollisionMonitor(std::unique_ptr<CollisionWorld> world, std::shared_ptr<ClearanceFeed> feed,
                   const CollisionMonitorSettings& settings = {});
  ~CollisionMonitor();
  CollisionMonitor(const CollisionMonitor&) = delete;
  CollisionMonitor& operator=(const CollisionMonitor&) = delete;

  /// Starts the worker thread (no-op when running).
  void start();
  /// Stops it and withdraws the snapshot (the motion layer stops scaling): for switching
  /// collision checking off, never for a rebuild (replaceWorld()).
  void stop();
  /// Swaps in `world` between two queries, running or not; the last snapshot (of the old world)
  /// stays published until the new world's first query, so the motion is guarded throughout.
  /// Returns the old world (destroy it off the cycle's path if it is large). The old world's
  /// cycle check is withdrawn at once: a check guards only the world it was built from.
  std::unique_ptr<CollisionWorld> replaceWorld(std::unique_ptr<CollisionWorld> world);
  /// The current world's scan check for every controller cycle: installed in the feed with the
  /// next query (while running); null withdraws it at once (returns once the cycle thread has
  /// left it).
  void setCycleCheck(std::shared_ptr<CycleClearanceCheck> check);
  /// The check set for the current world (null: none).
  std::shared_ptr<CycleClearanceCheck> cycleCheck() const;
  bool running() const { return m_thread.joinable(); }
  /// Where the operator is now: the next query moves the world's operator shapes there (and
  /// every later world's, after a replaceWorld()).
  void setOperator(const OperatorObstacles& obstacles);
  /// One query on the caller's thread for the feed's latest position (stepped tests, while
  /// stopped). False when no position was published yet.
  bool updateNow();

  /// The world; change it only while stopped.
  CollisionWorld& world() { return *m_world; }
  const CollisionWorld& world() const { return *m_world; }
  /// The report of the latest query (empty before the first).
  ClearanceReport latest() const;
  CollisionStatistics statistics() const;

 private:
  void run();
  bool queryOnce();

  std::unique_ptr<CollisionWorld> m_world;             // swapped under m_world_mutex
  mutable std::mutex m_world_mutex;                    // held by the worker for a whole query
  std::shared_ptr<CycleClearanceCheck> m_cycle_check;  // guarded by m_world_mutex
  std::shared_ptr<ClearanceFeed> m_feed;
  CollisionMonitorSettings m_settings;
  std::atomic<bool> m_running{false};
  std::thread m_thread;
  mutable std::mutex m_mutex;
  ClearanceReport m_latest;          // guarded by m_mutex
  CollisionStatistics m_statistics;  // guarded by m_mutex
  OperatorObstacles m_operator;      // guarded by m_mutex
};

}  // namespace hg
