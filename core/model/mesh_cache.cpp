#include "core/model/mesh_cache.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>

#include "core/common/atomic_file.hpp"
#include "core/model/mesh_io.hpp"

namespace hg {
namespace {

namespace fs = std::filesystem;

// File layout (little-endian host order; the cache is per machine):
//   "HGMESHC1" | u32 key length | key bytes | u64 vertex count | u64 triangle count |
//   vertices (3 × f32 each) | triangles (3 × u32 each)
constexpr char kMagic[8] = {'H', 'G', 'M', 'E', 'S', 'H', 'C', '1'};

std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t hash = 1469598103934665603ull;
  for (const unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  return hash;
}

template <typename T>
void put(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof value);
}

template <typename T>
bool take(const std::string& in, std::size_t& at, T& value) {
  if (in.size() - at < sizeof value) return false;
  std::memcpy(&value, in.data() + at, sizeof value);
  at += sizeof value;
  return true;
}

}  // namespace

fs::path meshCacheDirectory() {
  if (const char* off = std::getenv("HG_MESH_CACHE"); off && std::string(off) == "off") return {};
  if (const char* dir = std::getenv("HG_MESH_CACHE_DIR"); dir && *dir) return dir;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return fs::path(xdg) / "handguide" / "meshes";
  if (const char* home = std::getenv("HOME"); home && *home)
    return fs::path(home) / ".cache" / "handguide" / "meshes";
  return {};
}

std::string meshCacheKey(const fs::path& file, const MeshLoadSettings& settings) {
  std::error_code ec;
  const fs::path canonical = fs::canonical(file, ec);
  if (ec) return {};
  const auto mtime = fs::last_write_time(canonical, ec);
  if (ec) return {};
  // The content's hash as well: a file rewritten within the file system's timestamp
  // granularity, at the same size, must not hit a stale entry. Hashing is far cheaper than
  // parsing (about 1 ms per MB).
  std::ifstream in(canonical, std::ios::binary);
  if (!in) return {};
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  char tail[192];
  std::snprintf(tail, sizeof tail, "|%zu|%jd|%016llx|%.17g,%.17g,%.17g|%d", bytes.size(),
                static_cast<std::intmax_t>(mtime.time_since_epoch().count()),
                static_cast<unsigned long long>(fnv1a(bytes)), settings.scale.x(),
                settings.scale.y(), settings.scale.z(), settings.join_identical_vertices ? 1 : 0);
  return canonical.string() + tail;
}

fs::path meshCacheFile(const std::string& key) {
  char name[32];
  std::snprintf(name, sizeof name, "%016llx.hgmesh", static_cast<unsigned long long>(fnv1a(key)));
  return meshCacheDirectory() / name;
}

std::optional<TriangleMesh> readCachedMesh(const std::string& key) {
  if (key.empty() || meshCacheDirectory().empty()) return std::nullopt;
  std::ifstream in(meshCacheFile(key), std::ios::binary);
  if (!in) return std::nullopt;
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t at = 0;
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    return std::nullopt;
  at = sizeof kMagic;
  std::uint32_t key_length = 0;
  if (!take(bytes, at, key_length) || bytes.size() - at < key_length ||
      bytes.compare(at, key_length, key) != 0 || key_length != key.size())
    return std::nullopt;  // another file hashed to the same name, or a stale entry
  at += key_length;
  std::uint64_t vertices = 0, triangles = 0;
  if (!take(bytes, at, vertices) || !take(bytes, at, triangles)) return std::nullopt;
  // Counts are checked against the bytes present before anything is allocated.
  const std::uint64_t rest = bytes.size() - at;
  if (vertices > rest / 12 || triangles > rest / 12 || vertices * 12 + triangles * 12 != rest)
    return std::nullopt;
  TriangleMesh mesh;
  mesh.vertices.resize(vertices);
  mesh.triangles.resize(triangles);
  for (auto& v : mesh.vertices) {
    std::memcpy(v.data(), bytes.data() + at, 12);
    at += 12;
  }
  for (auto& t : mesh.triangles) {
    std::memcpy(t.data(), bytes.data() + at, 12);
    at += 12;
    if (t.maxCoeff() >= vertices) return std::nullopt;
  }
  return mesh;
}

void writeCachedMesh(const std::string& key, const TriangleMesh& mesh) {
  const fs::path dir = meshCacheDirectory();
  if (key.empty() || dir.empty() || key.size() > std::numeric_limits<std::uint32_t>::max()) return;
  std::string out;
  out.reserve(sizeof kMagic + 4 + key.size() + 16 + 12 * mesh.vertices.size() +
              12 * mesh.triangles.size());
  out.append(kMagic, sizeof kMagic);
  put(out, static_cast<std::uint32_t>(key.size()));
  out += key;
  put(out, static_cast<std::uint64_t>(mesh.vertices.size()));
  put(out, static_cast<std::uint64_t>(mesh.triangles.size()));
  for (const auto& v : mesh.vertices) out.append(reinterpret_cast<const char*>(v.data()), 12);
  for (const auto& t : mesh.triangles) out.append(reinterpret_cast<const char*>(t.data()), 12);
  std::error_code ec;
  fs::create_directories(dir, ec);
  try {
    writeFileAtomically(meshCacheFile(key), out);
  } catch (const std::exception&) {
    // A read-only or full cache folder only costs the next start its parse.
  }
}

}  // namespace hg
