// The main window on the embedded default (bundled KR 5 arc, simulated robot): construction,
// the robot panel in both directions, the Stop action, settings and bad input.
#include <QAction>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QEnterEvent>
#include <QLabel>
#include <QSettings>
#include <QSignalSpy>
#include <QSlider>
#include <QStatusBar>
#include <QTabBar>
#include <QTest>
#include <QToolBar>
#include <QWindow>
#include <memory>

#include "bridge/registration_job.hpp"
#include "bridge/resource_paths.hpp"
#include "tests/bridge/bridge_test_support.hpp"
#include "tests/support/registration_truth.hpp"
#include "widgets/main_window.hpp"
#include "widgets/panels/guidance_panel.hpp"
#include "widgets/panels/registration_panel.hpp"
#include "widgets/panels/robot_panel.hpp"
#include "widgets/panels/text_panels.hpp"
#include "widgets/viewport/viewport_widget.hpp"

using namespace hg;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

}  // namespace

class MainWindowTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    test::isolateSettings();
    QSettings().clear();
    m_controller = std::make_unique<SessionController>();
    const StartupResult started = startSession(*m_controller, StartupRequest{});
    QVERIFY2(started.error.empty(), started.error.c_str());
    m_window = std::make_unique<MainWindow>(*m_controller);
    m_window->setScanStatus(QString::fromStdString(started.scan_status));
    m_window->show();
    QVERIFY(QTest::qWaitForWindowExposed(m_window.get()));
    m_window->activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(m_window.get()));  // application shortcuts need it
    QVERIFY(test::waitSettled(*m_controller));
  }

  void cleanupTestCase() {
    m_window.reset();
    m_controller.reset();
  }

  void constructsOnTheEmbeddedDefault() {
    QCOMPARE(QString::fromStdString(m_controller->session()->robot().model().name),
             QString("kuka_kr5_arc"));
    QVERIFY(m_controller->robot().isSimulated());
    QVERIFY(m_window->windowTitle().contains("kuka_kr5_arc"));
    QStringList docks;
    for (QDockWidget* dock : m_window->findChildren<QDockWidget*>()) docks << dock->windowTitle();
    docks.sort();
    QCOMPARE(docks, (QStringList{"Connections", "Guidance", "Log", "Registration", "Robot",
                                 "Trajectories"}));
    // Stop sits on a toolbar that cannot be moved or hidden, and answers to Esc.
    QAction* stop = m_window->stopAction();
    QCOMPARE(stop->shortcut(), QKeySequence(Qt::Key_Escape));
    bool on_fixed_toolbar = false;
    for (QToolBar* bar : m_window->findChildren<QToolBar*>())
      if (bar->actions().contains(stop) && !bar->isMovable() && bar->isVisible() &&
          !bar->toggleViewAction()->isVisible())
        on_fixed_toolbar = true;
    QVERIFY(on_fixed_toolbar);
    // The robot panel shows six joints at KUKA home; the log shows the session's messages.
    for (int i = 0; i < 6; ++i) QVERIFY(m_window->robotPanel()->jointSpinBox(i));
    QVERIFY(!m_window->robotPanel()->jointSpinBox(6));
    for (int i = 0; i < 6; ++i)  // the home pose of the KR 5's SRDF
      QCOMPARE(m_window->robotPanel()->jointSpinBox(i)->value(),
               hg::test::kr5Home()[i] * 180.0 / M_PI);
    QVERIFY(m_window->logPanel()->text().contains("Loaded kuka_kr5_arc (6 joints)"));
    QVERIFY(m_window->logPanel()->text().contains("Connected the simulated robot."));
    // With the demo scan, the seed starts by the demo robot's base (resources/scans/README.md).
    QVERIFY(
        (m_controller->placement().seed().position_m - Eigen::Vector3d(1.0, 0.6, -1.65)).norm() <
        1e-9);
    QCOMPARE(m_controller->placement().seed().yaw_rad, 60.0 * M_PI / 180.0);
    QVERIFY(m_window->logPanel()->text().contains("Seed placed near the demo robot's base"));
    QStringList status;
    for (QLabel* label : m_window->statusBar()->findChildren<QLabel*>()) status << label->text();
    QVERIFY2(status.join('|').contains("Simulated robot"), qPrintable(status.join('|')));
    QVERIFY2(status.join('|').contains("Mode: link push/pull"), qPrintable(status.join('|')));
    QVERIFY2(status.join('|').contains("Scan: ") || status.join('|').contains("demo scan"),
             qPrintable(status.join('|')));
  }

  void thePanelsTabsShowTheirWholeTitles() {
    // The default layout on a desktop screen (this test's virtual 1920 x 1200 one).
    // The tab bar QMainWindow keeps for the tabbed panels: the one with the Robot tab.
    QTabBar* bar = nullptr;
    for (QTabBar* b : m_window->findChildren<QTabBar*>())
      for (int i = 0; i < b->count(); ++i)
        if (b->tabText(i) == "Robot") bar = b;
    QVERIFY(bar);
    QCOMPARE(bar->count(), 5);
    int shown = 0;
    for (int i = 0; i < bar->count(); ++i) shown += bar->tabRect(i).width();
    // Elided titles ("R…", "Guid…") make the tabs narrower than the bar asks for.
    QVERIFY2(shown >= bar->sizeHint().width(),
             qPrintable(QString("tabs %1 px of the %2 px their titles need, window %3 px")
                            .arg(shown)
                            .arg(bar->sizeHint().width())
                            .arg(m_window->width())));
  }

  void framesTheRobotAndHelpsWithTheMouse() {
    ViewportWidget* view = m_window->viewport();
    if (!view) QSKIP("no OpenGL widgets on this platform");
    // Opened, the view frames the robot (the demo scan is not placed yet: it stays out of the
    // frame, which it would shrink the robot in).
    QVERIFY(
        test::waitFor([&] { return view->framesPerSecond() > 0.0 || view->lastFrameMs() > 0; }));
    const OrbitCamera& camera = view->camera();
    const Eigen::Affine3d T_world_display = m_controller->placement().T_world_display();
    // The link frames lie in view and fill a good part of it (of its width or its height,
    // whichever limits the fit).
    double left = 1e9, right = -1e9, top = 1e9, bottom = -1e9;
    for (const Eigen::Isometry3d& T : m_controller->measuredPoses()) {
      const Eigen::Vector3d p = camera.project(T_world_display * T.translation());
      QVERIFY2(
          p.z() > 0 && p.x() >= 0 && p.x() <= view->width() && p.y() >= 0 &&
              p.y() <= view->height(),
          qPrintable(QString("a link frame at (%1, %2) is out of view").arg(p.x()).arg(p.y())));
      left = std::min(left, p.x());
      right = std::max(right, p.x());
      top = std::min(top, p.y());
      bottom = std::max(bottom, p.y());
    }
    const double fill = std::max((right - left) / view->width(), (bottom - top) / view->height());
    qInfo("the robot's frames span %.0f × %.0f px of the %d × %d view", right - left, bottom - top,
          view->width(), view->height());
    QVERIFY(fill > 0.25);
    // Over the view the status bar shows the mouse help; leaving it clears it.
    const QPointF centre(view->width() / 2.0, view->height() / 2.0);
    QEnterEvent enter(centre, centre, view->mapToGlobal(centre));
    QCoreApplication::sendEvent(view, &enter);
    QCOMPARE(m_window->statusBar()->currentMessage(), ViewportWidget::mouseHelp());
    QVERIFY(ViewportWidget::mouseHelp().contains("Wheel: zoom"));
    QEvent leave(QEvent::Leave);
    QCoreApplication::sendEvent(view, &leave);
    QVERIFY(m_window->statusBar()->currentMessage().isEmpty());
    // The pointer meets the view's native window, which covers it: the same help.
    QEnterEvent enter_window(centre, centre, view->mapToGlobal(centre));
    QCoreApplication::sendEvent(view->surface(), &enter_window);
    QCOMPARE(m_window->statusBar()->currentMessage(), ViewportWidget::mouseHelp());
    QCoreApplication::sendEvent(view->surface(), &leave);
    QVERIFY(m_window->statusBar()->currentMessage().isEmpty());
  }

  void robotPanelFollowsTheCore() {
    // Core → panel: commanded targets appear in the spin boxes and sliders, in degrees.
    JointVector q = m_controller->guidance().homeJoints();
    q[0] = 20 * kDeg;
    q[2] = 70 * kDeg;
    QVERIFY(m_controller->guidance().commandJoints(q));
    QCOMPARE(m_window->robotPanel()->jointSpinBox(0)->value(), 20.0);
    QCOMPARE(m_window->robotPanel()->jointSpinBox(2)->value(), 70.0);
    QCOMPARE(m_window->robotPanel()->jointSlider(0)->value(), 200);
    // ... and the measured column follows the robot once it arrives.
    QVERIFY(test::waitArrived(*m_controller, q));
    QVERIFY(test::waitFor([&] {
      return std::abs(m_window->robotPanel()->shownMeasured(0) - 20.0) < 0.05 &&
             std::abs(m_window->robotPanel()->shownMeasured(2) - 70.0) < 0.05;
    }));
    // Panel → core: a spin box sets the session's target.
    m_window->robotPanel()->jointSpinBox(1)->setValue(-80.0);
    QVERIFY(std::abs(m_controller->guidance().commandedJoints()[1] - (-80 * kDeg)) < 1e-9);
    QVERIFY(std::abs(m_controller->guidance().commandedJoints()[0] - 20 * kDeg) < 1e-9);
    // The limits bound the spin boxes: A3 of the KR 5 ends at 158°.
    m_window->robotPanel()->jointSpinBox(2)->setValue(400.0);
    QVERIFY(std::abs(m_controller->guidance().commandedJoints()[2] -
                     m_controller->session()->robot().kinematics().upper[2]) < 1e-3);
    QVERIFY(m_controller->guidance().home());
    QVERIFY(test::waitArrived(*m_controller, m_controller->guidance().homeJoints()));
  }

  void levelsTheGridOnTheScanFloorAndSaysWhatToDoNext() {
    ViewportWidget* view = m_window->viewport();
    if (!view) QSKIP("no OpenGL widgets on this platform");
    // The demo scan's floor is the plane through the true base with the true base's z axis
    // (resources/scans/README.md): the grid lies on it, below the seed.
    const Eigen::Isometry3d truth = test::demoScanTruth();
    const Eigen::Isometry3d grid = view->T_world_grid();
    const Eigen::Vector3d n = truth.linear().col(2);
    const double tilt_deg =
        std::acos(std::min(1.0, grid.linear().col(2).dot(n))) * 180.0 / 3.14159265358979;
    const double offset_mm = 1000.0 * n.dot(grid.translation() - truth.translation());
    qInfo("grid on the scan floor: %.2f° and %.1f mm from the true floor", tilt_deg, offset_mm);
    QVERIFY(tilt_deg < 0.5);
    QVERIFY(std::abs(offset_mm) < 15.0);
    const Eigen::Vector3d seed = m_controller->placement().seed().position_m;
    QVERIFY((grid.translation().head<2>() - seed.head<2>()).norm() < 1e-9);
    QVERIFY2(view->hintText().contains("seed cube"), qPrintable(view->hintText()));

    // A trajectory preview: the TCP path through every waypoint, at most kMaxGhosts ghosts.
    const JointVector q = m_controller->measuredJoints();
    std::vector<Eigen::VectorXd> joints(20, q);
    for (int i = 0; i < 20; ++i) joints[i][0] += 0.02 * i;
    view->setTrajectoryPreview(joints);
    QCOMPARE(view->previewPath().size(), std::size_t(20));
    QCOMPARE(view->previewGhosts(), std::size_t(ViewportWidget::kMaxGhosts));
    const int tip = m_controller->session()->robot().kinematics().tip_frame;
    const Eigen::Vector3d measured_tip = m_controller->placement().T_world_display() *
                                         m_controller->measuredPoses()[tip].translation();
    QVERIFY((view->previewPath().front() - measured_tip).norm() < 1e-9);
    view->setTrajectoryPreview({});
    QVERIFY(view->previewPath().empty());
  }

  void registersTheDemoRobotFromItsStartupSeed() {
    // What a newcomer does first: press Register Robot to Scan on the embedded default. The
    // demo scan's true pose is in resources/scans/README.md.
    auto* panel = m_window->findChild<RegistrationPanel*>();
    QVERIFY(panel);
    QSignalSpy finished(panel->job(), &RegistrationJob::finished);
    QVERIFY2(panel->startRegistration(), qPrintable(panel->resultText()));
    QVERIFY(finished.wait(120000));
    QVERIFY2(panel->resultText().contains("passes the gate"), qPrintable(panel->resultText()));
    QVERIFY(panel->acceptResult());
    QVERIFY2(panel->resultText().startsWith("Accepted"), qPrintable(panel->resultText()));
    QCOMPARE(m_controller->placement().placement(), Placement::Registered);
    if (m_window->viewport())
      QVERIFY2(m_window->viewport()->hintText().contains("referenced"),
               qPrintable(m_window->viewport()->hintText()));
    const test::PoseError e =
        test::poseError(test::demoScanTruth(), m_controller->placement().T_world_base());
    qInfo("demo registration: %s; error %.1f mm, %.2f°", qPrintable(panel->resultText()), e.mm,
          e.deg);
    QVERIFY(e.mm < 5.0);
    QVERIFY(e.deg < 0.5);
    m_controller->placement().setT_world_base(Eigen::Isometry3d::Identity());
  }

  void stopHaltsAMotionInProgress() {
    QSignalSpy stopped(m_controller.get(), &SessionController::stopped);
    JointVector target = m_controller->guidance().homeJoints();
    target[0] = 90 * kDeg;  // at the 250 mm/s TCP cap this takes seconds
    QVERIFY(m_controller->guidance().commandJoints(target));
    QVERIFY(test::waitFor([&] { return m_controller->robot().status().moving; }, 2000));
    QTest::qWait(300);
    m_window->stopAction()->trigger();
    QCOMPARE(stopped.count(), 1);
    QVERIFY2(test::waitFor([&] { return !m_controller->robot().status().moving; }, 3000),
             "the robot kept moving after Stop");
    QVERIFY(test::waitSettled(*m_controller));
    QTest::qWait(400);  // the joints' own (second-order) response settles after the setpoint
    m_controller->poll();
    const JointVector halted = m_controller->measuredJoints();
    QVERIFY2(std::abs(halted[0] - target[0]) > 20 * kDeg, "Stop came too late to matter");
    QVERIFY(halted[0] > 1 * kDeg);  // it had started
    QTest::qWait(500);
    m_controller->poll();
    QVERIFY2(test::maxAbsDiff(m_controller->measuredJoints(), halted) < 1e-4,
             "the robot moved on after stopping");
    QCOMPARE(m_controller->session()->guidance().heldFrame(), -1);
    // Esc reaches the same action from anywhere in the window, the 3D view's native window too.
    QTest::keyClick(m_window->robotPanel()->jointSpinBox(3), Qt::Key_Escape);
    QCOMPARE(stopped.count(), 2);
    if (QWindow* view = m_window->viewport() ? m_window->viewport()->surface() : nullptr) {
      QTest::keyClick(view, Qt::Key_Escape);
      QCOMPARE(stopped.count(), 3);
    }
    QVERIFY(m_controller->guidance().home());
    QVERIFY(test::waitArrived(*m_controller, m_controller->guidance().homeJoints()));
  }

  void guidancePanelSetsTheEngine() {
    m_window->guidancePanel()->gainBox()->setValue(0.5);
    QCOMPARE(m_controller->session()->guidance().settings().push_pull.gain, 0.5);
    QCOMPARE(m_window->guidancePanel()->tcpCapBox()->value(), 250.0);
    m_window->guidancePanel()->tcpCapBox()->setValue(100.0);
    QCOMPARE(m_controller->robot().tcpSpeedCap(), 0.1);
    m_window->guidancePanel()->tcpCapBox()->setValue(250.0);
    m_window->guidancePanel()->gainBox()->setValue(1.0);
  }

  void rejectsAModelThatDoesNotLoad() {
    QSignalSpy failed(m_window->robotPanel(), &RobotPanel::modelLoadFailed);
    QVERIFY(!m_window->openModel("/nonexistent/robot.urdf"));
    QCOMPARE(failed.count(), 1);
    QVERIFY2(failed.at(0).at(0).toString().contains("/nonexistent/robot.urdf"),
             qPrintable(failed.at(0).at(0).toString()));
    QCOMPARE(QString::fromStdString(m_controller->session()->robot().model().name),
             QString("kuka_kr5_arc"));
    QVERIFY(m_window->logPanel()->text().contains("Cannot load /nonexistent/robot.urdf"));
  }

  void persistsLayoutAndRecentFiles() {
    m_window->close();  // saves the settings
    QSettings settings;
    QVERIFY(!settings.value("window/state").toByteArray().isEmpty());
    const QStringList recent = settings.value("recent/models").toStringList();
    QVERIFY(!recent.isEmpty());
    QVERIFY(recent.first().endsWith("kr5_arc.urdf"));
    QCOMPARE(settings.value("connection/robot").toString(), QString("sim"));
    m_window->show();
  }

 private:
  std::unique_ptr<SessionController> m_controller;
  std::unique_ptr<MainWindow> m_window;
};

QTEST_MAIN(MainWindowTest)
#include "main_window_test.moc"
