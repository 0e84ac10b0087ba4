#pragma once
/// The GUI's robot link: connects the simulated robot or KUKA RSI through the one link factory
/// (core/session/link_factory.hpp) into the app's Session, follows the link's state and logs its
/// changes, keeps the TCP speed cap and runs the Session's recorder. In tests the simulated robot
/// may be stepped (SessionControllerOptions).
///
/// Threading: GUI thread only; the link runs its own cycle thread behind the RobotLink contract.

#include <QObject>
#include <QString>
#include <optional>
#include <string>

#include "core/link/robot_link.hpp"
#include "core/session/link_factory.hpp"
#include "core/trajectory/recorder.hpp"

namespace hg {

class SimulatedLink;
struct SessionSlot;

class RobotLinkAdapter : public QObject {
  Q_OBJECT

 public:
  /// `slot` holds the Session and outlives this adapter; `sim_real_time` false: the simulated
  /// robot moves only when stepped.
  RobotLinkAdapter(SessionSlot& slot, bool sim_real_time, QObject* parent = nullptr);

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

  /// TCP speed cap in m/s (≤ 0: off), applied to the link now and at every connect.
  double tcpSpeedCap() const { return m_tcp_cap_mps; }
  void setTcpSpeedCap(double cap_mps);

  /// Starts the Session's recorder tap (fed by the controller's poll); false with `error` on bad
  /// settings.
  bool startRecording(const RecorderSettings& settings, std::string& error);
  /// Ends the recording; nullopt when none runs.
  std::optional<Trajectory> stopRecording();
  bool recording() const;
  /// The waypoints of the running recording so far (0 when none runs).
  std::size_t recordedWaypoints() const;

  /// Reads the link's state; logs and signals a change (SessionController::poll()).
  void poll();
  /// The Session switched robots (SessionController::loadModel()): it detached the link.
  void robotSwitched();

 signals:
  /// The link is about to be detached or replaced: drop everything that points into it.
  void aboutToChangeLink();
  void linkChanged();
  void speedCapChanged();
  /// A line for the session log (SessionController::Level).
  void message(int level, const QString& text);

 private:
  SessionSlot& m_slot;
  bool m_sim_real_time = true;
  LinkSpec m_spec;
  SimulatedLink* m_stepped = nullptr;  ///< the stepped simulated robot, owned by the session
  LinkStatus m_status;
  double m_rsi_cycle_s = 0.004;
  double m_tcp_cap_mps = 0.25;
};

}  // namespace hg
