#pragma once
/// How commands cross from the callers' threads to a link's cycle thread: a few words behind a
/// mutex that posters hold for one copy, and that the cycle thread only ever try-locks, so the
/// answer path never waits (a command that meets a held lock lands one cycle later). Nothing
/// allocates: JointVector stores its values inline.
///
/// Threading: post*() from any thread; deliver() and discardPending() from the cycle thread
/// only (or the thread that steps a stepped link).

#include <cstdint>
#include <mutex>

#include "core/motion/joint_vector.hpp"

namespace hg {

class MotionController;

class CommandMailbox {
 public:
  explicit CommandMailbox(double tcp_speed_cap_mps);

  /// `arrival_s` (steady clock, s; 0: none) stamps what the target answers, e.g. a hand message's
  /// arrival, for the latency probe (target_latency_probe.hpp).
  void postTarget(const JointVector& target, double arrival_s = 0.0);
  void postStop();
  void postVelocityScale(double scale);
  void postTcpSpeedCap(double cap_mps);

  /// Hands what arrived since the last delivery to `controller`, in the order it was posted;
  /// targets are first clamped into [lower, upper] (e.g. a correction window). Returns true
  /// when that clamp changed the target. Never waits.
  bool deliver(MotionController& controller, const JointVector& lower, const JointVector& upper);
  /// True when the last deliver() passed on a stop request (cycle thread).
  bool deliveredStop() const { return m_delivered_stop; }
  /// True when the last deliver() passed on a new target (cycle thread).
  bool deliveredTarget() const { return m_delivered_target; }
  /// That target's arrival stamp; 0 when it had none (cycle thread).
  double deliveredArrival() const { return m_delivered_arrival_s; }
  /// Forgets pending targets and stops (a restart holds at the new start pose); keeps the
  /// velocity scale and the TCP cap. Waits for the lock (rare: only at restarts).
  void discardPending();

 private:
  struct Commands {
    JointVector target;
    double target_arrival_s = 0.0;   ///< the latest target's arrival stamp (0: none)
    std::uint64_t target_event = 0;  ///< event number of the latest target (0: none)
    std::uint64_t stop_event = 0;    ///< event number of the latest stop request
    std::uint64_t events = 0;        ///< posts so far
    double velocity_scale = 1.0;
    double tcp_speed_cap_mps = 0.0;
  };

  std::mutex m_mutex;
  Commands m_posted;                   ///< guarded by m_mutex
  Commands m_delivered;                ///< cycle thread only: what the controller has
  Commands m_snapshot;                 ///< cycle thread only: scratch copy
  bool m_delivered_stop = false;       ///< cycle thread only
  bool m_delivered_target = false;     ///< cycle thread only
  double m_delivered_arrival_s = 0.0;  ///< cycle thread only
};

}  // namespace hg
