// A new user's path through the desktop app, driven through the window's own widgets on its
// embedded default (bundled KR 5 arc, stepped simulated robot, demo scan): open, register and
// accept, guide with the mouse, record / edit / retime / replay / export KRL, push the arm into
// the table and back out, save and reopen a cell, serve headsets. Each step is checked against
// ground truth and leaves a 1366 × 768 screenshot in $HG_WALKTHROUGH_SHOTS (else a temporary
// folder): the user guide's pictures (docs/make-screenshots runs this test with it pointing at
// docs/images/).
#include <QAbstractButton>
#include <QAction>
#include <QApplication>
#include <QDir>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFileInfo>
#include <QItemSelectionModel>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QRegularExpression>
#include <QScrollArea>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTableView>
#include <QTcpServer>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <QWheelEvent>
#include <chrono>
#include <memory>
#include <thread>

#include "bridge/replay_controller.hpp"
#include "bridge/trajectory_document.hpp"
#include "core/collision/collision_monitor.hpp"
#include "core/headset/pairing_qr.hpp"
#include "tests/bridge/bridge_test_support.hpp"
#include "tests/support/registration_truth.hpp"
#include "widgets/main_window.hpp"
#include "widgets/panels/connections_panel.hpp"
#include "widgets/panels/qr_code_view.hpp"
#include "widgets/panels/registration_panel.hpp"
#include "widgets/panels/trajectory_panel.hpp"
#include "widgets/viewport/viewport_widget.hpp"

using namespace hg;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr QSize kLaptop(1366, 768);

bool logged(const SessionController& controller, const QString& text) {
  return !controller.messages().filter(text).isEmpty();
}

bool withinLimits(const SessionController& controller, const JointVector& q) {
  const KinematicModel& kin = controller.session()->robot().kinematics();
  for (int j = 0; j < q.size(); ++j)
    if (q[j] < kin.lower[j] - 1e-9 || q[j] > kin.upper[j] + 1e-9) return false;
  return true;
}

}  // namespace

class WalkthroughTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    test::isolateSettings();
    QCoreApplication::setAttribute(Qt::AA_DontUseNativeDialogs);
    if (!ViewportWidget::platformSupported())
      QSKIP("no OpenGL widgets on this platform: run under xvfb-run with QT_QPA_PLATFORM=xcb");
    const QByteArray shots = qgetenv("HG_WALKTHROUGH_SHOTS");
    m_shots = shots.isEmpty() ? m_temporary.path() : QString::fromLocal8Bit(shots);
    QVERIFY2(QDir().mkpath(m_shots), qPrintable(m_shots));
    QVERIFY(m_work.isValid());

    SessionControllerOptions options;
    options.clock = &m_clock;
    options.sim_real_time = false;  // the robot moves only when the test steps it
    options.poll_timer = false;
    m_controller = std::make_unique<SessionController>(options);
    const StartupResult started = startSession(*m_controller, StartupRequest{});
    QVERIFY2(started.error.empty(), started.error.c_str());
    step(0.1);
    MainWindowOptions window_options;
    window_options.use_settings = false;  // the user's layout and recent files stay out
    m_window = std::make_unique<MainWindow>(*m_controller, window_options);
    m_window->setScanStatus(QString::fromStdString(started.scan_status));
    m_window->trajectoriesPanel()->setAutosaveFolder(
        std::filesystem::path(m_work.path().toStdString()) / "autosave");
    m_window->resize(kLaptop);
    m_window->show();
    QVERIFY(QTest::qWaitForWindowExposed(m_window.get()));
    m_view = m_window->viewport();
    QVERIFY(m_view);
    m_view->grabFramebuffer();  // initialises GL
    if (!m_view->glAvailable()) QSKIP("no OpenGL context on this platform: run under xvfb-run");
  }

  void cleanupTestCase() {
    m_window.reset();
    m_controller.reset();
  }

  void opensTheDemo() {
    QCOMPARE(QString::fromStdString(m_controller->session()->robot().model().name),
             QString("kuka_kr5_arc"));
    QVERIFY(m_controller->robot().isSimulated());
    QVERIFY(test::maxAbsDiff(m_controller->measuredJoints(), test::homePose()) < 1e-6);
    // The demo scan (30,000 points) and the seed cube by the demo robot's base
    // (resources/scans/README.md), both drawn.
    QCOMPARE(m_controller->scans().scan().points.size(), std::size_t(30000));
    QVERIFY(
        (m_controller->placement().seed().position_m - Eigen::Vector3d(1.0, 0.6, -1.65)).norm() <
        1e-9);
    QVERIFY(m_view->display().scan && m_view->display().seed && m_view->display().robot);
    QVERIFY2(m_view->hintText().contains("seed cube"), qPrintable(m_view->hintText()));
    // The robot is on screen: its KUKA orange fills a good part of the view.
    const QImage view = m_view->grabFramebuffer().convertToFormat(QImage::Format_RGB32);
    int orange = 0;
    for (int y = 0; y < view.height(); ++y)
      for (int x = 0; x < view.width(); ++x) orange += test::isOrange(view.pixel(x, y));
    qInfo("the opened view: %d orange pixels of %d × %d", orange, view.width(), view.height());
    QVERIFY(orange > 3000);
    shoot("walkthrough-open");
  }

  void registersAndAccepts() {
    raise("dock_registration");
    auto* panel = m_window->findChild<RegistrationPanel*>();
    QVERIFY(panel);
    QSignalSpy finished(panel->job(), &RegistrationJob::finished);
    button("registration_register")->click();
    QVERIFY(finished.wait(120000));
    QVERIFY2(panel->resultText().contains("passes the gate"), qPrintable(panel->resultText()));
    QAbstractButton* accept = button("registration_accept");
    QVERIFY(accept->isEnabled());
    accept->click();
    QVERIFY2(panel->resultText().startsWith("Accepted"), qPrintable(panel->resultText()));
    QCOMPARE(m_controller->placement().placement(), Placement::Registered);
    // Within the demo's true pose tolerance of the registration tests (main_window_test.cpp).
    const test::PoseError e =
        test::poseError(test::demoScanTruth(), m_controller->placement().T_world_base());
    qInfo("registered: %s; %.1f mm, %.2f° from the truth", qPrintable(panel->resultText()), e.mm,
          e.deg);
    QVERIFY(e.mm < 5.0);
    QVERIFY(e.deg < 0.5);
    m_registered = m_controller->placement().T_world_base();
    QVERIFY2(m_view->hintText().contains("referenced"), qPrintable(m_view->hintText()));
    QVERIFY(test::settleCollisionScene(*m_controller));
    QVERIFY(m_controller->collision().scanActive());
    frameTheRobot();
    shoot("walkthrough-registered");
  }

  void guidesTheToolWithTheMouse() {
    raise("dock_guidance");
    action("action_end_effector_drag")->trigger();
    QCOMPARE(m_controller->mode(), GuidanceMode::EndEffectorDrag);
    const int tip = m_controller->session()->robot().kinematics().tip_frame;
    const JointVector q0 = m_controller->measuredJoints();
    const Eigen::Vector3d tool0 = worldTool(tip);
    // Zoom in on the tool with the wheel, as a user would (the pointer's point stays under it),
    // until a 40 px drag of its sphere to the right carries the tool at most 5 cm.
    const Eigen::Vector3d sphere = m_view->teleop().layout().T_world_tool.translation();
    const QPoint start = pixelOf(sphere);
    for (int notch = 0; notch < 30 && dragSpan(sphere, start + QPoint(40, 0)) > 0.05; ++notch)
      zoomTowards(sphere, 1);
    const double span_m = dragSpan(sphere, start + QPoint(40, 0));
    QVERIFY2(span_m <= 0.05, qPrintable(QString::number(span_m)));
    QTest::mousePress(m_view, Qt::LeftButton, {}, start);
    QVERIFY(m_view->teleop().active() == Grab::EeTranslate);
    const QPoint end = start + QPoint(40, 0);
    for (int k = 1; k <= 4; ++k) QTest::mouseMove(m_view, start + QPoint(10 * k, 0));
    // Hold-to-run: the drag converges while the button is down (2 s of robot time); the joints
    // never leave their limits on the way.
    bool within = true;
    for (int i = 0; i < 40; ++i) {
      QTest::qWait(1);
      step(0.05);
      within = within && withinLimits(*m_controller, m_controller->measuredJoints());
    }
    // The tool follows the sphere: it reached the dragged target.
    const Eigen::Vector3d target = m_view->teleop().eeTarget().translation();
    const double miss_m = (worldTool(tip) - target).norm();
    shoot("walkthrough-guide");
    QTest::mouseRelease(m_view, Qt::LeftButton, {}, end);
    const JointVector q = m_controller->measuredJoints();
    step(1.0);  // released: the robot rests where it is
    QVERIFY(test::maxAbsDiff(m_controller->measuredJoints(), q) < 1e-3);
    const Eigen::Vector3d moved = worldTool(tip) - tool0;
    qInfo("the drag moved the tool %.1f mm (joints up to %.2f°); %.2f mm from the sphere's target",
          1000 * moved.norm(), test::maxAbsDiff(q, q0) / kDeg, 1000 * miss_m);
    QVERIFY(within && withinLimits(*m_controller, m_controller->measuredJoints()));
    QVERIFY2(test::maxAbsDiff(q, q0) > 1 * kDeg, "the drag did not move the joints");
    QVERIFY(std::abs(moved.norm() - span_m) < 2e-3);
    QVERIFY(miss_m < 2e-3);
    action("action_link_push_pull")->trigger();
  }

  void recordsEditsRetimesReplaysAndExportsKrl() {
    raise("dock_trajectories");
    TrajectoriesPanel* panel = m_window->trajectoriesPanel();
    // Record a short motion the Robot panel commands: A1 turns by 25°, A3 by −20°.
    button("trajectory_record")->click();
    QVERIFY(panel->recording());
    step(0.3);
    spin("joint_spin_1")->setValue(spin("joint_spin_1")->value() + 25.0);
    spin("joint_spin_3")->setValue(spin("joint_spin_3")->value() - 20.0);
    const JointVector taught_end = m_controller->guidance().commandedJoints();
    QVERIFY(test::maxAbsDiff(taught_end, m_controller->measuredJoints()) > 24 * kDeg);
    step(5.0);
    QVERIFY(test::maxAbsDiff(m_controller->measuredJoints(), taught_end) < 1e-3);
    button("trajectory_record")->click();
    QVERIFY(!panel->recording());
    QCOMPARE(panel->documents().size(), std::size_t(1));
    TrajectoryDocument* document = panel->current();
    const Trajectory recorded = document->trajectory();
    qInfo("recorded %zu waypoints over %.2f s", recorded.size(), recorded.duration());
    QVERIFY(recorded.size() > 20);
    QVERIFY(test::maxAbsDiff(recorded.waypoints.back().q, taught_end) < 1e-3);

    // Edit: select waypoints 3 … 5 in the table and delete them.
    auto* table = m_window->findChild<QTableView*>("trajectory_table");
    QVERIFY(table);
    QCOMPARE(table->model()->rowCount(), static_cast<int>(recorded.size()));
    table->selectRow(3);
    table->selectionModel()->select(
        QItemSelection(table->model()->index(3, 0), table->model()->index(5, 0)),
        QItemSelectionModel::Select | QItemSelectionModel::Rows);
    button("trajectory_delete")->click();
    const Trajectory edited = document->trajectory();
    QCOMPARE(edited.size(), recorded.size() - 3);
    QVERIFY(edited.waypoints[2] == recorded.waypoints[2]);
    QVERIFY(edited.waypoints[3] == recorded.waypoints[6]);
    QCOMPARE(table->model()->rowCount(), static_cast<int>(edited.size()));
    // Retime: a quintic time law within the limits, the same waypoints.
    button("trajectory_retime")->click();
    const Trajectory retimed = document->trajectory();
    QCOMPARE(retimed.interpolation, Interpolation::Quintic);
    QCOMPARE(retimed.size(), edited.size());
    for (std::size_t i = 0; i < retimed.size(); ++i)
      QVERIFY(test::maxAbsDiff(retimed.waypoints[i].q, edited.waypoints[i].q) < 1e-12);
    table->selectAll();  // ghosts and the tool path in the view
    frameTheRobot();
    shoot("walkthrough-trajectory");
    table->clearSelection();

    // Replay from home: Play approaches the first waypoint, Confirm Start plays the rest.
    button("robot_home")->click();
    step(6.0);
    QVERIFY(test::maxAbsDiff(m_controller->measuredJoints(),
                             m_controller->guidance().homeJoints()) < 1e-3);
    ReplayController& replay = *panel->replay();
    button("replay_play")->click();
    QCOMPARE(replay.state(), ReplayState::MovingToStart);
    QVERIFY2(replayUntil(ReplayState::AwaitingConfirmation, 30.0), qPrintable(replay.stateText()));
    QVERIFY(test::maxAbsDiff(m_controller->measuredJoints(), retimed.waypoints.front().q) < 2e-3);
    QAbstractButton* confirm = button("replay_confirm");
    QVERIFY(confirm->isEnabled());
    confirm->click();
    QCOMPARE(replay.state(), ReplayState::Playing);
    QVERIFY2(replayUntil(ReplayState::Finished, retimed.duration() + 10.0),
             qPrintable(replay.stateText()));
    step(0.5);
    QVERIFY(test::maxAbsDiff(m_controller->measuredJoints(), retimed.waypoints.back().q) < 1e-3);
    shoot("walkthrough-replay");

    // Export KRL into a folder: one E6AXIS point and one PTP motion per waypoint.
    const QString krl = QDir(m_work.path()).filePath("krl");
    QVERIFY(QDir().mkpath(krl));
    // What Export KRL… does with the folder its dialog returns (the file dialogs themselves
    // are Qt's; answering them from a timer raced their asynchronous folder loading).
    QVERIFY(button("trajectory_export_krl")->isEnabled());
    QVERIFY(m_window->trajectoriesPanel()->exportKrl(krl));
    const QStringList sources = QDir(krl).entryList({"*.src"});
    const QStringList data = QDir(krl).entryList({"*.dat"});
    QVERIFY2(!sources.isEmpty() && sources.size() == data.size(), qPrintable(sources.join(",")));
    int points = 0, motions = 0;
    for (const QString& name : sources + data) {
      QFile file(QDir(krl).filePath(name));
      QVERIFY(file.open(QIODevice::ReadOnly));
      for (const QString& line : QString::fromUtf8(file.readAll()).split('\n')) {
        if (line.startsWith("DECL E6AXIS")) ++points;
        if (QRegularExpression(R"(^\s*PTP\s+X)").match(line).hasMatch()) ++motions;
      }
    }
    qInfo("KRL: %d points, %d PTP motions in %s", points, motions, qPrintable(sources.join(", ")));
    QCOMPARE(points, static_cast<int>(retimed.size()));
    QCOMPARE(motions, static_cast<int>(retimed.size()));
    m_taught = retimed;
  }

  void pushesTheArmIntoTheTableAndBacksItOut() {
    raise("dock_robot");
    // Over the table (A1 −90° from home), then A2 down towards it: the wrist would end 8 cm
    // under the table top (collision_test.cpp), so the governor stops it short.
    button("robot_home")->click();
    QVERIFY(driveUntilStill());
    spin("joint_spin_1")->setValue(-90.0);
    QVERIFY(driveUntilStill());
    const JointVector over = m_controller->measuredJoints();
    QVERIFY(std::abs(over[0] + 90 * kDeg) < 1e-3);
    QStringList stops;  // what the log shows from here on
    const auto logging = connect(m_controller.get(), &SessionController::messageLogged, this,
                                 [&](int, const QString& line) {
                                   if (line.contains("blocked by collision")) stops << line;
                                 });
    spin("joint_spin_2")->setValue(-57.3);  // about −1.0 rad
    QVERIFY(driveUntilStill());
    disconnect(logging);
    const double short_of_it = std::abs(m_controller->measuredJoints()[1] - (-57.3 * kDeg));
    QVERIFY2(short_of_it > 0.05, qPrintable(QString::number(short_of_it)));
    QVERIFY(!stops.isEmpty());
    // The stop names the clearance it measured: the collision monitor's own figure.
    const QString line = stops.last();
    const QRegularExpressionMatch cm =
        QRegularExpression(R"(scan, ([0-9]+[.,][0-9]) cm)").match(line);
    QVERIFY2(cm.hasMatch(), qPrintable(line));
    const double logged_m = QString(cm.captured(1)).replace(',', '.').toDouble() / 100.0;
    const ClearanceReport report = m_controller->session()->guard().collision()->latest();
    qInfo("stopped %.3f rad short: %s (monitor: %.1f mm)", short_of_it, qPrintable(line),
          1000 * report.scene_m);
    QVERIFY(report.scene_m >= 0.02 && report.scene_m < 0.06);
    QVERIFY(std::abs(logged_m - report.scene_m) < 0.01);
    QVERIFY(withinLimits(*m_controller, m_controller->measuredJoints()));
    // After the stop the commanded state is the robot's, and the Robot panel shows it.
    const JointVector stopped_at = m_controller->measuredJoints();
    QVERIFY(test::maxAbsDiff(m_controller->guidance().commandedJoints(), stopped_at) < 2e-3);
    QVERIFY2(std::abs(spin("joint_spin_2")->value() - stopped_at[1] / kDeg) < 0.05,
             qPrintable(QString("A2 shows %1°, stopped at %2°")
                            .arg(spin("joint_spin_2")->value())
                            .arg(stopped_at[1] / kDeg)));
    frameTheRobot();
    shoot("walkthrough-collision");
    // Backing out, away from the table, is taken.
    spin("joint_spin_2")->setValue(-90.0);
    QVERIFY(driveUntilStill());
    QVERIFY(test::maxAbsDiff(m_controller->measuredJoints(), over) < 1e-3);
  }

  void savesAndReopensTheCell() {
    raise("dock_trajectories");
    const QString cell = QDir(m_work.path()).filePath("walkthrough.hgcell");
    QVERIFY(action("action_save_cell")->isEnabled());  // what it does with the file chosen
    QVERIFY(m_window->saveCell(cell));
    QVERIFY2(QFileInfo::exists(cell), qPrintable(m_controller->messages().join("\n")));
    QCOMPARE(m_window->cellFile(), cell);
    // Something else in the meantime: the robot placed by hand at the seed.
    raise("dock_registration");
    button("registration_place_at_seed")->click();
    QCOMPARE(m_controller->placement().placement(), Placement::Manual);
    QVERIFY(!m_controller->placement().T_world_base().isApprox(m_registered, 1e-6));
    const std::size_t listed = m_window->trajectoriesPanel()->documents().size();

    raise("dock_trajectories");
    QVERIFY(action("action_open_cell")->isEnabled());
    QVERIFY(m_window->openCell(cell));
    QVERIFY2(logged(*m_controller, "Opened the cell"),
             qPrintable(m_controller->messages().join("\n")));
    step(0.2);
    // The registration's placement, exactly, restored unverified (a headset's world frame is new
    // every session); the taught trajectory joins the list as it was saved.
    QCOMPARE(m_controller->placement().placement(), Placement::Unverified);
    QVERIFY(m_controller->placement().T_world_base().matrix() == m_registered.matrix());
    const std::vector<TrajectoryDocument*> documents = m_window->trajectoriesPanel()->documents();
    QCOMPARE(documents.size(), listed + 1);
    QVERIFY(documents.back()->trajectory() == m_taught);
    QVERIFY(test::settleCollisionScene(*m_controller));
    frameTheRobot();
    shoot("walkthrough-cell");
  }

  void startsTheHeadsetServerForPairing() {
    raise("dock_connections");
    ConnectionsPanel& panel = *m_window->connectionsPanel();
    QTcpServer probe;  // a free port, so a running HandGuide does not collide
    QVERIFY(probe.listen(QHostAddress::LocalHost, 0));
    const quint16 port = probe.serverPort();
    probe.close();
    panel.headsetPortBox()->setValue(port);
    panel.serveButton()->click();
    // The pairing link is the page with the token; the QR code holds exactly that link.
    const QString pairing = panel.pairingUrlText();
    QVERIFY2(pairing.startsWith(QString("http://127.0.0.1:%1/#token=").arg(port)),
             qPrintable(pairing + "\n" + m_controller->messages().join("\n")));
    QVERIFY(panel.pairingCode()->isVisible());
    QVERIFY(panel.pairingCode()->bitmap().modules ==
            headset::encodeQr(pairing.toStdString()).modules);
    for (QWidget* w = panel.pairingCode(); w; w = w->parentWidget())  // scrolled into the picture
      if (auto* area = qobject_cast<QScrollArea*>(w))
        area->ensureWidgetVisible(panel.pairingCode());
    shoot("walkthrough-connections");
    panel.serveButton()->click();  // stops the server
  }

 private:
  /// Moves the stepped robot and the session clock on by `seconds`, 20 ms at a time, each with
  /// 3 ms of real time for the 100 Hz collision worker to keep up with the robot (its governor
  /// holds a motion whose clearance it has not checked yet; collision_test.cpp).
  void step(double seconds) {
    for (double t = 0.0; t < seconds - 1e-9; t += 0.02) {
      test::advance(*m_controller, m_clock, 0.02);
      std::this_thread::sleep_for(std::chrono::milliseconds(3));
    }
  }

  /// Steps the robot until it has stood still for 0.5 s; false after 60 s of robot time.
  bool driveUntilStill() {
    int at_rest = 0;
    JointVector last = m_controller->measuredJoints();
    for (int i = 0; i < 3000; ++i) {
      step(0.02);
      const JointVector now = m_controller->measuredJoints();
      at_rest = test::maxAbsDiff(now, last) < 1e-7 ? at_rest + 1 : 0;
      last = now;
      if (i > 50 && at_rest >= 25) return true;
    }
    return false;
  }

  /// Steps the robot and ticks the replay until it reaches `until`; false on a fault or after
  /// `max_s` of robot time.
  bool replayUntil(ReplayState until, double max_s) {
    ReplayController& replay = *m_window->trajectoriesPanel()->replay();
    for (double t = 0.0; t < max_s && replay.state() != until; t += 0.02) {
      step(0.02);
      replay.tick();
      if (replay.state() == ReplayState::Fault) return false;
    }
    return replay.state() == until;
  }

  Eigen::Vector3d worldTool(int tip) const {
    return m_controller->placement().T_world_display() *
           m_controller->measuredPoses()[tip].translation();
  }

  /// The front view of the whole cell (1, F), then the wheel towards the robot.
  void frameTheRobot() {
    action("action_front_view")->trigger();
    action("action_fit_view")->trigger();
    zoomTowards(robotCentre(), 5);
  }

  /// Turns the wheel `notches` steps towards `world`'s pixel (the point stays under it).
  void zoomTowards(const Eigen::Vector3d& world, int notches) {
    const QPoint at = pixelOf(world);
    for (int notch = 0; notch < notches; ++notch) {
      QWheelEvent wheel(at, m_view->mapToGlobal(at), QPoint(), QPoint(0, 120), Qt::NoButton,
                        Qt::NoModifier, Qt::NoScrollPhase, false);
      QCoreApplication::sendEvent(m_view, &wheel);
    }
  }

  /// The middle of the robot's link frames, in the world.
  Eigen::Vector3d robotCentre() const {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const Eigen::Isometry3d& T : m_controller->measuredPoses()) sum += T.translation();
    return m_controller->placement().T_world_display() *
           (sum / static_cast<double>(m_controller->measuredPoses().size()));
  }

  /// How far the pointer at `pixel` lies from `world` on the camera-facing plane through it:
  /// where a drag from `world`'s pixel to `pixel` carries what it holds.
  double dragSpan(const Eigen::Vector3d& world, const QPoint& pixel) const {
    const OrbitCamera& camera = m_view->camera();
    const Ray ray = camera.rayThrough(pixel.x(), pixel.y());
    const double t =
        (world - ray.origin).dot(camera.forward()) / ray.direction.dot(camera.forward());
    return (ray.at(t) - world).norm();
  }

  QPoint pixelOf(const Eigen::Vector3d& world) const {
    const Eigen::Vector3d p = m_view->camera().project(world);
    return {static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y()))};
  }

  /// Brings a docked panel's tab to the front, as clicking its tab does.
  void raise(const char* dock) {
    auto* widget = m_window->findChild<QDockWidget*>(dock);
    QVERIFY2(widget, dock);
    widget->raise();
    QTest::qWait(20);
  }

  QAbstractButton* button(const char* name) const {
    auto* b = m_window->findChild<QAbstractButton*>(name);
    if (!b) qFatal("no button %s", name);
    return b;
  }

  QDoubleSpinBox* spin(const char* name) const {
    auto* s = m_window->findChild<QDoubleSpinBox*>(name);
    if (!s) qFatal("no spin box %s", name);
    return s;
  }

  QAction* action(const char* name) const {
    auto* a = m_window->findChild<QAction*>(name);
    if (!a) qFatal("no action %s", name);
    return a;
  }

  /// The window as shown (3D view included) at laptop size, into the screenshot folder.
  void shoot(const QString& name) {
    QTest::qWait(50);  // the panels' and the view's updates
    const QImage image = m_window->screenshot();
    QCOMPARE(image.size() / image.devicePixelRatio(), kLaptop);
    const QString file = QDir(m_shots).filePath(name + ".png");
    QVERIFY2(image.save(file, "PNG"), qPrintable(file));
    qInfo("screenshot %s", qPrintable(file));
  }

  ManualSessionClock m_clock;
  std::unique_ptr<SessionController> m_controller;
  std::unique_ptr<MainWindow> m_window;
  ViewportWidget* m_view = nullptr;
  QTemporaryDir m_temporary;  ///< the screenshots without HG_WALKTHROUGH_SHOTS
  QTemporaryDir m_work;       ///< the KRL export, the cell, the autosave journals
  QString m_shots;
  Eigen::Isometry3d m_registered = Eigen::Isometry3d::Identity();
  Trajectory m_taught;
};

QTEST_MAIN(WalkthroughTest)
#include "walkthrough_test.moc"
