#include "synthetic/tsdf_fusion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace hg {
namespace {

/// A dense grid of weighted signed-distance sums over the samples' bounding box.
struct Grid {
  Eigen::Vector3f origin = Eigen::Vector3f::Zero();
  float voxel = 0.03f;
  int nx = 0, ny = 0, nz = 0;
  std::vector<float> sum, weight;
  std::size_t index(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * static_cast<std::size_t>(ny) +
            static_cast<std::size_t>(y)) *
               static_cast<std::size_t>(nx) +
           static_cast<std::size_t>(x);
  }
  Eigen::Vector3f position(int x, int y, int z) const {
    return origin + voxel * Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y),
                                            static_cast<float>(z));
  }
};

/// The band of voxels within the truncation of the surface points, each fused from every view.
Grid fuse(const std::vector<Eigen::Vector3f>& surface,
          const std::vector<const CubeDepthImage*>& views, const TsdfSettings& settings) {
  Grid grid;
  grid.voxel = static_cast<float>(settings.voxel_m);
  const float truncation = static_cast<float>(settings.truncation_voxels) * grid.voxel;
  const int reach = static_cast<int>(std::ceil(settings.truncation_voxels));
  Eigen::Vector3f lo = surface.front(), hi = lo;
  for (const auto& p : surface) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  grid.origin = lo - Eigen::Vector3f::Constant(static_cast<float>(reach + 1) * grid.voxel);
  const Eigen::Vector3f extent = hi - grid.origin;
  grid.nx = static_cast<int>(std::ceil(extent.x() / grid.voxel)) + reach + 2;
  grid.ny = static_cast<int>(std::ceil(extent.y() / grid.voxel)) + reach + 2;
  grid.nz = static_cast<int>(std::ceil(extent.z() / grid.voxel)) + reach + 2;
  const std::size_t cells = static_cast<std::size_t>(grid.nx) * grid.ny * grid.nz;
  grid.sum.assign(cells, 0.0f);
  grid.weight.assign(cells, 0.0f);
  std::vector<char> band(cells, 0);
  for (const auto& p : surface) {
    const Eigen::Vector3f g = (p - grid.origin) / grid.voxel;
    const int cx = static_cast<int>(std::lround(g.x())), cy = static_cast<int>(std::lround(g.y())),
              cz = static_cast<int>(std::lround(g.z()));
    for (int z = std::max(0, cz - reach); z <= std::min(grid.nz - 1, cz + reach); ++z)
      for (int y = std::max(0, cy - reach); y <= std::min(grid.ny - 1, cy + reach); ++y)
        for (int x = std::max(0, cx - reach); x <= std::min(grid.nx - 1, cx + reach); ++x)
          band[grid.index(x, y, z)] = 1;
  }
  const float range2 = static_cast<float>(settings.max_range_m * settings.max_range_m);
  for (int z = 0; z < grid.nz; ++z)
    for (int y = 0; y < grid.ny; ++y)
      for (int x = 0; x < grid.nx; ++x) {
        const std::size_t k = grid.index(x, y, z);
        if (!band[k]) continue;
        const Eigen::Vector3f p = grid.position(x, y, z);
        for (const CubeDepthImage* view : views) {
          if ((p - view->eye()).squaredNorm() > range2) continue;
          const float d = view->distanceToSurface(p);
          if (!(d >= -truncation)) continue;  // hidden behind the surface, or NaN
          grid.sum[k] += std::min(d, truncation);
          grid.weight[k] += 1.0f;
        }
      }
  return grid;
}

}  // namespace

TriangleMesh fuseViews(const std::vector<Eigen::Vector3f>& surface,
                       const std::vector<const CubeDepthImage*>& views,
                       const TsdfSettings& settings) {
  TriangleMesh mesh;
  if (surface.empty() || views.empty() || !(settings.voxel_m > 0.0)) return mesh;
  const Grid grid = fuse(surface, views, settings);
  auto value = [&](std::size_t k, float& v) {
    if (grid.weight[k] <= 0.0f) return false;
    v = grid.sum[k] / grid.weight[k];
    return true;
  };
  // Kuhn's six tetrahedra of a cube (corner bit 0: +x, bit 1: +y, bit 2: +z), all on the
  // diagonal 0–7: conforming across neighbouring cubes.
  static constexpr int tets[6][4] = {{0, 1, 3, 7}, {0, 2, 3, 7}, {0, 2, 6, 7},
                                     {0, 4, 6, 7}, {0, 4, 5, 7}, {0, 1, 5, 7}};
  std::unordered_map<std::uint64_t, std::uint32_t> edge_vertex;
  const auto cells = static_cast<std::uint64_t>(grid.sum.size());
  std::size_t corner[8];
  float v[8];
  Eigen::Vector3f at[8];
  for (int z = 0; z + 1 < grid.nz; ++z)
    for (int y = 0; y + 1 < grid.ny; ++y)
      for (int x = 0; x + 1 < grid.nx; ++x) {
        bool seen = true, negative = false, positive = false;
        for (int c = 0; c < 8 && seen; ++c) {
          const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
          corner[c] = grid.index(x + dx, y + dy, z + dz);
          seen = value(corner[c], v[c]);
          negative = negative || v[c] < 0.0f;
          positive = positive || v[c] >= 0.0f;
          at[c] = grid.position(x + dx, y + dy, z + dz);
        }
        if (!seen || !negative || !positive) continue;
        auto crossing = [&](int a, int b) {
          const std::uint64_t lo = std::min(corner[a], corner[b]),
                              hi = std::max(corner[a], corner[b]);
          const auto [it, fresh] = edge_vertex.emplace(
              lo * cells + hi, static_cast<std::uint32_t>(mesh.vertices.size()));
          if (fresh) {
            const float t = v[a] / (v[a] - v[b]);
            mesh.vertices.push_back(at[a] + t * (at[b] - at[a]));
          }
          return it->second;
        };
        for (const auto& tet : tets) {
          int in[4], out[4], n_in = 0, n_out = 0;
          for (int c : tet) (v[c] < 0.0f ? in[n_in++] : out[n_out++]) = c;
          if (n_in == 0 || n_out == 0) continue;
          // Outward: from the negative corners towards the positive ones.
          Eigen::Vector3f towards_out = Eigen::Vector3f::Zero();
          for (int k = 0; k < n_out; ++k) towards_out += at[out[k]] / static_cast<float>(n_out);
          for (int k = 0; k < n_in; ++k) towards_out -= at[in[k]] / static_cast<float>(n_in);
          auto emit = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
            if (a == b || b == c || a == c) return;
            const Eigen::Vector3f normal =
                (mesh.vertices[b] - mesh.vertices[a]).cross(mesh.vertices[c] - mesh.vertices[a]);
            if (normal.dot(towards_out) < 0.0f) std::swap(b, c);
            mesh.triangles.emplace_back(a, b, c);
          };
          if (n_in == 1 || n_out == 1) {
            const int lone = n_in == 1 ? in[0] : out[0];
            const int* rest = n_in == 1 ? out : in;
            emit(crossing(lone, rest[0]), crossing(lone, rest[1]), crossing(lone, rest[2]));
          } else {
            const std::uint32_t ac = crossing(in[0], out[0]), ad = crossing(in[0], out[1]),
                                bd = crossing(in[1], out[1]), bc = crossing(in[1], out[0]);
            emit(ac, ad, bd);
            emit(ac, bd, bc);
          }
        }
      }
  return mesh;
}

}  // namespace hg
