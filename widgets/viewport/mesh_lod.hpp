#pragma once
/// Level of detail for large scan meshes: vertex clustering on a uniform grid (Rossignac and
/// Borrel 1993). Each occupied cell becomes one vertex (the mean of its vertices, their mean
/// colour); triangles whose corners fall in three different cells survive, re-indexed. The
/// viewport draws the coarse mesh on software rasterisers when a scan exceeds the triangle
/// budget, so a 1-million-triangle scan stays interactive instead of being dropped, and the
/// robot's coarse link meshes while the view moves (SceneRenderer::kCoarseRobotShare).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "bridge/scan_data.hpp"

namespace hg {

/// `scan` (a mesh) reduced to at most `max_triangles` by clustering on the finest grid (cells
/// doubling from a start guess) that meets the budget. Meshes already within it come back as
/// they are. `cell_m` receives the cell size used (0 when unchanged).
ScanData clusterVertices(const ScanData& scan, std::size_t max_triangles, double* cell_m = nullptr);

}  // namespace hg
