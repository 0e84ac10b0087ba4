// handguide: the HandGuide desktop app.
#include <QApplication>
#include <QTimer>
#include <iostream>

#include "app/gui/gui_options.hpp"
#include "bridge/headset_server_adapter.hpp"
#include "bridge/session_controller.hpp"
#include "bridge/startup.hpp"
#include "core/cell/cell_file.hpp"
#include "widgets/language.hpp"
#include "widgets/main_window.hpp"
#include "widgets/panels/trajectory_panel.hpp"
#include "widgets/viewport/viewport_widget.hpp"

namespace {

hg::StartupRequest startupRequest(const hg::gui::GuiOptions& options) {
  hg::StartupRequest request;
  request.model = options.model;
  for (const auto& dir : options.package_paths) request.package_paths.emplace_back(dir);
  request.robot = options.robot == hg::gui::GuiOptions::Robot::Rsi
                      ? hg::StartupRequest::Robot::Rsi
                      : hg::StartupRequest::Robot::Simulated;
  request.rsi_host = options.rsi_host;
  request.rsi_port = options.rsi_port;
  request.scan = options.scan;
  return request;
}

/// Shows the window, waits for the robot's first state and a few frames, writes the PNG.
int takeScreenshot(QApplication& app, hg::MainWindow& window, const QString& file) {
  window.resize(1600, 1000);
  window.show();
  int status = 1;
  QTimer::singleShot(400, &window, [&] {
    if (window.viewport()) window.viewport()->fitView();
  });
  QTimer::singleShot(1500, &window, [&] {
    const QImage image = window.screenshot();
    if (image.isNull() || !image.save(file, "PNG")) {
      std::cerr << "handguide: cannot write the screenshot " << file.toStdString() << "\n";
    } else {
      status = 0;
    }
    app.quit();
  });
  app.exec();
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  const hg::gui::GuiOptionsResult parsed = hg::gui::parseGuiOptions(args);
  if (!parsed.error.empty()) {
    std::cerr << "handguide: " << parsed.error << "\n";
    return 2;
  }
  const hg::gui::GuiOptions& options = parsed.options;
  if (options.help) {
    std::cout << hg::gui::guiUsage();
    return 0;
  }
  if (options.version) {
    std::cout << "handguide " << HG_VERSION << "\n";
    return 0;
  }

  QApplication app(argc, argv);
  QApplication::setOrganizationName("HandGuide");
  QApplication::setApplicationName("handguide");
  QApplication::setApplicationDisplayName("HandGuide");
  QApplication::setApplicationVersion(HG_VERSION);
  QApplication::setDesktopFileName("handguide");
  hg::installTranslators(app, hg::interfaceLocale(QString::fromStdString(options.language)));

  hg::SessionController controller;
  std::optional<hg::Cell> cell;
  hg::StartupRequest request = startupRequest(options);
  if (!options.cell.empty()) {
    try {
      cell = hg::loadCell(options.cell);
    } catch (const std::exception& e) {
      std::cerr << "handguide: " << e.what() << "\n";
      return 1;
    }
    // The cell's model and link come in through MainWindow::openCell; start without a link.
    request.model = cell->model_file;
    request.package_paths = cell->package_paths;
    request.robot = hg::StartupRequest::Robot::None;
    if (!cell->scan_file.empty()) request.scan = cell->scan_file;
  }
  const hg::StartupResult started = hg::startSession(controller, request);
  if (!started.error.empty()) {
    std::cerr << "handguide: " << started.error << "\n";
    return 1;
  }
  hg::MainWindowOptions window_options;
  window_options.use_settings = options.screenshot.empty();
  hg::MainWindow window(controller, window_options);
  if (cell && !window.openCell(QString::fromStdString(options.cell))) {
    std::cerr << "handguide: "
              << controller.messages().value(controller.messages().size() - 1).toStdString()
              << "\n";
    return 1;
  }
  window.setScanStatus(QString::fromStdString(started.scan_status));
  if (!options.screenshot.empty())
    return takeScreenshot(app, window, QString::fromStdString(options.screenshot));
  // The headset server starts on loopback at launch (the web client at http://127.0.0.1:PORT/);
  // a port in use is reported and the app runs on without it.
  if (window.headset() && !cell) {
    const int port = options.headset_port.value_or(8765);
    std::string error;
    if (!window.headset()->start("127.0.0.1", static_cast<quint16>(port), error))
      std::cerr << "handguide: headset server on 127.0.0.1:" << port << ": " << error << "\n";
  }
  window.show();
  // The 3D view frames the robot at its first frame (ViewportWidget). Recordings a crash left in
  // the autosave folder are offered once the window is up.
  QTimer::singleShot(0, &window, [&] { window.trajectoriesPanel()->recoverAutosaves(); });
  return app.exec();
}
