#pragma once
/// The spatial scan the GUI shows and registers against (world frame), with its colouring.
///
/// Threading: GUI thread only.

#include <QObject>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "bridge/scan_data.hpp"
#include "core/model/triangle_mesh.hpp"

namespace hg {

/// How the scan's points are coloured: the height ramp it gets on loading, or the distance to
/// the robot model at a registration's pose (RegistrationJob's distanceColors()).
enum class ScanColoring { Height, Distance };

class ScanAdapter : public QObject {
  Q_OBJECT

 public:
  explicit ScanAdapter(QObject* parent = nullptr);

  /// Loads a spatial scan (world frame). On failure the old scan stays and `error` says why.
  bool load(const std::filesystem::path& file, std::string& error);
  void clear();
  /// Takes a mesh as the scan (e.g. the one the headset uploaded, world frame); `name` is shown
  /// where a file name would be.
  void setMesh(const TriangleMesh& mesh, const std::string& name);
  const ScanData& scan() const { return m_scan; }
  /// Counts the changes of the scan's points (a load, a mesh taken, a clear; not a recolouring).
  std::uint64_t generation() const { return m_generation; }
  /// The scan's floor plane (n·p + d = 0, n up), found when the scan was loaded.
  const std::optional<Eigen::Vector4d>& floor() const { return m_floor; }
  /// Replaces the per-vertex colours, which are `coloring` (e.g. distance to the model after
  /// registration); ignored unless there is one per point.
  void setColors(std::vector<Eigen::Vector4f> colors, ScanColoring coloring);
  /// What the colours show now (Height after a load or a mesh taken).
  ScanColoring coloring() const { return m_coloring; }

 signals:
  void scanChanged();
  /// A line for the session log (SessionController::Level).
  void message(int level, const QString& text);

 private:
  ScanData m_scan;
  std::uint64_t m_generation = 0;
  std::optional<Eigen::Vector4d> m_floor;
  ScanColoring m_coloring = ScanColoring::Height;
};

}  // namespace hg
