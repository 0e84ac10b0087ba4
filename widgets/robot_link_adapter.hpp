#pragma once
/// The GUI's robot link: connects the simulated robot or KUKA RSI through the one link factory
/// (core/session/link_factory.hpp) into the controller's Session, follows the link's state and
/// logs its changes. In tests the simulated robot may be stepped (SessionControllerOptions).
///
/// Threading: GUI thread only; the link runs its own cycle thread behind the RobotLink contract.

#include <QObject>
#include <QString>
#include <string>

#include "core/link/robot_link.hpp"
#include "core/session/link_factory.hpp"

namespace hg {

class SessionController;
class SimulatedLink;

class RobotLinkAdapter : public QObject {
  Q_OBJECT

 public:
  /// `owner` holds the Session and outlives this adapter.
  explicit RobotLinkAdapter(SessionController& owner);

  /// Connects the link `spec` names, replacing any; false with `error` (also logged).
  bool connectTo(const LinkSpec& spec, std::string& error);
  /// The simulated robot, starting at the commanded joints.
  bool connectSimulated(std::string& error);
  /// A KUKA RSI link serving HOST:PORT.
  bool connectRsi(const std::string& host, int port, std::string& error);
  /// Drops the robot link; the session runs on without a robot.
  void disconnectRobot();
  bool connected() const;
  bool isSimulated() const { return connected() && m_spec.kind == LinkSpec::Kind::Simulated; }
  /// "Simulated robot", "KUKA RSI host:port" or "No robot".
  QString name() const;
  /// The link as a --robot value: "sim", "rsi:HOST:PORT" or "none".
  QString specText() const;
  /// The link spec of the last connection (meaningful while connected()).
  const LinkSpec& spec() const { return m_spec; }
  /// The RSI controller's cycle (0.004 or 0.012 s) used by the next RSI connection.
  double rsiCycle() const { return m_rsi_cycle_s; }
  void setRsiCycle(double cycle_s) { m_rsi_cycle_s = cycle_s; }
  /// The state as of the last poll.
  LinkStatus status() const { return m_status; }
  LinkStatistics statistics() const;
  /// Advances the stepped simulated robot by one generator cycle; false unless the link is the
  /// simulated robot built with SessionControllerOptions::sim_real_time = false.
  bool stepSimulation();

 signals:
  /// The link is about to be detached or replaced: drop everything that points into it.
  void aboutToChangeLink();
  void linkChanged();

 private:
  friend class SessionController;
  /// Reads the link's state; logs and signals a change.
  void poll();
  /// The controller replaced its Session (the old one took its link along).
  void sessionReplaced();

  SessionController& m_owner;
  LinkSpec m_spec;
  SimulatedLink* m_stepped = nullptr;  ///< the stepped simulated robot, owned by the session
  LinkStatus m_status;
  double m_rsi_cycle_s = 0.004;
};

}  // namespace hg
