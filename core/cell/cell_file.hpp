#pragma once
/// Cell files: one JSON document (schema in FORMAT.md) that holds everything an engineer sets up
/// for a robot cell — the model and its package paths, the robot link and headset settings (the
/// pairing token only as a reference to its token file), the accepted registration or manual
/// placement with its date and quality, the registration seed and the last result's figures,
/// the scan, the view (the scan's colouring, the camera) and the trajectories (inline or as
/// files).
/// Saving is atomic (hg::writeFileAtomically). Loading validates everything and throws LoadError
/// naming the file and the field of the first problem; a newer schema version is refused.

#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/common/result.hpp"
#include "core/placement/robot_placement.hpp"
#include "core/trajectory/trajectory.hpp"

namespace hg {

/// The cell schema version this build writes and the newest it reads.
inline constexpr int kCellSchemaVersion = 1;

struct CellRobotLink {
  enum class Kind { None, Simulated, Rsi };
  Kind kind = Kind::Simulated;
  std::string host = "0.0.0.0";  ///< RSI: the address our server binds
  int port = 49152;              ///< RSI: the UDP port
  int cycle_ms = 4;              ///< RSI: the controller's cycle, 4 or 12 ms
};

struct CellHeadset {
  std::string address = "127.0.0.1";  ///< the address the headset server binds
  int port = 8765;                    ///< its TCP port
  std::filesystem::path token_file;   ///< where the pairing token is kept (never the token)
  bool start_at_open = true;          ///< start the server when the cell opens
};

/// The registration seed: the cube the operator places on the robot base in the scan (world).
struct CellSeed {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< the base origin's guess, world, m
  double yaw_rad = 0.0;                                  ///< its rotation about world z
};

/// The figures of the last registration result the app showed (RegistrationResults).
struct CellRegistrationResult {
  double rms_mm = 0;     ///< closest-point RMS over the inliers, mm
  double fitness = 0;    ///< inlier share of the model points, 0..1
  double overlap = 0;    ///< share of the robot surface the scan covers, 0..1
  double explained = 0;  ///< scan share near the robot that lies on it, 0..1
  double ambiguity = 0;  ///< runner-up / best support; NaN: not measured by the method
  int hypotheses = 0;    ///< poses refined by ICP
  int iterations = 0;    ///< ICP iterations of the chosen hypothesis
  double total_ms = 0;   ///< the run's time, ms
  double bound_mm = 0;   ///< 95 % bound on the base origin's error, mm; 0: none
  double bound_deg = 0;  ///< 95 % bound on the rotation error, degrees; 0: none
  std::vector<double> residual_history_mm;  ///< the final alignment's residual per iteration
};

/// How the 3D view looked: the scan's colouring and the orbit camera.
struct CellView {
  enum class ScanColoring { Height, Distance };
  std::optional<ScanColoring> scan_coloring;  ///< height ramp, or distance to the placed robot
  struct Camera {
    Eigen::Vector3d target = Eigen::Vector3d::Zero();  ///< the orbit centre, world, m
    double distance_m = 3.0;                           ///< eye to target, > 0
    double yaw_rad = 0.0;                              ///< the eye's direction about world z
    double pitch_rad = 0.0;                            ///< the eye's elevation, [-pi/2, pi/2]
  };
  std::optional<Camera> camera;
};

/// One trajectory of the cell: stored inline, or a reference to a trajectory file.
struct CellTrajectory {
  std::filesystem::path file;            ///< a reference (empty when inline)
  std::optional<Trajectory> trajectory;  ///< the trajectory (always set after loadCell())
};

struct Cell {
  std::filesystem::path model_file;  ///< .urdf or .xacro
  std::vector<std::filesystem::path> package_paths;
  CellRobotLink robot_link;
  CellHeadset headset;
  /// How the robot was placed in the headset's world, and how well (the file's "registration"):
  /// T_world_base, the kind, the registration's figures, date and quality. Loaded: Registered
  /// or Manual. Saved: Manual as "manual", Registered, Unverified and Stale as "registered" (a
  /// restored registration waits for a new accept anyway), None as null; the stale state and
  /// the drift check are not kept.
  std::optional<RobotPlacement> registration;
  std::optional<CellSeed> seed;                               ///< none: the app's own
  std::optional<CellRegistrationResult> registration_result;  ///< none: no result shown
  std::filesystem::path scan_file;                            ///< empty: none
  CellView view;
  std::vector<CellTrajectory> trajectories;
};

/// The document text. Paths inside the cell's folder are written relative to `cell_dir`
/// (so a cell folder can move); others stay absolute. Throws LoadError for an invalid
/// trajectory or a non-finite number.
std::string cellToJson(const Cell& cell, const std::filesystem::path& cell_dir);
/// Parses a document; relative paths resolve against `cell_dir`, referenced trajectory files
/// are loaded. `origin` names the document in error messages.
Cell parseCellJson(const std::string& text, const std::string& origin,
                   const std::filesystem::path& cell_dir);

/// Writes the cell atomically.
void saveCell(const Cell& cell, const std::filesystem::path& file);
/// Reads and validates a cell file.
Cell loadCell(const std::filesystem::path& file);
/// Reads a seed file kept beside a scan (resources/scans/demo_cell.seed.json): one JSON object
/// shaped as a cell's "seed" ("position_m", "yaw_rad"; other keys, such as "about", are
/// ignored). The error names the file and the field.
Result<CellSeed> loadSeedFile(const std::filesystem::path& file);

/// "none", "sim" or "rsi" (the names FORMAT.md uses).
const char* cellLinkKindName(CellRobotLink::Kind kind);
/// "height" or "distance" (the names FORMAT.md uses).
const char* cellScanColoringName(CellView::ScanColoring coloring);

}  // namespace hg
