#include "bridge/cell_adapter.hpp"

#include <cmath>

#include "bridge/registration_job.hpp"
#include "bridge/scan_data.hpp"
#include "bridge/session_controller.hpp"
#include "core/session/session_setup.hpp"

namespace hg {

CellRegistrationResult cellRegistrationResult(const RegistrationResult& r) {
  CellRegistrationResult figures;
  figures.rms_mm = r.rms_mm;
  figures.fitness = r.fitness;
  figures.overlap = r.overlap;
  figures.explained = r.explained;
  figures.ambiguity = r.ambiguity;
  figures.hypotheses = r.hypotheses;
  figures.iterations = r.iterations;
  figures.total_ms = r.total_ms;
  figures.bound_mm = r.bound_mm;
  figures.bound_deg = r.bound_deg;
  figures.residual_history_mm = r.residual_history_mm;
  return figures;
}

RegistrationResult registrationResult(const CellRegistrationResult& figures) {
  RegistrationResult r;
  r.status = RegistrationStatus::Ok;
  r.rms_mm = figures.rms_mm;
  r.fitness = figures.fitness;
  r.overlap = figures.overlap;
  r.explained = figures.explained;
  r.ambiguity = figures.ambiguity;
  r.hypotheses = figures.hypotheses;
  r.iterations = figures.iterations;
  r.total_ms = figures.total_ms;
  r.bound_mm = figures.bound_mm;
  r.bound_deg = figures.bound_deg;
  r.residual_history_mm = figures.residual_history_mm;
  return r;
}

Cell captureCell(const SessionController& controller, const CellWindowState& window) {
  Cell cell;
  cell.model_file = controller.modelFile();
  const Session* session = controller.session();
  if (session) cell.package_paths = session->settings().model.packages.package_paths;
  const RobotLinkAdapter& robot = controller.robot();
  if (!robot.connected()) {
    cell.robot_link.kind = CellRobotLink::Kind::None;
  } else if (robot.spec().kind == LinkSpec::Kind::Simulated) {
    cell.robot_link.kind = CellRobotLink::Kind::Simulated;
  } else {
    cell.robot_link.kind = CellRobotLink::Kind::Rsi;
    cell.robot_link.host = robot.spec().host;
    cell.robot_link.port = robot.spec().port;
  }
  cell.robot_link.cycle_ms = static_cast<int>(std::lround(robot.rsiCycle() * 1000));
  cell.headset.address = window.headset_address.toStdString();
  cell.headset.port = window.headset_port;
  cell.headset.token_file = window.token_file;
  cell.headset.start_at_open = window.headset_serving;
  const PlacementAdapter& placement = controller.placement();
  if (session && placement.placement() != Placement::None)
    cell.registration = placement.current();  // saved as the file keeps it (Cell::registration)
  cell.seed = placement.seed();
  if (window.registration_result)
    cell.registration_result = cellRegistrationResult(*window.registration_result);
  cell.scan_file = controller.scans().scan().file;
  if (!controller.scans().scan().empty())
    cell.view.scan_coloring = controller.scans().coloring() == ScanColoring::Distance
                                  ? CellView::ScanColoring::Distance
                                  : CellView::ScanColoring::Height;
  cell.view.camera = window.camera;
  for (const Trajectory& t : window.trajectories) cell.trajectories.push_back({{}, t});
  return cell;
}

bool restoreCell(SessionController& controller, const Cell& cell, std::string& error) {
  const bool loaded =
      controller.session() && controller.modelFile() == cell.model_file &&
      controller.session()->settings().model.packages.package_paths == cell.package_paths;
  if (!loaded && !controller.loadModel(cell.model_file, cell.package_paths, error)) return false;
  // The cell as every driver reads it (`serve --cell` too): link, placement, scan.
  bool has_link = true;
  const SessionSetup setup = setupFromCell(cell, &has_link);
  RobotLinkAdapter& robot = controller.robot();
  robot.setRsiCycle(cell.robot_link.cycle_ms / 1000.0);
  if (!has_link)
    robot.disconnectRobot();
  else if (!robot.connectTo(setup.robot, error))
    return false;
  PlacementAdapter& placement = controller.placement();
  if (setup.world_base) {
    placement.placeManually(*setup.world_base);
  } else if (setup.registration) {
    // Restored unverified: a headset's world frame is new every session.
    placement.restoreRegistration(*setup.registration);
  } else {
    placement.setT_world_base(Eigen::Isometry3d::Identity());
  }
  if (cell.seed) placement.setSeed(*cell.seed);
  bool scan_loaded = false;
  if (!setup.scan_file.empty() && controller.scans().scan().file != setup.scan_file) {
    std::string scan_error;
    scan_loaded = controller.scans().load(setup.scan_file, scan_error);
    if (!scan_loaded)
      controller.log(SessionController::Warning,
                     SessionController::tr("Cell: the scan cannot be opened: %1")
                         .arg(QString::fromStdString(scan_error)));
  }
  // The colouring the cell was saved with: distance to the placed robot needs a placement.
  ScanAdapter& scans = controller.scans();
  if (cell.view.scan_coloring == CellView::ScanColoring::Distance &&
      placement.placement() != Placement::None) {
    scans.setColors(placedRobotDistanceColors(controller), ScanColoring::Distance);
  } else if (cell.view.scan_coloring == CellView::ScanColoring::Height &&
             scans.coloring() != ScanColoring::Height && !scan_loaded) {
    ScanData heights = scans.scan();
    colorByHeight(heights);
    scans.setColors(std::move(heights.colors), ScanColoring::Height);
  }
  return true;
}

}  // namespace hg
