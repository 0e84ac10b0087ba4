#include "bridge/scan_adapter.hpp"

#include "bridge/scan_floor.hpp"
#include "bridge/session_controller.hpp"

namespace hg {

ScanAdapter::ScanAdapter(QObject* parent) : QObject(parent) {}

bool ScanAdapter::load(const std::filesystem::path& file, std::string& error) {
  try {
    m_scan = loadScanData(file);
    m_coloring = ScanColoring::Height;
    ++m_generation;
    m_floor = findScanFloor(m_scan);
  } catch (const std::exception& e) {
    error = e.what();
    emit message(SessionController::Error,
                 tr("Cannot load the scan: %1").arg(QString::fromStdString(error)));
    return false;
  }
  emit message(SessionController::Info, tr("Loaded scan %1: %2 %3")
                                            .arg(QString::fromStdString(file.filename().string()))
                                            .arg(m_scan.points.size())
                                            .arg(m_scan.isMesh() ? tr("vertices") : tr("points")));
  emit scanChanged();
  return true;
}

void ScanAdapter::clear() {
  m_scan = ScanData{};
  m_coloring = ScanColoring::Height;
  ++m_generation;
  m_floor.reset();
  emit scanChanged();
}

void ScanAdapter::setMesh(const TriangleMesh& mesh, const std::string& name) {
  m_scan = ScanData{};
  m_scan.file = name;
  m_scan.points = mesh.vertices;
  ++m_generation;
  m_scan.triangles = mesh.triangles;
  colorByHeight(m_scan);
  m_coloring = ScanColoring::Height;
  m_floor = findScanFloor(m_scan);
  emit message(SessionController::Info, tr("Took the scan %1: %2 vertices, %3 triangles")
                                            .arg(QString::fromStdString(name))
                                            .arg(m_scan.points.size())
                                            .arg(m_scan.triangles.size()));
  emit scanChanged();
}

void ScanAdapter::setColors(std::vector<Eigen::Vector4f> colors, ScanColoring coloring) {
  if (colors.size() != m_scan.points.size()) return;
  m_scan.colors = std::move(colors);
  m_coloring = coloring;
  emit scanChanged();
}

}  // namespace hg
