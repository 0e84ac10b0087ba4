// The viewport's frame time on the demo cell: the bundled KR 5 placed in the demo scan at its
// true pose, the grid and the seed, at 1920 × 1080 along a fixed camera path (one orbit while
// zooming in and out). Three ways to show the same view, each run twice, interleaved:
//   moving — the product: ViewportWidget's native GL window, its frame swapped to the window
//            (ViewportWidget::renderNow()), the moving view's reduced frames (half the scan's
//            points, ViewportWidget::setReduceWhileMoving);
//   window — the same window drawing every frame in full (the path before it);
//   widget — the path before that, kept here only: a QOpenGLWidget drawing the same frame
//            (ViewportWidget::drawFrame into its framebuffer object), which Qt then composes
//            into its window (QWidget::repaint()).
// "draw" is the view's own GL work (finished with glFinish, ViewportWidget::setMeasureFrames),
// "frame" all of it up to the picture in the X server's window, "CPU" this process's (all its
// threads). "drag lag": a left drag's mouse move handed to Qt until the frame it brought is
// shown (the view orbits). "rest frame": once the path stops, the frame the view draws by itself
// at rest ("full" when it is not a reduced one). Not a test: figures only.
//
// Run under an X server with Mesa's software renderer (tests/bench/RESULTS.md):
//   LIBGL_ALWAYS_SOFTWARE=1 QT_QPA_PLATFORM=xcb xvfb-run -a -s "-screen 0 1920x1200x24"
//     build/ci/tests/bench/hg_bench_viewport [frames]   (one line)
#include <QApplication>
#include <QElapsedTimer>
#include <QMouseEvent>
#include <QOpenGLWidget>
#include <QTest>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <functional>
#include <vector>

#include "bridge/placement_adapter.hpp"
#include "bridge/scan_adapter.hpp"
#include "bridge/session_controller.hpp"
#include "bridge/startup.hpp"
#include "tests/support/registration_truth.hpp"
#include "widgets/viewport/viewport_widget.hpp"

using namespace hg;

namespace {

/// CPU time of this process (all its threads, llvmpipe's rasteriser threads included), ms.
double processCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

struct Stats {
  double median_ms = 0.0, p95_ms = 0.0, max_ms = 0.0;
};

Stats stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  if (v.empty()) return {};
  const auto at = [&](double q) {
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
  };
  return {at(0.5), at(0.95), v.back()};
}

/// The viewport as it was shown before: a QOpenGLWidget, here drawing `view`'s frame (the
/// view itself is never shown). Its input goes on to the view, which asks it for frames.
class ComposedView : public QOpenGLWidget {
 public:
  explicit ComposedView(ViewportWidget& view) : m_view(view) {
    setFormat(ViewportWidget::surfaceFormat());
  }
  ~ComposedView() override {
    makeCurrent();
    m_view.releaseGl();
    doneCurrent();
  }

 protected:
  void initializeGL() override { m_view.initializeGl(); }
  void paintGL() override {
    m_view.drawFrame(defaultFramebufferObject(), size(), devicePixelRatioF());
  }
  void mousePressEvent(QMouseEvent* event) override { forward(event); }
  void mouseMoveEvent(QMouseEvent* event) override { forward(event); }
  void mouseReleaseEvent(QMouseEvent* event) override { forward(event); }

 private:
  void forward(QEvent* event) {
    QCoreApplication::sendEvent(&m_view, event);
    update();
  }
  ViewportWidget& m_view;
};

struct Run {
  Stats draw, frame, cpu;
  int reduced = 0;  ///< frames drawn below full resolution
};

struct Path {
  const char* name;
  ViewportWidget& view;         ///< whose camera moves and whose frames are counted
  QWidget& shown;               ///< the widget on screen
  std::function<void()> frame;  ///< draws one frame and shows it, synchronously
  bool reduce = false;          ///< the view's reduced frames while it moves
};

/// Draws `n` frames along the camera path (after ten of warm-up).
Run runPath(const Path& path, int n, const Eigen::Vector3d& target, double distance, double yaw,
            double pitch) {
  std::vector<double> draw_ms, frame_ms, cpu_ms;
  int reduced = 0;
  QElapsedTimer clock;
  for (int i = -10; i < n; ++i) {
    const double t = std::max(0, i) / static_cast<double>(n);
    path.view.camera().setView(target, distance * (1.0 - 0.45 * std::sin(2.0 * M_PI * t)),
                               yaw + 2.0 * M_PI * t, pitch);
    const double cpu_start_ms = processCpuMs();
    clock.start();
    path.frame();
    const double wall_ms = static_cast<double>(clock.nsecsElapsed()) * 1e-6;
    if (i < 0) continue;
    draw_ms.push_back(path.view.lastFrameMs());
    frame_ms.push_back(wall_ms);
    cpu_ms.push_back(processCpuMs() - cpu_start_ms);
    if (path.view.lastFrameReduced()) ++reduced;
  }
  return Run{stats(draw_ms), stats(frame_ms), stats(cpu_ms), reduced};
}

/// The frame the view draws by itself once the camera path stopped (its rest timer): "full",
/// "reduced", or "none" within 2 s.
const char* restFrame(const ViewportWidget& view) {
  const std::size_t before = view.framesDrawn();
  QElapsedTimer clock;
  clock.start();
  while (view.framesDrawn() == before && clock.elapsed() < 2000)
    QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
  if (view.framesDrawn() == before) return "none";
  return view.lastFrameReduced() ? "reduced" : "full";
}

/// A left drag from the view's corner (off the robot: it orbits) sent to `receiver` (what the
/// window system's events reach: the view's native window, or the QOpenGLWidget): per mouse
/// move, the time from handing it to Qt until the view has drawn the frame it asked for.
Stats dragLag(const Path& path, QObject& receiver, int moves) {
  const auto send = [&](QEvent::Type type, QPoint at, Qt::MouseButton button,
                        Qt::MouseButtons buttons) {
    QMouseEvent event(type, at, path.shown.mapToGlobal(at), button, buttons, Qt::NoModifier);
    QCoreApplication::sendEvent(&receiver, &event);
  };
  const QPoint start(60, path.shown.height() - 60);
  send(QEvent::MouseButtonPress, start, Qt::LeftButton, Qt::LeftButton);
  QCoreApplication::processEvents();
  std::vector<double> lag_ms;
  QElapsedTimer clock;
  QPoint at = start;
  for (int k = 1; k <= moves; ++k) {
    at = start + QPoint(4 * k, -2 * k);
    const std::size_t before = path.view.framesDrawn();
    clock.start();
    send(QEvent::MouseMove, at, Qt::NoButton, Qt::LeftButton);
    while (path.view.framesDrawn() == before && clock.elapsed() < 2000)
      QCoreApplication::processEvents(QEventLoop::AllEvents, 1);
    lag_ms.push_back(static_cast<double>(clock.nsecsElapsed()) * 1e-6);
  }
  send(QEvent::MouseButtonRelease, at, Qt::LeftButton, Qt::NoButton);
  QCoreApplication::processEvents();
  return stats(lag_ms);
}

}  // namespace

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  const int frames = argc > 1 ? std::max(10, std::atoi(argv[1])) : 300;
  SessionControllerOptions options;
  options.poll_timer = false;  // nothing but the camera path asks for frames
  SessionController controller(options);
  const StartupResult started = startSession(controller, StartupRequest{});
  if (!started.error.empty()) {
    std::fprintf(stderr, "bench_viewport: %s\n", started.error.c_str());
    return 1;
  }
  if (controller.scans().scan().empty()) {
    std::fprintf(stderr, "bench_viewport: the demo scan did not load (%s)\n",
                 started.scan_status.c_str());
    return 1;
  }
  controller.placement().placeManually(test::demoScanTruth());
  controller.poll();

  const QSize size(1920, 1080);
  ViewportWidget view(controller);
  view.setFixedSize(size);
  ViewportWidget composed_view(controller);  // never shown: ComposedView shows its frames
  composed_view.resize(size);
  ComposedView composed(composed_view);
  composed.setFixedSize(size);
  const auto show = [](QWidget& widget) {
    widget.show();
    const bool exposed = QTest::qWaitForWindowExposed(&widget);
    QTest::qWait(100);
    return exposed;
  };
  if (!show(view) || !view.renderNow()) {
    std::fprintf(stderr, "bench_viewport: the view was never exposed (no X server?)\n");
    return 1;
  }
  if (!view.glAvailable()) {
    std::fprintf(stderr, "bench_viewport: no OpenGL context\n");
    return 1;
  }
  view.fitView();
  view.setMeasureFrames(true);
  composed_view.setMeasureFrames(true);
  composed_view.setReduceWhileMoving(false);
  const OrbitCamera& camera = view.camera();
  const Eigen::Vector3d target = camera.target();
  const double distance = camera.distance(), yaw = camera.yaw(), pitch = camera.pitch();
  composed_view.restoreCamera(target, distance, yaw, pitch);
  view.hide();

  const Path moving{"moving", view, view, [&] { view.renderNow(); }, true};
  const Path window{"window", view, view, [&] { view.renderNow(); }, false};
  const Path widget{"widget", composed_view, composed, [&] { composed.repaint(); }, false};
  const ViewportDisplay shown = view.display();
  const ViewportDisplay nothing{false, false, false, false, false, false};
  struct Row {
    const char* name;
    Run cell, empty;
    Stats lag;
    const char* rest = nullptr;
    std::size_t points_moving = 0;
  };
  std::vector<Row> rows;
  for (int round = 0; round < 2; ++round)
    for (const Path* path : {&widget, &window, &moving}) {
      if (!show(path->shown)) {
        std::fprintf(stderr, "bench_viewport: the %s was never exposed\n", path->name);
        return 1;
      }
      path->view.setReduceWhileMoving(path->reduce);
      Row row{path->name, {}, {}, {}, nullptr, 0};
      row.cell = runPath(*path, frames, target, distance, yaw, pitch);
      row.points_moving = path->view.scanPointsDrawn();
      if (path == &moving) row.rest = restFrame(path->view);
      // The floor: the same path with nothing drawn, only the clear and the way to the screen.
      path->view.setDisplay(nothing);
      row.empty = runPath(*path, std::max(10, frames / 3), target, distance, yaw, pitch);
      path->view.setDisplay(shown);
      path->view.restoreCamera(target, distance, yaw, pitch);
      row.lag = dragLag(*path,
                        path != &widget ? static_cast<QObject&>(*view.surface())
                                        : static_cast<QObject&>(composed),
                        30);
      rows.push_back(row);
      path->shown.hide();
      QTest::qWait(100);
    }

  // Where a frame goes: each part of the picture alone in the window, in full and reduced.
  struct Part {
    const char* name;
    ViewportDisplay display;
    bool reduce;
    Run run;
  };
  std::vector<Part> parts{
      {"robot", {false, false, false, false, false, true}, false, {}},
      {"scan", {false, true, false, false, false, false}, false, {}},
      {"scan (moving)", {false, true, false, false, false, false}, true, {}},
      {"grid, seed, tracer", {true, false, false, true, true, false}, false, {}}};
  if (!show(view)) return 1;
  for (Part& part : parts) {
    view.setDisplay(part.display);
    view.setReduceWhileMoving(part.reduce);
    part.run = runPath(window, std::max(10, frames / 3), target, distance, yaw, pitch);
  }
  view.setDisplay(shown);
  view.hide();

  std::printf("OpenGL: %s\n", qPrintable(view.glDescription()));
  std::printf("scene: %zu scan points, %d x %d, %d frames per run\n",
              controller.scans().scan().points.size(), size.width(), size.height(), frames);
  std::printf("%-34s %10s %10s %10s\n", "median / p95 / max, ms", "median", "p95", "max");
  for (const Row& r : rows) {
    const auto line = [&](const char* what, const Stats& s) {
      std::printf("%-6s %-27s %10.2f %10.2f %10.2f\n", r.name, what, s.median_ms, s.p95_ms,
                  s.max_ms);
    };
    line("draw (GL + glFinish)", r.cell.draw);
    line("frame", r.cell.frame);
    line("CPU per frame", r.cell.cpu);
    line("empty view: draw", r.empty.draw);
    line("empty view: frame", r.empty.frame);
    line("empty view: CPU per frame", r.empty.cpu);
    line("drag lag (move to frame)", r.lag);
    std::printf(
        "%-6s frames per second (median frame): %.1f; %d of %d frames reduced, %zu scan "
        "points drawn while moving",
        r.name, 1000.0 / r.cell.frame.median_ms, r.cell.reduced, frames, r.points_moving);
    if (r.rest) std::printf("; the rest frame: %s", r.rest);
    std::printf("\n");
  }
  std::printf("parts alone in the window (each with the empty view's clear, hint and swap):\n");
  for (const Part& part : parts)
    std::printf("part   %-27s draw %6.2f / %6.2f, CPU %6.2f / %6.2f\n", part.name,
                part.run.draw.median_ms, part.run.draw.p95_ms, part.run.cpu.median_ms,
                part.run.cpu.p95_ms);
  return 0;
}
