#pragma once
/// What the desktop app opens at start: a model (the bundled KR 5 arc by default), a robot link
/// (the simulated robot by default) and a scan (the demo cell scan when it exists).

#include <filesystem>
#include <string>
#include <vector>

namespace hg {

class SessionController;

struct StartupRequest {
  std::filesystem::path model;  ///< empty: the bundled KR 5 arc
  std::vector<std::filesystem::path> package_paths;
  enum class Robot { Simulated, Rsi, None } robot = Robot::Simulated;
  std::string rsi_host;  ///< for Robot::Rsi
  int rsi_port = 0;
  std::filesystem::path scan;  ///< empty: the demo scan, when it exists
};

struct StartupResult {
  std::string error;        ///< empty on success; else why the app cannot start as asked
  std::string scan_status;  ///< for the status bar, e.g. that the demo scan is missing
};

/// Loads the model, connects the robot and loads the scan.
StartupResult startSession(SessionController& controller, const StartupRequest& request);

}  // namespace hg
