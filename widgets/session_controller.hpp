#pragma once
/// The GUI's one owner of the core Session: loads models and scans, connects the robot link,
/// polls the link's state and tells panels and the viewport what changed. Every Session call the
/// GUI makes goes through here, so panels stay in step with each other and with the robot.
///
/// Threading: GUI thread only. The link runs its own cycle thread; poll() (on a 60 Hz timer)
/// reads its state through the RobotLink contract. Tests inject a ManualSessionClock and the
/// stepped simulated robot (SessionControllerOptions) and drive both with stepSimulation().

#include <QObject>
#include <QStringList>
#include <QTimer>
#include <deque>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/session/session.hpp"
#include "widgets/scan_data.hpp"

namespace hg {

class SimulatedLink;

enum class GuidanceMode { LinkPushPull, EndEffectorDrag };

/// The registration seed (the paper's cube the user places on the robot base): base origin in
/// the world frame and the rotation about world z.
struct SeedPose {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;

  Eigen::Isometry3d T_world_seed() const;
};

/// One recent hand sample, for the viewport's tracer.
struct HandTracePoint {
  double time_s = 0.0;
  Eigen::Vector3d position_base = Eigen::Vector3d::Zero();
  int held_frame = -1;
};

struct SessionControllerOptions {
  /// The session's clock (the input watchdog, event stamps); null: the steady clock. Must
  /// outlive the controller.
  const SessionClock* clock = nullptr;
  bool sim_real_time = true;  ///< false: the simulated robot moves only on stepSimulation()
  bool poll_timer = true;     ///< false: nothing polls the session but the caller (tests)
};

class SessionController : public QObject {
  Q_OBJECT

 public:
  enum Level { Info, Warning, Error };

  explicit SessionController(QObject* parent = nullptr);
  explicit SessionController(const SessionControllerOptions& options, QObject* parent = nullptr);
  ~SessionController() override;

  /// Loads a .urdf/.xacro model and rebuilds the session (reconnecting the simulated robot if
  /// one was connected). On failure the old session stays and `error` says why.
  bool loadModel(const std::filesystem::path& file,
                 const std::vector<std::filesystem::path>& package_paths, std::string& error);
  bool hasSession() const { return m_session != nullptr; }
  Session* session() { return m_session.get(); }
  const Session* session() const { return m_session.get(); }
  const std::filesystem::path& modelFile() const { return m_model_file; }

  /// Connects the simulated robot (real time, starting at home). Replaces any link.
  bool connectSimulated(std::string& error);
  /// Connects a KUKA RSI link serving HOST:PORT; false with a message when unavailable.
  bool connectRsi(const std::string& host, int port, std::string& error);
  /// Advances the stepped simulated robot by one generator cycle; false unless the link is the
  /// simulated robot built with sim_real_time = false.
  bool stepSimulation();
  /// Drops the robot link; the session runs on without a robot.
  void disconnectRobot();
  bool isSimulated() const { return m_session && m_session->hasLink() && m_simulated; }
  /// "Simulated robot", "KUKA RSI host:port" or "No robot".
  QString linkName() const;

  /// Loads a spatial scan (world frame). On failure the old scan stays.
  bool loadScan(const std::filesystem::path& file, std::string& error);
  void clearScan();
  const ScanData& scan() const { return m_scan; }
  /// Replaces the per-vertex colours (e.g. distance to the model after registration).
  void setScanColors(std::vector<Eigen::Vector4f> colors);

  /// Measured joints (the commanded ones when no robot is connected).
  const JointVector& measuredJoints() const { return m_measured; }
  /// The guidance engine's commanded joint targets.
  JointVector commandedJoints() const;
  /// Every frame's pose in the base frame at the measured joints.
  const std::vector<Eigen::Isometry3d>& measuredPoses() const;
  LinkStatus linkStatus() const { return m_status; }
  LinkStatistics linkStatistics() const;

  /// Sets joint targets (robot panel); false when outside the limits.
  bool commandJoints(const JointVector& q);
  /// KUKA home (0, −90, 90, 0, 90, 0°) for the KR 5, else zero clamped into the limits.
  JointVector homeJoints() const;
  bool home();
  /// One virtual hand frame (mouse or headset) in the base frame, for link push/pull.
  GuidanceOutput handFrame(double time_s, const Eigen::Vector3d& hand_base, bool hold,
                           int link_frame);
  /// One end-effector drag step towards a tool pose in the base frame.
  EndEffectorDragResult dragEndEffector(const Eigen::Isometry3d& T_base_target);
  /// The most recent hand frames (oldest first), whatever their source.
  const std::deque<HandTracePoint>& handTrace() const { return m_trace; }
  void clearHandTrace() { m_trace.clear(); }
  /// Ends a hold: the robot settles on the last target.
  void release();
  /// Halts all motion at once (the Stop action).
  void stop();

  GuidanceMode mode() const { return m_mode; }
  void setMode(GuidanceMode mode);
  void setGain(double gain);
  void setZoneFactor(double factor);
  void setFilterSettings(const HandFilterSettings& filter);
  /// TCP speed cap in m/s (≤ 0: off), applied to the link now and at every connect.
  double tcpSpeedCap() const { return m_tcp_cap_mps; }
  void setTcpSpeedCap(double cap_mps);

  /// Where the robot is drawn and guided: T_world_base and a display scale for teleoperation.
  const Eigen::Isometry3d& T_world_base() const;
  void setT_world_base(const Eigen::Isometry3d& T_world_base);
  /// An accepted registration (unlocks headset input to a real robot; core/session rules).
  void acceptRegistration(const Eigen::Isometry3d& T_world_base, const std::string& quality);
  /// The operator's manual placement (teleoperation mode; unlocks headset input too).
  void placeManually(const Eigen::Isometry3d& T_world_base);
  double displayScale() const { return m_display_scale; }
  void setDisplayScale(double scale);
  /// T_world_base with the display scale: base coordinates → world.
  Eigen::Affine3d T_world_display() const;
  const SeedPose& seed() const { return m_seed; }
  void setSeed(const SeedPose& seed);

  /// Appends to the session log (and emits messageLogged).
  void log(Level level, const QString& text);
  /// The log so far, oldest first.
  const QStringList& messages() const { return m_messages; }

 public slots:
  /// Reads the link's latest state; emits stateUpdated().
  void poll();

 signals:
  /// The session is about to be replaced: drop references into its model now.
  void aboutToChangeModel();
  void modelChanged();
  void stateUpdated();
  void targetsChanged();
  void handFrameSent(const hg::HandFrame& frame);
  void guidanceFrame(const hg::GuidanceOutput& output);
  void dragResult(const hg::EndEffectorDragResult& result);
  void linkChanged();
  void scanChanged();
  void placementChanged();
  void seedChanged();
  void modeChanged();
  void guidanceSettingsChanged();
  void messageLogged(int level, const QString& text);
  /// The session's events since the last poll (stops, control changes, refusals). poll() is
  /// their only consumer (Session::takeEvents()); every other driver gets them here.
  void sessionEvents(const std::vector<hg::SessionEvent>& events);
  void stopped();

 private:
  void updateMeasured();
  void logEvent(const SessionEvent& event);

  SessionControllerOptions m_options;
  std::unique_ptr<Session> m_session;
  SimulatedLink* m_stepped = nullptr;  ///< the stepped simulated robot, owned by the session
  std::unique_ptr<KinematicData> m_measured_data;
  std::filesystem::path m_model_file;
  QString m_link_name;
  bool m_simulated = false;  ///< the link is the simulated robot
  ScanData m_scan;
  JointVector m_measured;
  LinkStatus m_status;
  GuidanceMode m_mode = GuidanceMode::LinkPushPull;
  double m_tcp_cap_mps = 0.25;
  double m_display_scale = 1.0;
  SeedPose m_seed;
  QStringList m_messages;
  std::deque<HandTracePoint> m_trace;
  std::string m_last_refusal;  ///< the last refusal logged, said once
  int m_own_stops = 0;         ///< stop() calls whose Stopped event poll() has not seen yet
  QTimer m_timer;
};

}  // namespace hg
