#pragma once
/// Runs a Session for a driver, the same way in every driver that moves a robot
/// (`handguide-cli serve`, `trajectory replay`, `rsi-link`, the desktop app):
/// - start() turns a SessionSetup into the running pipeline: it builds the robot link the setup
///   names (link_factory.hpp) and attaches it, applies the placement and hands the scan to the
///   collision scene;
/// - step(), from the driver's loop or timer at ≥ 50 Hz, ticks the session (watchdog, link,
///   recorder), keeps the collision scene in step with the robot's place (CollisionScene) and
///   hands the session's events to every observer (headset hub, ROS node, the app's Qt
///   bridge, the CLI's printer), in the order they were added;
/// - stopSmoothly() and atRest() are the ending every driver shares (SIGINT, SIGTERM, the end
///   of a run): a jerk-limited stop, then wait until the robot rests.
///
/// Threading: the session's owner thread only, like the Session. The runner refers to the
/// session (which must outlive it) and owns the collision scene.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/session/collision_scene.hpp"
#include "core/session/session.hpp"
#include "core/session/session_setup.hpp"

namespace hg {

class SessionRunner {
 public:
  using Observer = std::function<void(const std::vector<SessionEvent>&)>;

  explicit SessionRunner(Session& session, const CollisionWorldSettings& collision = {});
  ~SessionRunner();
  SessionRunner(const SessionRunner&) = delete;
  SessionRunner& operator=(const SessionRunner&) = delete;

  /// Attaches the setup's robot link, applies its placement (a manual one wins over a restored
  /// registration) and collision setting, and loads its scan into the collision scene. The
  /// error names the option and the problem when the setup is invalid, the link cannot start
  /// or the scan cannot be read; nothing is left half-attached then.
  Result<void> start(const SessionSetup& setup);
  /// Builds the link `spec` names with the session's motion settings and attaches it
  /// (replacing any other). Returns the attached link, for what only its kind offers (stepping a
  /// simulated robot in a test, RSI's own counters); commands go through the session. The
  /// link's error when it cannot be built or started.
  Result<RobotLink*> attach(const LinkSpec& spec, const LinkFactoryOptions& options);
  /// Stops and drops the robot link.
  void detach();

  /// Adds an observer of every step's events.
  void addObserver(Observer observer);
  /// One step of the driver's loop; returns the events it handed out.
  std::vector<SessionEvent> step();

  /// A smooth jerk-limited stop of whatever moves (a replay's stream included).
  void stopSmoothly(StopReason reason = StopReason::StopCommand);
  /// The robot rests: no link, a link not exchanging cycles and braked, or a settled robot.
  bool atRest() const;

  Session& session() { return m_session; }
  const Session& session() const { return m_session; }
  CollisionScene& scene() { return m_scene; }
  const CollisionScene& scene() const { return m_scene; }

 private:
  Session& m_session;
  CollisionScene m_scene;
  std::vector<Observer> m_observers;
};

}  // namespace hg
