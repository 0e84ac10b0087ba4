// The 3D viewport on the embedded default, rendered offscreen (Mesa llvmpipe under Xvfb):
// image content and placement, the screen showing the frame, input through its native window,
// mouse teleoperation against an independent guidance engine,
// end-effector drag, and frame times against an empty scene (printed, never asserted).
#include <QApplication>
#include <QOpenGLContext>
#include <QScreen>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <QVBoxLayout>
#include <QWheelEvent>
#include <QWindow>
#include <algorithm>
#include <functional>
#include <memory>
#include <random>

#include "bridge/resource_paths.hpp"
#include "core/registration/scan_io.hpp"
#include "tests/bridge/bridge_test_support.hpp"
#include "widgets/viewport/picking.hpp"
#include "widgets/viewport/viewport_widget.hpp"

using namespace hg;

namespace {

/// The robot's bounding box on screen (widget pixels) at the measured pose.
QRectF robotScreenRect(const SessionController& c, const OrbitCamera& camera) {
  const Session& s = *c.session();
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (const Link& link : s.robot().model().links) {
    const int frame = s.robot().kinematics().frameIndex(link.name);
    for (const LinkGeometry& g : link.visuals) {
      const Eigen::Affine3d T =
          c.placement().T_world_display() * c.measuredPoses()[frame] * g.T_link_geometry;
      for (const auto& v : g.mesh.vertices) {
        const Eigen::Vector3d p = camera.project(T * v.cast<double>());
        x0 = std::min(x0, p.x());
        y0 = std::min(y0, p.y());
        x1 = std::max(x1, p.x());
        y1 = std::max(y1, p.y());
      }
    }
  }
  return QRectF(QPointF(x0, y0), QPointF(x1, y1));
}

int countPixels(const QImage& image, bool (*test)(QRgb), const QRectF& inside = {},
                int* in = nullptr) {
  int n = 0, n_in = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x)
      if (test(image.pixel(x, y))) {
        ++n;
        if (inside.adjusted(-3, -3, 3, 3).contains(QPointF(x, y))) ++n_in;
      }
  if (in) *in = n_in;
  return n;
}

QStringList* g_warnings = nullptr;
QtMessageHandler g_previous_handler = nullptr;

void recordWarning(QtMsgType type, const QMessageLogContext& context, const QString& message) {
  if (g_warnings && (type == QtWarningMsg || type == QtCriticalMsg)) g_warnings->append(message);
  if (g_previous_handler) g_previous_handler(type, context, message);
}

/// Qt's warnings (and critical messages) while `what` runs.
QStringList warningsDuring(const std::function<void()>& what) {
  QStringList warnings;
  g_warnings = &warnings;
  g_previous_handler = qInstallMessageHandler(recordWarning);
  what();
  qInstallMessageHandler(g_previous_handler);
  g_warnings = nullptr;
  return warnings;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

class ViewportTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    test::isolateSettings();
    if (!ViewportWidget::platformSupported())
      QSKIP("this Qt platform has no OpenGL widgets: run under xvfb-run with QT_QPA_PLATFORM=xcb");
    m_controller = std::make_unique<SessionController>();
    const StartupResult started = startSession(*m_controller, StartupRequest{});
    QVERIFY2(started.error.empty(), started.error.c_str());
    // The robot alone: these checks find it on screen, the demo scan would only crowd the view.
    m_controller->scans().clear();
    // The demo's seed by its (unregistered) robot would be out of view.
    m_controller->placement().setSeed(CellSeed{});
    QVERIFY(test::waitSettled(*m_controller));
    m_view = std::make_unique<ViewportWidget>(*m_controller);
    m_view->resize(800, 600);
    m_view->show();
    QVERIFY(QTest::qWaitForWindowExposed(m_view.get()));
    m_view->grabFramebuffer();  // initialises GL
    if (!m_view->glAvailable() || !m_view->context() || !m_view->context()->isValid())
      QSKIP("no OpenGL context on this platform: run under xvfb-run");
    qInfo("OpenGL: %s", qPrintable(m_view->glDescription()));
    m_view->setViewPreset(ViewPreset::Front);
    m_view->fitView();
  }

  void cleanupTestCase() {
    m_view.reset();
    m_controller.reset();
  }

  void rendersTheRobotWhereItIs() {
    const QImage image = m_view->grabFramebuffer().convertToFormat(QImage::Format_RGB32);
    QVERIFY(!image.isNull());
    const qreal dpr = image.width() / static_cast<qreal>(m_view->width());
    QVERIFY(test::countNot(image, image.pixel(2, 2)) > image.width() * image.height() / 50);
    QRectF expected = robotScreenRect(*m_controller, m_view->camera());
    expected = QRectF(expected.topLeft() * dpr, expected.size() * dpr);
    QVERIFY2(expected.width() > 100 && expected.height() > 100,
             "the fitted robot should fill a good part of the view");
    int inside = 0;
    const int orange = countPixels(image, test::isOrange, expected, &inside);
    qInfo("robot: %d orange pixels, %d inside its projected box", orange, inside);
    QVERIFY2(orange > 3000, "the KR 5's orange links are missing from the image");
    QVERIFY2(inside >= orange * 0.99, "orange pixels outside the robot's projected box");
    // The orange comes from the robot: without it there is none.
    ViewportDisplay display = m_view->display();
    display.robot = false;
    m_view->setDisplay(display);
    const QImage empty = m_view->grabFramebuffer().convertToFormat(QImage::Format_RGB32);
    display.robot = true;
    m_view->setDisplay(display);
    QVERIFY(countPixels(empty, test::isOrange) < orange / 100);
  }

  void theScreenShowsTheFrame() {
    // The view swaps its frames straight to its native window: what the X server shows there is
    // the frame grabFramebuffer() draws, the hint's box included.
    const std::size_t before = m_view->framesDrawn();
    m_view->requestFrame();
    QVERIFY(test::waitFor([&] { return m_view->framesDrawn() > before; }));
    QCoreApplication::processEvents();
    const QImage frame = m_view->grabFramebuffer().convertToFormat(QImage::Format_RGB32);
    const QPoint at = m_view->mapToGlobal(QPoint(0, 0));
    const QImage screen = m_view->screen()
                              ->grabWindow(0, at.x(), at.y(), m_view->width(), m_view->height())
                              .toImage()
                              .convertToFormat(QImage::Format_RGB32);
    QCOMPARE(screen.size(), frame.size());  // both in device pixels
    const int dpr = frame.width() / m_view->width();
    int differ = 0;
    for (int y = 0; y < frame.height(); ++y)
      for (int x = 0; x < frame.width(); ++x) {
        const QRgb a = frame.pixel(x, y), b = screen.pixel(x, y);
        if (std::max({std::abs(qRed(a) - qRed(b)), std::abs(qGreen(a) - qGreen(b)),
                      std::abs(qBlue(a) - qBlue(b))}) > 8)
          ++differ;
      }
    qInfo("screen against frame: %d of %lld pixels differ", differ,
          static_cast<long long>(frame.width()) * frame.height());
    QVERIFY2(countPixels(screen, test::isOrange) > 3000, "the robot is not on the screen");
    QVERIFY2(differ < frame.width() * frame.height() / 1000, "the screen shows another picture");
    // The hint's dark box sits in the top left corner, over the lighter background.
    const QRgb box = screen.pixel(12 * dpr, 12 * dpr);
    const QRgb background = screen.pixel((m_view->width() - 12) * dpr, 12 * dpr);
    QVERIFY2(qGray(box) < qGray(background), "no hint box on the screen");
  }

  void theNativeWindowsInputReachesTheView() {
    // The window system's events go to the native window; it passes them on to the view.
    const int link3 = m_controller->session()->robot().kinematics().frameIndex("link_3");
    const QPoint on_link = linkPixel("link_3");
    QVERIFY(!on_link.isNull());
    QWindow* surface = m_view->surface();
    QTest::mouseMove(surface, QPoint(4, m_view->height() - 4));
    QCOMPARE(surface->cursor().shape(), Qt::ArrowCursor);
    QTest::mouseMove(surface, on_link);
    QCOMPARE(surface->cursor().shape(), Qt::OpenHandCursor);
    QTest::mousePress(surface, Qt::LeftButton, {}, on_link);
    QCOMPARE(m_view->teleop().heldFrame(), link3);
    QTest::mouseRelease(surface, Qt::LeftButton, {}, on_link);
    QCOMPARE(m_view->teleop().heldFrame(), -1);
    // A wheel step on it zooms the camera.
    const double distance = m_view->camera().distance();
    const QPoint centre(m_view->width() / 2, m_view->height() / 2);
    QWheelEvent wheel(centre, m_view->mapToGlobal(centre), QPoint(), QPoint(0, 120), Qt::NoButton,
                      Qt::NoModifier, Qt::NoScrollPhase, false);
    QCoreApplication::sendEvent(surface, &wheel);
    QVERIFY(m_view->camera().distance() < distance);
    QVERIFY(test::waitSettled(*m_controller));
    QVERIFY(m_controller->guidance().home());
    QVERIFY(test::waitArrived(*m_controller, m_controller->guidance().homeJoints()));
    m_view->fitView();
  }

  void mouseDragOnLink3MovesJointsAsTheEnginePredicts() {
    const Session& session = *m_controller->session();
    const int link3 = session.robot().kinematics().frameIndex("link_3");
    QVERIFY(link3 >= 0);
    const QPoint start = linkPixel("link_3");
    QVERIFY2(!start.isNull(), "no pixel of link 3 found");
    std::vector<HandFrame> frames;
    const auto recording = connect(m_controller.get(), &SessionController::handFrameSent, this,
                                   [&](const HandFrame& f) { frames.push_back(f); });
    GuidanceEngine expected(session.robot().model(), session.robot().kinematics(),
                            session.guidance().settings());
    expected.reset(session.guidance().joints());
    const JointVector q0 = session.guidance().joints();

    const OrbitCamera& camera = m_view->camera();
    std::vector<QPoint> path{start};
    for (int k = 1; k <= 12; ++k) path.push_back(start + QPoint(5 * k, -4 * k));
    // Where the press lands on link 3 (computed before the drag moves it).
    const RobotPick pick = pickRobot(
        session.robot().model(), session.robot().kinematics(), m_controller->measuredPoses(),
        m_controller->placement().T_world_display(), camera.rayThrough(start.x(), start.y()));
    QTest::mousePress(m_view.get(), Qt::LeftButton, {}, start);
    QCOMPARE(m_view->teleop().heldFrame(), link3);
    // A drag the robot can follow (about 0.2 rad/s, within the TCP cap): the leash, which holds a
    // target that runs more than 0.25 s of motion ahead of the robot, does not bind (SessionRules
    // tests it).
    for (std::size_t k = 1; k < path.size(); ++k) {
      QTest::mouseMove(m_view.get(), path[k]);
      QTest::qWait(200);
    }
    // The held link is drawn yellow while held.
    const QImage held = m_view->grabFramebuffer().convertToFormat(QImage::Format_RGB32);
    QTest::mouseRelease(m_view.get(), Qt::LeftButton, {}, path.back());
    disconnect(recording);
    QCOMPARE(m_view->teleop().heldFrame(), -1);
    QVERIFY2(countPixels(held, test::isYellow) > 200, "the held link is not highlighted");

    QVERIFY2(frames.size() >= path.size(), qPrintable(QString::number(frames.size())));
    // Every virtual hand point lies on the drag plane (facing the camera at the grab depth) and
    // on the pointer's ray; the first is the grab point on link 3's surface.
    const Eigen::Affine3d T_world_display = m_controller->placement().T_world_display();
    const Eigen::Vector3d p0 = T_world_display * frames.front().position;
    QCOMPARE(pick.frame, link3);
    QVERIFY((pick.point - p0).norm() < 1e-6);
    for (const HandFrame& f : frames) {
      QCOMPARE(f.link_frame, link3);
      QVERIFY(f.hold);
      const Eigen::Vector3d p = T_world_display * f.position;
      QVERIFY(std::abs((p - p0).dot(camera.forward())) < 1e-9);
    }
    const Eigen::Vector3d last = T_world_display * frames.back().position;
    const Ray ray = camera.rayThrough(path.back().x(), path.back().y());
    QVERIFY((last - ray.origin).cross(ray.direction).norm() < 1e-9);
    // The independent engine fed the same hand points predicts the session's joints exactly.
    for (const HandFrame& f : frames) expected.processHand(f);
    const JointVector q = session.guidance().joints();
    QVERIFY2(test::maxAbsDiff(q, expected.joints()) < 1e-12,
             qPrintable(QString("session and engine disagree by %1 rad; moved %2 rad")
                            .arg(test::maxAbsDiff(q, expected.joints()))
                            .arg(test::maxAbsDiff(q, q0))));
    QVERIFY2(test::maxAbsDiff(q, q0) > 0.01, "the drag did not move the robot");
    for (int j = 3; j < 6; ++j) QCOMPARE(q[j], q0[j]);  // the wrist is outboard of link 3
    // Releasing the button is letting go of the enabling switch: the simulated robot comes to a
    // smooth stop on its way to the commanded joints (core/session rules), and rests there.
    QVERIFY2(test::waitFor(
                 [&] {
                   m_controller->poll();
                   return m_controller->session()->link().motionState() == MotionState::Idle;
                 },
                 8000),
             "the simulated robot did not come to rest after the release");
    const JointVector rest = m_controller->measuredJoints();
    QVERIFY2(test::maxAbsDiff(rest, q0) > 0.005, "the robot did not follow the drag");
    QVERIFY2(test::maxAbsDiff(rest, q0) <= test::maxAbsDiff(q, q0) + 1e-3,
             "the robot overshot the commanded joints");
    QVERIFY(m_controller->guidance().home());
    QVERIFY(test::waitArrived(*m_controller, m_controller->guidance().homeJoints()));
  }

  void stopEndsAMouseHold() {
    // Press on the robot, drag a little, Stop, drag on with the button still down: nothing moves.
    const QPoint start = linkPixel("link_3");
    QVERIFY(!start.isNull());
    int frames = 0;
    auto counter = connect(m_controller.get(), &SessionController::handFrameSent, this,
                           [&](const HandFrame&) { ++frames; });
    QTest::mousePress(m_view.get(), Qt::LeftButton, {}, start);
    QTest::mouseMove(m_view.get(), start + QPoint(10, -10));
    QVERIFY(frames >= 2);
    m_controller->stop();
    QCOMPARE(m_view->teleop().active(), Grab::None);
    const int before = frames;
    const JointVector q = m_controller->guidance().commandedJoints();
    for (int k = 2; k <= 6; ++k) QTest::mouseMove(m_view.get(), start + QPoint(10 * k, -10 * k));
    QTest::mouseRelease(m_view.get(), Qt::LeftButton, {}, start + QPoint(60, -60));
    disconnect(counter);
    QCOMPARE(frames, before);
    QCOMPARE(m_controller->guidance().commandedJoints(), q);
    QVERIFY(test::waitSettled(*m_controller));
    QVERIFY(m_controller->guidance().home());
    QVERIFY(test::waitArrived(*m_controller, m_controller->guidance().homeJoints()));
  }

  void endEffectorSphereDragTranslatesTheTool() {
    m_controller->setMode(GuidanceMode::EndEffectorDrag);
    const Session& session = *m_controller->session();
    const int tip = session.robot().kinematics().tip_frame;
    const Eigen::Isometry3d before = session.guidance().kinematics().T_base_link[tip];
    const Eigen::Vector3d c =
        m_view->camera().project(m_view->teleop().layout().T_world_tool.translation());
    const QPoint start(static_cast<int>(std::lround(c.x())), static_cast<int>(std::lround(c.y())));
    QTest::mousePress(m_view.get(), Qt::LeftButton, {}, start);
    QVERIFY(m_view->teleop().active() == Grab::EeTranslate);
    const QPoint end = start + QPoint(30, 0);
    QTest::mouseMove(m_view.get(), end);
    QTest::qWait(500);  // hold-to-run: the drag keeps converging while the button is down
    const Eigen::Isometry3d target = m_view->teleop().eeTarget();
    QTest::mouseRelease(m_view.get(), Qt::LeftButton, {}, end);
    const Eigen::Isometry3d after = session.guidance().kinematics().T_base_link[tip];
    const Eigen::Vector3d moved = after.translation() - before.translation();
    // In the front view, 30 px to the right moves the tool along world +y (base = world here).
    QVERIFY2(moved.y() > 0.02, qPrintable(QString("moved %1 m").arg(moved.y())));
    QVERIFY((after.translation() - target.translation()).norm() < 1e-3);
    QVERIFY(std::abs(moved.x()) < 1e-3 && std::abs(moved.z()) < 1e-3);
    QVERIFY(Eigen::AngleAxisd(after.linear().transpose() * before.linear()).angle() < 1e-3);
    m_controller->setMode(GuidanceMode::LinkPushPull);
    QVERIFY(m_controller->guidance().home());
    QVERIFY(test::waitArrived(*m_controller, m_controller->guidance().homeJoints()));
  }

  void drawsOnlyWhenSomethingChanged() {
    // The session polls at 60 Hz; the view draws a frame only when a poll moved something.
    QVERIFY(test::waitSettled(*m_controller));
    QSignalSpy polls(m_controller.get(), &SessionController::stateUpdated);
    const auto waitPolls = [&](int n) {
      const qsizetype target = polls.count() + n;
      return test::waitFor([&] { return polls.count() >= target; });
    };
    // At rest, 30 polls pass without a frame. Something may still arrive first and be drawn
    // once (the collision world of the demo scan, built off the GUI thread, brings the clearance
    // line), so the quiet window is looked for over 20 such windows; a view that redraws on
    // every poll never finds one.
    std::size_t at_rest = m_view->framesDrawn();
    bool quiet = false;
    for (int window = 0; window < 20 && !quiet; ++window) {
      at_rest = m_view->framesDrawn();
      QVERIFY(waitPolls(30));
      quiet = m_view->framesDrawn() == at_rest;
    }
    QVERIFY2(quiet, "the view at rest kept drawing frames");
    // The robot moves: frames follow it; once it stands still again, they stop.
    JointVector q = m_controller->guidance().homeJoints();
    q[0] += 0.2;
    QVERIFY(m_controller->guidance().commandJoints(q));
    QVERIFY(test::waitArrived(*m_controller, q));
    QVERIFY(waitPolls(3));
    const std::size_t after_motion = m_view->framesDrawn();
    QVERIFY2(after_motion >= at_rest + 5, "the moving robot was not redrawn");
    QVERIFY(waitPolls(30));
    QCOMPARE(m_view->framesDrawn(), after_motion);
    // A wheel step moves the camera: one more frame.
    const QPoint centre(m_view->width() / 2, m_view->height() / 2);
    QWheelEvent wheel(centre, m_view->mapToGlobal(centre), QPoint(), QPoint(0, 120), Qt::NoButton,
                      Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(m_view.get(), &wheel);
    QVERIFY(test::waitFor([&] { return m_view->framesDrawn() > after_motion; }));
    QVERIFY(m_controller->guidance().home());
    QVERIFY(test::waitArrived(*m_controller, m_controller->guidance().homeJoints()));
    m_view->fitView();
  }

  void aMovingViewDrawsFewerPointsAndInFullAtRest() {
    // An orbit drag over the demo scan: once the camera moves from frame to frame the view draws
    // half of the scan's points and the robot's coarse meshes on software GL (everything in full
    // elsewhere); the frame it draws by itself once the drag rests, and a grab in the middle of
    // it, are full.
    std::string error;
    QVERIFY2(m_controller->scans().load(demoScanFile(), error), error.c_str());
    QVERIFY(!m_view->grabFramebuffer().isNull());
    QVERIFY(!m_view->lastFrameReduced());
    const std::size_t all = m_view->scanPointsDrawn();
    QVERIFY(all > 0 && all <= m_controller->scans().scan().points.size());
    const auto reducedPoints = static_cast<std::size_t>(
        std::lround(ViewportWidget::kMovingPointShare * static_cast<double>(all)));
    const QPoint start(20, m_view->height() - 20);  // off the robot: the drag orbits
    QTest::mousePress(m_view.get(), Qt::LeftButton, {}, start);
    int reduced = 0, full = 0;
    for (int k = 1; k <= 8; ++k) {
      const std::size_t before = m_view->framesDrawn();
      QTest::mouseMove(m_view.get(), start + QPoint(12 * k, -6 * k));
      QVERIFY(test::waitFor([&] { return m_view->framesDrawn() > before; }));
      if (m_view->lastFrameReduced()) {
        ++reduced;
        QCOMPARE(m_view->scanPointsDrawn(), reducedPoints);
        QVERIFY(m_view->robotTrianglesDrawn() < m_view->robotTriangles() / 2);
        if (reduced == 3) {
          // The coarse robot is where the robot is: on the screen, its orange lies in the
          // robot's projected box.
          QCoreApplication::processEvents();
          const QPoint at = m_view->mapToGlobal(QPoint(0, 0));
          const QImage screen =
              m_view->screen()
                  ->grabWindow(0, at.x(), at.y(), m_view->width(), m_view->height())
                  .toImage()
                  .convertToFormat(QImage::Format_RGB32);
          const qreal dpr = screen.width() / static_cast<qreal>(m_view->width());
          QRectF box = robotScreenRect(*m_controller, m_view->camera());
          box = QRectF(box.topLeft() * dpr, box.size() * dpr);
          int inside = 0;
          const int orange = countPixels(screen, test::isOrange, box, &inside);
          QVERIFY2(orange > 1000, "the coarse robot is missing from the screen");
          QVERIFY2(inside >= orange * 0.99, "the coarse robot's orange lies outside its box");
        }
      } else {
        ++full;
        QCOMPARE(m_view->scanPointsDrawn(), all);
        QCOMPARE(m_view->robotTrianglesDrawn(), m_view->robotTriangles());
      }
      if (k == 4) {  // a grab while the view moves is drawn in full
        QVERIFY(!m_view->grabFramebuffer().isNull());
        QVERIFY(!m_view->lastFrameReduced());
        QCOMPARE(m_view->scanPointsDrawn(), all);
      }
    }
    qInfo("drag: %d reduced and %d full frames while moving", reduced, full);
    if (m_view->softwareRendering())
      QVERIFY2(reduced >= 5, "the moving view drew its frames in full");
    else
      QCOMPARE(reduced, 0);
    // The pointer rests (the button still down): the view draws one full frame by itself.
    const std::size_t moved = m_view->framesDrawn();
    QVERIFY2(test::waitFor([&] { return m_view->framesDrawn() > moved; }, 2000) ||
                 !m_view->lastFrameReduced(),
             "no frame once the view rested");
    QVERIFY(!m_view->lastFrameReduced());
    QCOMPARE(m_view->scanPointsDrawn(), all);
    QCOMPARE(m_view->robotTrianglesDrawn(), m_view->robotTriangles());
    QTest::mouseRelease(m_view.get(), Qt::LeftButton, {}, start + QPoint(96, -48));
    m_controller->scans().clear();
    m_view->setViewPreset(ViewPreset::Front);
    m_view->fitView();
  }

  void closingFreesTheGlResourcesInTheirContext() {
    // The app's window goes with the view inside it: the top level's native window goes first
    // and takes the view's with it, before the view itself is deleted. The view's textures (its
    // text boxes), buffers and shaders are freed while their context is still current: Qt warns
    // ("Texture has not been destroyed") of any freed after. Also a view deleted on its own.
    for (const bool in_window : {true, false}) {
      auto window = std::make_unique<QWidget>();
      ViewportWidget* view = nullptr;
      std::unique_ptr<ViewportWidget> alone;
      if (in_window) {
        view = new ViewportWidget(*m_controller, window.get());
        (new QVBoxLayout(window.get()))->addWidget(view);
        window->resize(640, 480);
        window->show();
        QVERIFY(QTest::qWaitForWindowExposed(window.get()));
      } else {
        alone = std::make_unique<ViewportWidget>(*m_controller);
        view = alone.get();
        view->resize(640, 480);
        view->show();
        QVERIFY(QTest::qWaitForWindowExposed(view));
      }
      // A frame on screen and one grabbed: the hint's box is a texture by now.
      QVERIFY(test::waitFor([&] { return view->framesDrawn() > 0; }));
      QVERIFY(!view->grabFramebuffer().isNull());
      QVERIFY(!view->hintText().isEmpty());
      const QStringList warnings = warningsDuring([&] {
        window.reset();
        alone.reset();
      });
      QVERIFY2(warnings.isEmpty(), qPrintable((in_window ? QString("closing the window: ")
                                                         : QString("deleting the view: ")) +
                                              warnings.join(" | ")));
    }
  }

  void frameTimesAgainstAnEmptyScene() {
    // Software rendering: printed for the record, never asserted.
    QTemporaryDir dir;
    std::string scan_note = "demo scan";
    if (!std::filesystem::exists(demoScanFile())) {
      PointCloud cloud;  // a stand-in cell: floor and two walls, 150 000 points
      std::mt19937 rng(1);
      std::uniform_real_distribution<float> u(-2.0f, 2.0f), h(0.0f, 2.5f);
      for (int i = 0; i < 150000; ++i) {
        const int wall = i % 3;
        cloud.points.emplace_back(wall == 1 ? -2.0f : u(rng), wall == 2 ? 2.0f : u(rng),
                                  wall == 0 ? 0.0f : h(rng));
      }
      saveCloud(dir.filePath("cell.ply").toStdString(), cloud);
      std::string error;
      QVERIFY(m_controller->scans().load(dir.filePath("cell.ply").toStdString(), error));
      scan_note = "synthetic 150k-point cloud (demo scan missing)";
    }
    m_view->setMeasureFrames(true);
    auto measure = [&](const ViewportDisplay& display) {
      m_view->setDisplay(display);
      std::vector<double> ms;
      for (int i = 0; i < 8; ++i) m_view->grabFramebuffer();  // warm-up: uploads, shader variants
      for (int i = 0; i < 25; ++i) {
        m_view->grabFramebuffer();  // renders one frame; lastFrameMs() excludes the read-back
        ms.push_back(m_view->lastFrameMs());
      }
      return median(ms);
    };
    ViewportDisplay empty{false, false, false, false, false, false};
    ViewportDisplay robot{true, false, false, true, true, true};
    ViewportDisplay full{true, true, true, true, true, true};
    const double t_empty = measure(empty), t_robot = measure(robot), t_full = measure(full);
    const double t_grid = measure({true, false, false, false, false, false});
    const double t_robot_only = measure({false, false, false, false, false, true});
    const double t_scan = measure({false, true, false, false, false, false});
    const double t_zones = measure({false, false, true, false, false, false});
    const double t_seed = measure({false, false, false, true, false, false});
    const double t_no_scan = measure({true, false, true, true, true, true});
    const double t_no_zones = measure({true, true, false, true, true, true});
    qInfo(
        "  parts: grid %.2f, robot %.2f, scan %.2f, zones %.2f, seed %.2f ms; full without scan "
        "%.2f, without zones %.2f ms",
        t_grid, t_robot_only, t_scan, t_zones, t_seed, t_no_scan, t_no_zones);
    // A 1-million-triangle scan mesh (a wavy 708 × 708 vertex sheet) against the robot alone.
    ScanData before = m_controller->scans().scan();
    TriangleMesh sheet;
    const int n = 708;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const float x = -2.0f + 4.0f * i / (n - 1), y = -2.0f + 4.0f * j / (n - 1);
        sheet.vertices.emplace_back(x, y, 0.05f * std::sin(3.0f * x) * std::cos(2.0f * y));
      }
    for (int j = 0; j + 1 < n; ++j)
      for (int i = 0; i + 1 < n; ++i) {
        const std::uint32_t a = j * n + i, b = a + 1, c = a + n, d = c + 1;
        sheet.triangles.emplace_back(a, b, d);
        sheet.triangles.emplace_back(a, d, c);
      }
    m_controller->scans().setMesh(sheet, "sheet");
    const double t_robot_alone = measure({false, false, false, false, false, true});
    const double t_big = measure({false, true, false, false, false, true});
    qInfo(
        "1M-triangle scan (%zu triangles, %zu drawn): robot alone %.2f ms, robot + scan %.2f ms "
        "(%.2fx)",
        sheet.triangles.size(), m_view->scanTrianglesDrawn(), t_robot_alone, t_big,
        t_big / t_robot_alone);
    if (!before.empty()) {
      std::string error;
      QVERIFY(m_controller->scans().load(before.file, error));
    }
    m_view->setMeasureFrames(false);
    m_view->setDisplay(ViewportDisplay{});
    qInfo("frame time at %dx%d, %s, %s%s:", m_view->width(), m_view->height(),
          qPrintable(m_view->glDescription()), scan_note.c_str(),
          m_view->softwareRendering() ? " (software: no MSAA, lit per vertex, 12k-point budget)"
                                      : "");
    qInfo("  empty scene        %7.2f ms", t_empty);
    qInfo("  robot + grid       %7.2f ms  (%.1fx empty)", t_robot, t_robot / t_empty);
    qInfo("  robot + scan + zones %5.2f ms  (%.1fx empty)", t_full, t_full / t_empty);
    QVERIFY(t_empty > 0 && t_full > 0);
  }

 private:
  /// A pixel near the projected centre of a link's mesh where picking confirms that link.
  QPoint linkPixel(const std::string& name) const {
    const Session& session = *m_controller->session();
    const int frame = session.robot().kinematics().frameIndex(name);
    const auto& g =
        session.robot().model().links[session.robot().model().linkIndex(name)].visuals.front();
    const Eigen::Affine3d T = m_controller->placement().T_world_display() *
                              m_controller->measuredPoses()[frame] * g.T_link_geometry;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const auto& v : g.mesh.vertices) centroid += T * v.cast<double>();
    centroid /= static_cast<double>(g.mesh.vertices.size());
    const Eigen::Vector3d c = m_view->camera().project(centroid);
    QPoint best_pixel;
    double best = 1e9;
    for (int dy = -60; dy <= 60; dy += 4)
      for (int dx = -60; dx <= 60; dx += 4) {
        const QPoint p(static_cast<int>(c.x()) + dx, static_cast<int>(c.y()) + dy);
        if (m_view->pickFrameAt(p) == frame && std::hypot(dx, dy) < best) {
          best = std::hypot(dx, dy);
          best_pixel = p;
        }
      }
    return best_pixel;
  }

  std::unique_ptr<SessionController> m_controller;
  std::unique_ptr<ViewportWidget> m_view;
};

QTEST_MAIN(ViewportTest)
#include "viewport_test.moc"
