#include "bridge/startup.hpp"

#include <QCoreApplication>
#include <cmath>
#include <optional>

#include "bridge/placement_adapter.hpp"
#include "bridge/resource_paths.hpp"
#include "bridge/session_controller.hpp"
#include "core/cell/cell_file.hpp"

namespace hg {
namespace {

std::string translated(const char* text, const std::string& arg) {
  return QCoreApplication::translate("hg::startSession", text)
      .arg(QString::fromStdString(arg))
      .toStdString();
}

/// The demo scan's seed (resources/scans/demo_cell.seed.json, beside the scan), or why there is
/// none in `error`.
std::optional<CellSeed> readDemoSeed(const std::filesystem::path& file, QString& error) {
  const Result<CellSeed> seed = loadSeedFile(file);
  if (!seed) {
    error = QString::fromStdString(seed.error().text());
    return std::nullopt;
  }
  return *seed;
}

}  // namespace

StartupResult startSession(SessionController& controller, const StartupRequest& request) {
  StartupResult result;
  const std::filesystem::path model = request.model.empty() ? bundledKr5Urdf() : request.model;
  std::string error;
  if (!controller.loadModel(model, request.package_paths, error)) {
    result.error = error;
    return result;
  }
  switch (request.robot) {
    case StartupRequest::Robot::Simulated:
      if (!controller.robot().connectSimulated(error))
        result.error =
            translated(QT_TRANSLATE_NOOP("hg::startSession", "simulated robot: %1"), error);
      break;
    case StartupRequest::Robot::Rsi:
      if (!controller.robot().connectRsi(request.rsi_host, request.rsi_port, error))
        result.error = translated(QT_TRANSLATE_NOOP("hg::startSession", "--robot rsi: %1"), error);
      break;
    case StartupRequest::Robot::None:
      break;
  }
  if (!result.error.empty()) return result;
  std::error_code ec;
  if (!request.scan.empty()) {
    if (!controller.scans().load(request.scan, error))
      result.error = translated(QT_TRANSLATE_NOOP("hg::startSession", "--scan: %1"), error);
  } else if (std::filesystem::exists(demoScanFile(), ec)) {
    if (!controller.scans().load(demoScanFile(), error)) {
      result.scan_status =
          translated(QT_TRANSLATE_NOOP("hg::startSession", "Demo scan unreadable: %1"), error);
    } else if (request.model.empty()) {
      // The demo cell's robot stands about 1 m from the headset's start and 1.7 m below it
      // (resources/scans/README.md): the seed starts where its seed file says an operator would
      // drop the cube by the base, so that Register Robot to Scan places the bundled KR 5 at once.
      QString why;
      std::filesystem::path seed_file = demoScanFile();
      seed_file.replace_extension(".seed.json");
      if (const std::optional<CellSeed> seed = readDemoSeed(seed_file, why)) {
        controller.placement().setSeed(*seed);
        controller.log(SessionController::Info,
                       QCoreApplication::translate(
                           "hg::startSession",
                           "Seed placed near the demo robot's base: Register Robot to Scan "
                           "places the robot on the scan."));
      } else {
        controller.log(
            SessionController::Warning,
            QCoreApplication::translate("hg::startSession", "No seed placed: %1").arg(why));
      }
    }
  } else {
    result.scan_status = translated(
        QT_TRANSLATE_NOOP("hg::startSession", "No scan shown: the demo scan %1 does not exist yet"),
        demoScanFile().string());
    controller.log(SessionController::Warning, QString::fromStdString(result.scan_status));
  }
  return result;
}

}  // namespace hg
