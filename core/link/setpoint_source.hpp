#pragma once
/// Setpoint-stream mode of a robot link: instead of planning towards targets, the link's cycle
/// pulls one exact setpoint per cycle from a SetpointSource (e.g. a time-parameterised path,
/// core/trajectory/path_stream.hpp) and commands it unchanged. The online generator stays in
/// the loop as the safety filter (MotionController::follow()): a setpoint that breaks a limit is
/// refused, the source is told why and detached, and the generator brakes to its shortest stop.
/// It never reshapes a stream that keeps the limits.
///
/// Threading: attach() and detach() from the owner's (control) thread; next() and refused() run
/// on the link's cycle thread and must not block, allocate or throw. After detach() returns the
/// cycle never touches the source again (a hazard pointer: detach() waits at most for the cycle
/// that is using it), so the owner may then destroy it.

#include <atomic>

#include "core/motion/motion_controller.hpp"
#include "core/motion/setpoint.hpp"

namespace hg {

/// Supplies a link with one setpoint per cycle.
class SetpointSource {
 public:
  virtual ~SetpointSource() = default;
  /// The setpoint `cycle_s` after the previous one. False: the source has ended (nothing
  /// written); the link detaches it and holds its last setpoint.
  virtual bool next(double cycle_s, Setpoint& out) = 0;
  /// The link refused the setpoint of the last next() (or a stop was requested); it detaches
  /// the source and brakes. Called at most once per attachment.
  virtual void refused(const FollowVerdict& verdict) = 0;
};

/// A link's attachment point for one SetpointSource.
class SourceSlot {
 public:
  /// Owner thread: from the next cycle on, setpoints come from `source` (replacing any other).
  void attach(SetpointSource& source);
  /// Owner thread: back to targets; returns once the cycle no longer uses the source. The
  /// generator holds (and settles on) the last setpoint.
  void detach();
  /// True while a source is attached (a refusal or the source's end detaches it).
  bool attached() const { return m_source.load() != nullptr; }

  /// Cycle thread: one cycle in stream mode, if a source is attached: its next setpoint through
  /// controller.follow(), refused also when it leaves [lower, upper] (e.g. an RSI correction
  /// window) or when `stop_requested`. Returns false when no source is attached (the link then
  /// steps its generator as usual).
  bool cycle(MotionController& controller, double cycle_s, bool stop_requested,
             const JointVector& lower, const JointVector& upper);
  /// Cycle thread: ends the stream with `verdict` (e.g. the link restarted its session).
  void end(const FollowVerdict& verdict);

 private:
  std::atomic<SetpointSource*> m_source{nullptr};
  std::atomic<SetpointSource*> m_in_use{nullptr};
  Setpoint m_setpoint;  ///< cycle thread only
};

}  // namespace hg
