#pragma once
/// A disk cache of parsed meshes, so that a model's COLLADA (or other assimp) meshes are parsed
/// once and not on every start. Entries are keyed by the mesh file's canonical path, size,
/// modification time and content hash and by the load settings; a changed file is parsed again. The
/// cache is best effort: an unreadable, corrupt or foreign entry is ignored and replaced.
///
/// Location: $HG_MESH_CACHE_DIR, else $XDG_CACHE_HOME/handguide/meshes, else
/// ~/.cache/handguide/meshes. HG_MESH_CACHE=off turns it off.

#include <filesystem>
#include <optional>
#include <string>

#include "core/model/triangle_mesh.hpp"

namespace hg {

struct MeshLoadSettings;

/// The cache folder in use; empty when the cache is off or no folder can be named.
std::filesystem::path meshCacheDirectory();

/// The cache key of `file` loaded with `settings`: canonical path, size, mtime, a hash of the
/// content and the settings.
/// Empty when the file cannot be inspected.
std::string meshCacheKey(const std::filesystem::path& file, const MeshLoadSettings& settings);

/// The cache file that holds `key` (inside meshCacheDirectory()).
std::filesystem::path meshCacheFile(const std::string& key);

/// The cached mesh for `key`, or nullopt when there is none or it does not check out.
std::optional<TriangleMesh> readCachedMesh(const std::string& key);

/// Stores `mesh` under `key`; failures are ignored (the cache is an optimisation).
void writeCachedMesh(const std::string& key, const TriangleMesh& mesh);

}  // namespace hg
