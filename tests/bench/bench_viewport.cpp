// The viewport's frame time on the demo cell: the bundled KR 5 placed in the demo scan at its
// true pose, the grid and the seed, at 1920 × 1080 along a fixed camera path (one orbit while
// zooming in and out, 300 frames). Each frame is drawn synchronously (repaint()) and finished
// with glFinish (ViewportWidget::setMeasureFrames), so the times are the whole GL work of a
// frame; "frame" adds Qt's composition of the view into its window. Not a test: figures only.
//
// Run under an X server with Mesa's software renderer (tests/bench/RESULTS.md):
//   LIBGL_ALWAYS_SOFTWARE=1 QT_QPA_PLATFORM=xcb xvfb-run -a -s "-screen 0 1920x1200x24"
//     build/ci/tests/bench/hg_bench_viewport [frames]   (one line)
#include <QApplication>
#include <QElapsedTimer>
#include <QTest>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <vector>

#include "tests/support/registration_truth.hpp"
#include "widgets/placement_adapter.hpp"
#include "widgets/scan_adapter.hpp"
#include "widgets/session_controller.hpp"
#include "widgets/startup.hpp"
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

  ViewportWidget view(controller);
  view.setFixedSize(1920, 1080);
  view.show();
  if (!QTest::qWaitForWindowExposed(&view)) {
    std::fprintf(stderr, "bench_viewport: the view was never exposed (no X server?)\n");
    return 1;
  }
  view.repaint();
  if (!view.glAvailable()) {
    std::fprintf(stderr, "bench_viewport: no OpenGL context\n");
    return 1;
  }
  view.fitView();
  view.setMeasureFrames(true);
  OrbitCamera& camera = view.camera();
  const Eigen::Vector3d target = camera.target();
  const double distance = camera.distance(), yaw = camera.yaw(), pitch = camera.pitch();

  struct Run {
    Stats gl, frame, cpu;
  };
  // Draws `n` frames along the camera path (after ten of warm-up).
  const auto run = [&](int n) {
    std::vector<double> gl_ms, frame_ms, cpu_ms;
    gl_ms.reserve(n);
    frame_ms.reserve(n);
    cpu_ms.reserve(n);
    QElapsedTimer clock;
    for (int i = -10; i < n; ++i) {
      const double t = std::max(0, i) / static_cast<double>(n);
      camera.setView(target, distance * (1.0 - 0.45 * std::sin(2.0 * M_PI * t)),
                     yaw + 2.0 * M_PI * t, pitch);
      const double cpu_start_ms = processCpuMs();
      clock.start();
      view.repaint();
      const double wall_ms = static_cast<double>(clock.nsecsElapsed()) * 1e-6;
      if (i < 0) continue;
      gl_ms.push_back(view.lastFrameMs());
      frame_ms.push_back(wall_ms);
      cpu_ms.push_back(processCpuMs() - cpu_start_ms);
    }
    return Run{stats(gl_ms), stats(frame_ms), stats(cpu_ms)};
  };
  const Run cell = run(frames);
  // The floor: the same path with nothing drawn, so only the clear and Qt's composition remain.
  const ViewportDisplay shown = view.display();
  view.setDisplay(ViewportDisplay{false, false, false, false, false, false});
  const Run empty = run(std::max(10, frames / 3));
  view.setDisplay(shown);

  std::printf("OpenGL: %s\n", qPrintable(view.glDescription()));
  std::printf("scene: %zu scan points (%zu drawn), 1920 x 1080, %d frames\n",
              controller.scans().scan().points.size(), view.scanPointsDrawn(), frames);
  std::printf("%-36s %10s %10s %10s\n", "", "median ms", "p95 ms", "max ms");
  const auto row = [](const char* name, const Stats& s) {
    std::printf("%-36s %10.2f %10.2f %10.2f\n", name, s.median_ms, s.p95_ms, s.max_ms);
  };
  row("paintGL + glFinish", cell.gl);
  row("frame (with composition)", cell.frame);
  row("CPU per frame (all threads)", cell.cpu);
  row("empty view: paintGL + glFinish", empty.gl);
  row("empty view: frame (with composition)", empty.frame);
  row("empty view: CPU per frame", empty.cpu);
  std::printf("frames per second (median frame): %.1f\n", 1000.0 / cell.frame.median_ms);
  return 0;
}
