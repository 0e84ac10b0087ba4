#pragma once
/// An indexed triangle mesh in single precision (meshes can hold millions of triangles).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace hg {

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;                      ///< metres, in the mesh's own frame
  std::vector<Eigen::Matrix<std::uint32_t, 3, 1>> triangles;  ///< counter-clockwise = outward

  bool empty() const { return triangles.empty(); }
  /// Appends `other` to this mesh, re-indexing its triangles.
  void append(const TriangleMesh& other);
  /// Largest extent of the axis-aligned bounding box, metres (0 for an empty mesh).
  double maxExtent() const;
  /// Total surface area, square metres.
  double area() const;
};

}  // namespace hg
