#pragma once
/// The GUI's one owner of the core Session: loads models, connects the robot link,
/// polls the link's state and tells panels and the viewport what changed. Every Session call the
/// GUI makes goes through here, so panels stay in step with each other and with the robot.
///
/// Threading: GUI thread only. The link runs its own cycle thread; poll() (on a 60 Hz timer)
/// reads its state through the RobotLink contract. Tests inject a ManualSessionClock and the
/// stepped simulated robot (SessionControllerOptions) and drive both (robot().stepSimulation()).
/// The adapters (robot(), placement(), scans(), and the HeadsetServerAdapter beside it) hold
/// the GUI side of each concern; the rules stay the Session's.

#include <QObject>
#include <QStringList>
#include <QTimer>
#include <deque>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/session/session.hpp"
#include "core/session/session_runner.hpp"
#include "widgets/placement_adapter.hpp"
#include "widgets/robot_link_adapter.hpp"
#include "widgets/scan_adapter.hpp"

namespace hg {

enum class GuidanceMode { LinkPushPull, EndEffectorDrag };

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
  bool sim_real_time = true;  ///< false: the simulated robot moves only when stepped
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
  /// Read-only: every command goes through the controller or one of its adapters.
  const Session* session() const { return m_session.get(); }
  const std::filesystem::path& modelFile() const { return m_model_file; }

  /// The robot link: connect, disconnect, its state.
  RobotLinkAdapter& robot() { return *m_robot; }
  const RobotLinkAdapter& robot() const { return *m_robot; }

  /// The link a trajectory replay streams through, with control taken for the replay
  /// (SessionControl::beginReplay); null with `why` without a link or while another input controls.
  RobotLink* beginReplay(std::string& why);
  /// After a replay: control is given back and the guidance targets take the robot's setpoint.
  void endReplay();

  /// The spatial scan and its colouring.
  ScanAdapter& scans() { return *m_scans; }
  const ScanAdapter& scans() const { return *m_scans; }

  /// Measured joints (the commanded ones when no robot is connected).
  const JointVector& measuredJoints() const { return m_measured; }
  /// The tool tip's speed from the measured joint speeds, m/s (0 without a robot).
  double measuredTcpSpeed() const { return m_tcp_speed_mps; }
  /// The session's clock, s (0 without a session).
  double sessionTime() const { return m_session ? m_session->now_s() : 0.0; }
  /// The guidance engine's commanded joint targets.
  JointVector commandedJoints() const;
  /// Every frame's pose in the base frame at the measured joints.
  const std::vector<Eigen::Isometry3d>& measuredPoses() const;

  /// Sets joint targets (robot panel); false when outside the limits or while an input or a
  /// replay has control (logged once).
  bool commandJoints(const JointVector& q);
  /// The model's home pose (the SRDF's group state "home"; without one, zeros clamped into the
  /// limits: core/kinematics/home_pose.hpp).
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

  /// The seed, T_world_base, registration and manual placement, the display scale.
  PlacementAdapter& placement() { return *m_placement; }
  const PlacementAdapter& placement() const { return *m_placement; }

  /// Collision checking (core/collision): on by default; off withdraws every check, the links'
  /// own pairs too. The scan joins the collision world whenever the robot has a place in it
  /// (an accepted registration, from the app or a headset, a restored or manual placement), and
  /// is rebuilt or withdrawn when the scan or that place changes (the runner's CollisionScene,
  /// as in every driver).
  bool collisionChecking() const { return m_collision_checking; }
  void setCollisionChecking(bool on);
  /// Whether the scan is in the collision world now, as the session's place stands.
  bool collisionScanActive() const;
  /// The runner that steps the session (null without a session): the collision scene's state.
  const SessionRunner* runner() const { return m_runner.get(); }

  /// Starts the Session's recorder tap (fed by poll()); false with `error` on bad settings.
  bool startRecording(const RecorderSettings& settings, std::string& error);
  /// Ends the recording; nullopt when none runs.
  std::optional<Trajectory> stopRecording();
  bool recording() const { return m_session && m_session->link().recording(); }
  /// The waypoints of the running recording so far (0 when none runs).
  std::size_t recordedWaypoints() const {
    return m_session ? m_session->link().recordedWaypoints() : 0;
  }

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
  void modeChanged();
  void guidanceSettingsChanged();
  void messageLogged(int level, const QString& text);
  /// The session's events since the last poll (stops, control changes, refusals). poll() is
  /// their only consumer (Session::takeEvents()); every other driver gets them here.
  void sessionEvents(const std::vector<hg::SessionEvent>& events);
  void stopped();

 private:
  friend class HeadsetServerAdapter;  // drives the Session as the headset server
  friend class PlacementAdapter;
  friend class RobotLinkAdapter;
  Session* mutableSession() { return m_session.get(); }
  SessionRunner* mutableRunner() { return m_runner.get(); }
  /// Hands the scan to the collision scene when it changed (not for a recolouring).
  void refreshCollisionScan();
  /// Logs what the collision scene's last build did.
  void logSceneReport(const CollisionSceneReport& report);
  void updateMeasured();
  void logEvent(const SessionEvent& event);

  SessionControllerOptions m_options;
  std::unique_ptr<Session> m_session;
  std::unique_ptr<SessionRunner> m_runner;  ///< of m_session; replaced before it
  std::unique_ptr<KinematicData> m_measured_data;
  std::filesystem::path m_model_file;
  JointVector m_measured;
  double m_tcp_speed_mps = 0.0;
  /// The commanded joints at the last poll: a change the session made by itself (a collision
  /// stop adopted where the robot stopped, a headset's hand) is announced with targetsChanged().
  JointVector m_polled_targets;
  GuidanceMode m_mode = GuidanceMode::LinkPushPull;
  double m_tcp_cap_mps = 0.25;
  PlacementAdapter* m_placement = nullptr;  ///< a child
  ScanAdapter* m_scans = nullptr;           ///< a child
  RobotLinkAdapter* m_robot = nullptr;      ///< a child
  QStringList m_messages;
  std::deque<HandTracePoint> m_trace;
  std::string m_last_refusal;  ///< the last refusal logged, said once
  bool m_collision_checking = true;
  std::uint64_t m_scene_scan_generation = 0;  ///< ScanAdapter::generation() in the scene
  int m_own_stops = 0;  ///< stop() calls whose Stopped event poll() has not seen yet
  QTimer m_timer;
};

}  // namespace hg
