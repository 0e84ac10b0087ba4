#include "widgets/viewport/shading.hpp"

#include <cmath>
#include <cstring>
#include <unordered_map>

namespace hg {
namespace {

struct PositionKey {
  float x, y, z;
  bool operator==(const PositionKey& o) const { return x == o.x && y == o.y && z == o.z; }
};

struct PositionHash {
  std::size_t operator()(const PositionKey& k) const {
    std::uint32_t bits[3];
    std::memcpy(bits, &k, sizeof bits);
    return (static_cast<std::size_t>(bits[0]) * 73856093u) ^
           (static_cast<std::size_t>(bits[1]) * 19349663u) ^
           (static_cast<std::size_t>(bits[2]) * 83492791u);
  }
};

}  // namespace

std::vector<float> shadedVertices(const TriangleMesh& mesh, double crease_deg) {
  const std::size_t faces = mesh.triangles.size();
  // Weld equal positions (STL repeats every corner), then list the faces around each.
  std::unordered_map<PositionKey, std::uint32_t, PositionHash> weld;
  std::vector<std::uint32_t> welded(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const auto& v = mesh.vertices[i];
    welded[i] =
        weld.emplace(PositionKey{v.x(), v.y(), v.z()}, static_cast<std::uint32_t>(weld.size()))
            .first->second;
  }
  std::vector<std::uint32_t> start(weld.size() + 1, 0), incident(faces * 3);
  for (const auto& tri : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++start[welded[tri[k]] + 1];
  for (std::size_t i = 1; i < start.size(); ++i) start[i] += start[i - 1];
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  std::vector<Eigen::Vector3f> area_normal(faces), unit_normal(faces);
  for (std::size_t f = 0; f < faces; ++f) {
    const auto& tri = mesh.triangles[f];
    const Eigen::Vector3f& a = mesh.vertices[tri[0]];
    area_normal[f] = (mesh.vertices[tri[1]] - a).cross(mesh.vertices[tri[2]] - a);
    const float n = area_normal[f].norm();
    unit_normal[f] = n > 0 ? Eigen::Vector3f(area_normal[f] / n) : Eigen::Vector3f::UnitZ();
    for (int k = 0; k < 3; ++k) incident[fill[welded[tri[k]]]++] = static_cast<std::uint32_t>(f);
  }
  const float cos_crease = static_cast<float>(std::cos(crease_deg * 3.14159265358979 / 180.0));
  std::vector<float> out;
  out.reserve(faces * 18);
  for (std::size_t f = 0; f < faces; ++f) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t w = welded[mesh.triangles[f][k]];
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      for (std::uint32_t i = start[w]; i < start[w + 1]; ++i) {
        const std::uint32_t g = incident[i];
        if (unit_normal[g].dot(unit_normal[f]) >= cos_crease) n += area_normal[g];
      }
      n = n.norm() > 0 ? Eigen::Vector3f(n.normalized()) : unit_normal[f];
      const Eigen::Vector3f& p = mesh.vertices[mesh.triangles[f][k]];
      out.insert(out.end(), {p.x(), p.y(), p.z(), n.x(), n.y(), n.z()});
    }
  }
  return out;
}

std::vector<Eigen::Vector3f> vertexNormals(
    const std::vector<Eigen::Vector3f>& vertices,
    const std::vector<Eigen::Matrix<std::uint32_t, 3, 1>>& triangles) {
  std::vector<Eigen::Vector3f> normals(vertices.size(), Eigen::Vector3f::Zero());
  for (const auto& tri : triangles) {
    const Eigen::Vector3f n =
        (vertices[tri[1]] - vertices[tri[0]]).cross(vertices[tri[2]] - vertices[tri[0]]);
    for (int k = 0; k < 3; ++k) normals[tri[k]] += n;
  }
  for (auto& n : normals)
    n = n.norm() > 0 ? Eigen::Vector3f(n.normalized()) : Eigen::Vector3f::UnitZ();
  return normals;
}

}  // namespace hg
