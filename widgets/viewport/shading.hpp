#pragma once
/// Vertex normals for drawing triangle meshes: CAD meshes (STL) need sharp edges kept sharp and
/// curved surfaces smooth, so normals are averaged only across edges flatter than a crease angle.

#include <vector>

#include "core/model/triangle_mesh.hpp"

namespace hg {

/// Non-indexed vertices for GL_TRIANGLES: per triangle corner x, y, z, nx, ny, nz. Normals
/// average the faces around a corner whose normals lie within `crease_deg` of the corner's face.
std::vector<float> shadedVertices(const TriangleMesh& mesh, double crease_deg = 35.0);
/// One area-weighted unit normal per vertex of an indexed mesh (a scan).
std::vector<Eigen::Vector3f> vertexNormals(
    const std::vector<Eigen::Vector3f>& vertices,
    const std::vector<Eigen::Matrix<std::uint32_t, 3, 1>>& triangles);

}  // namespace hg
