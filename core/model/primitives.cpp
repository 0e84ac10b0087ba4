#include "core/model/primitives.hpp"

#include <cmath>
#include <numbers>

namespace hg {
namespace {

using Index = std::uint32_t;

void addTriangle(TriangleMesh& mesh, Index a, Index b, Index c) {
  mesh.triangles.emplace_back(a, b, c);
}

Index addVertex(TriangleMesh& mesh, double x, double y, double z) {
  mesh.vertices.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  return static_cast<Index>(mesh.vertices.size() - 1);
}

}  // namespace

TriangleMesh makeBox(double size_x, double size_y, double size_z) {
  TriangleMesh mesh;
  const double hx = size_x / 2, hy = size_y / 2, hz = size_z / 2;
  for (int i = 0; i < 8; ++i)
    addVertex(mesh, (i & 1) ? hx : -hx, (i & 2) ? hy : -hy, (i & 4) ? hz : -hz);
  // Faces as quads of corner indices, counter-clockwise seen from outside.
  const Index faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                             {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    addTriangle(mesh, f[0], f[1], f[2]);
    addTriangle(mesh, f[0], f[2], f[3]);
  }
  return mesh;
}

TriangleMesh makeCylinder(double radius, double length, int segments) {
  TriangleMesh mesh;
  const double h = length / 2;
  const Index bottom_centre = addVertex(mesh, 0, 0, -h);
  const Index top_centre = addVertex(mesh, 0, 0, h);
  for (int i = 0; i < segments; ++i) {
    const double angle = 2.0 * std::numbers::pi * i / segments;
    addVertex(mesh, radius * std::cos(angle), radius * std::sin(angle), -h);
    addVertex(mesh, radius * std::cos(angle), radius * std::sin(angle), h);
  }
  for (int i = 0; i < segments; ++i) {
    const Index b0 = 2 + 2 * i, t0 = b0 + 1;
    const Index b1 = 2 + 2 * ((i + 1) % segments), t1 = b1 + 1;
    addTriangle(mesh, b0, b1, t1);
    addTriangle(mesh, b0, t1, t0);
    addTriangle(mesh, bottom_centre, b1, b0);
    addTriangle(mesh, top_centre, t0, t1);
  }
  return mesh;
}

TriangleMesh makeSphere(double radius, int rings, int segments) {
  TriangleMesh mesh;
  const Index south = addVertex(mesh, 0, 0, -radius);
  for (int r = 1; r < rings; ++r) {
    const double polar = std::numbers::pi * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double azimuth = 2.0 * std::numbers::pi * s / segments;
      addVertex(mesh, radius * std::sin(polar) * std::cos(azimuth),
                radius * std::sin(polar) * std::sin(azimuth), -radius * std::cos(polar));
    }
  }
  const Index north = addVertex(mesh, 0, 0, radius);
  auto ring_vertex = [&](int r, int s) {
    return static_cast<Index>(1 + (r - 1) * segments + (s % segments));
  };
  for (int s = 0; s < segments; ++s)
    addTriangle(mesh, south, ring_vertex(1, s + 1), ring_vertex(1, s));
  for (int r = 1; r < rings - 1; ++r)
    for (int s = 0; s < segments; ++s) {
      addTriangle(mesh, ring_vertex(r, s), ring_vertex(r, s + 1), ring_vertex(r + 1, s + 1));
      addTriangle(mesh, ring_vertex(r, s), ring_vertex(r + 1, s + 1), ring_vertex(r + 1, s));
    }
  for (int s = 0; s < segments; ++s)
    addTriangle(mesh, north, ring_vertex(rings - 1, s), ring_vertex(rings - 1, s + 1));
  return mesh;
}

}  // namespace hg
