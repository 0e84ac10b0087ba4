#pragma once
/// The GUI's one owner of the core Session: loads models, polls the session and tells panels and
/// the viewport what changed, and keeps the mouse's guidance and the session log. Its adapters
/// hold the GUI side of each other concern, each built with the Session it drives: robot() the
/// link, guidance() the joint targets and tuning, placement(), scans(), collision() and
/// headset(). Panels talk to the adapter of their concern; the rules stay the Session's.
///
/// Threading: GUI thread only. The link runs its own cycle thread; poll() (on a 60 Hz timer)
/// reads its state through the RobotLink contract. Tests inject a ManualSessionClock and the
/// stepped simulated robot (SessionControllerOptions) and drive both (robot().stepSimulation()).
/// The adapters are the controller's parts: accessors are const and hand them out as
/// QMainWindow::statusBar() does.

#include <QObject>
#include <QStringList>
#include <QTimer>
#include <deque>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "bridge/collision_adapter.hpp"
#include "bridge/guidance_adapter.hpp"
#include "bridge/headset_server_adapter.hpp"
#include "bridge/placement_adapter.hpp"
#include "bridge/robot_link_adapter.hpp"
#include "bridge/scan_adapter.hpp"
#include "bridge/session_slot.hpp"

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

  /// Loads a .urdf/.xacro model: the first one starts the Session, every later one is switched
  /// in (Session::switchRobot; the simulated robot reconnects if it was connected). The Session
  /// and its adapters stay the same objects for the controller's lifetime. On failure (the file,
  /// or a switch refused while a recording runs) the old robot stays and `error` says why.
  bool loadModel(const std::filesystem::path& file,
                 const std::vector<std::filesystem::path>& package_paths, std::string& error);
  bool hasSession() const { return m_slot.session != nullptr; }
  /// Read-only: every command goes through the controller or one of its adapters.
  const Session* session() const { return m_slot.session.get(); }
  const std::filesystem::path& modelFile() const { return m_model_file; }

  /// The robot link: connect, disconnect, its state, the TCP speed cap, the recorder.
  RobotLinkAdapter& robot() const { return *m_robot; }
  /// The joint targets (robot panel, Home), the guidance tuning, a replay's control.
  GuidanceAdapter& guidance() const { return *m_guidance; }
  /// The spatial scan and its colouring.
  ScanAdapter& scans() const { return *m_scans; }
  /// The seed, T_world_base, registration and manual placement, the display scale.
  PlacementAdapter& placement() const { return *m_placement; }
  /// Collision checking and the scan in the collision world.
  CollisionAdapter& collision() const { return *m_collision; }
  /// The headset server on this session.
  HeadsetServerAdapter& headset() const { return *m_headset; }

  /// Measured joints (the commanded ones when no robot is connected).
  const JointVector& measuredJoints() const { return m_measured; }
  /// The tool tip's speed from the measured joint speeds, m/s (0 without a robot).
  double measuredTcpSpeed() const { return m_tcp_speed_mps; }
  /// Every frame's pose in the base frame at the measured joints.
  const std::vector<Eigen::Isometry3d>& measuredPoses() const;

  /// One virtual hand frame (mouse) in the base frame, for link push/pull.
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

  /// Appends to the session log (and emits messageLogged).
  void log(Level level, const QString& text);
  /// The log so far, oldest first.
  const QStringList& messages() const { return m_messages; }

 public slots:
  /// Reads the link's latest state; emits stateUpdated().
  void poll();

 signals:
  /// Another robot is about to be switched in: drop references into the old one's model now
  /// (it lives until modelChanged(), which follows whether or not the switch was refused).
  void aboutToChangeModel();
  void modelChanged();
  void stateUpdated();
  /// The joint targets changed (a command, a hand frame, a replay's end, the session itself).
  void targetsChanged();
  void handFrameSent(const hg::HandFrame& frame);
  void guidanceFrame(const hg::GuidanceOutput& output);
  void dragResult(const hg::EndEffectorDragResult& result);
  void modeChanged();
  void messageLogged(int level, const QString& text);
  /// The session's events since the last poll (stops, control changes, refusals). poll() is
  /// their only consumer (Session::takeEvents()); every other driver gets them here.
  void sessionEvents(const std::vector<hg::SessionEvent>& events);
  void stopped();

 private:
  /// Logs an adapter's message(level, text).
  template <typename Adapter>
  void logMessagesOf(Adapter* adapter);
  void updateMeasured();
  void logEvent(const SessionEvent& event);

  SessionControllerOptions m_options;
  SessionSlot m_slot;  ///< the adapters below refer to it, so it goes after them
  std::unique_ptr<KinematicData> m_measured_data;
  std::filesystem::path m_model_file;
  JointVector m_measured;
  double m_tcp_speed_mps = 0.0;
  /// The commanded joints at the last poll: a change the session made by itself (a collision
  /// stop adopted where the robot stopped, a headset's hand) is announced with targetsChanged().
  JointVector m_polled_targets;
  GuidanceMode m_mode = GuidanceMode::LinkPushPull;
  QStringList m_messages;
  std::deque<HandTracePoint> m_trace;
  std::string m_last_refusal;  ///< the last refusal logged, said once
  /// stop() calls whose Stopped event poll() has not seen yet (a robot switch settles them).
  int m_own_stops = 0;
  std::unique_ptr<PlacementAdapter> m_placement;
  std::unique_ptr<ScanAdapter> m_scans;
  std::unique_ptr<RobotLinkAdapter> m_robot;
  std::unique_ptr<GuidanceAdapter> m_guidance;
  std::unique_ptr<CollisionAdapter> m_collision;
  std::unique_ptr<HeadsetServerAdapter> m_headset;  ///< stops its server on the live Session
  QTimer m_timer;
};

}  // namespace hg
