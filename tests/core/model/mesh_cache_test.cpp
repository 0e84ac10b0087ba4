// The mesh cache: a parsed mesh comes back from the cache until its file changes, and a corrupt
// or foreign cache entry is never used.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>

#include "core/model/mesh_cache.hpp"
#include "core/model/mesh_io.hpp"
#include "tests/support/test_paths.hpp"

namespace hg {
namespace {

namespace fs = std::filesystem;

/// A private cache folder and a private copy of the COLLADA test cube for each test.
class MeshCache : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("hg_mesh_cache_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "cache");
    ::setenv("HG_MESH_CACHE_DIR", (dir_ / "cache").c_str(), 1);
    ::unsetenv("HG_MESH_CACHE");
    mesh_ = dir_ / "cube.dae";
    fs::copy_file(test::dataDir() / "meshes/cube_mm_yup.dae", mesh_);
  }
  void TearDown() override {
    ::unsetenv("HG_MESH_CACHE_DIR");
    fs::remove_all(dir_);
  }
  fs::path dir_, mesh_;
};

TriangleMesh oneTriangle() {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {7, 0, 0}, {0, 7, 0}};
  mesh.triangles = {{0, 1, 2}};
  return mesh;
}

TEST_F(MeshCache, TheSecondLoadComesFromTheCache) {
  const TriangleMesh parsed = loadMesh(mesh_);
  const std::string key = meshCacheKey(mesh_, {});
  ASSERT_FALSE(key.empty());
  ASSERT_TRUE(fs::exists(meshCacheFile(key)));
  const std::optional<TriangleMesh> cached = readCachedMesh(key);
  ASSERT_TRUE(cached);
  EXPECT_EQ(cached->vertices, parsed.vertices);
  EXPECT_EQ(cached->triangles, parsed.triangles);
  // Proof that loadMesh reads the entry: plant another mesh under the same key.
  writeCachedMesh(key, oneTriangle());
  EXPECT_EQ(loadMesh(mesh_).triangles.size(), 1u);
}

TEST_F(MeshCache, AChangedFileIsParsedAgain) {
  loadMesh(mesh_);
  const std::string before = meshCacheKey(mesh_, {});
  writeCachedMesh(before, oneTriangle());
  {  // same size, other content (a unit: metres instead of millimetres)
    std::ifstream in(mesh_);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto at = text.find("meter=\"0.001\"");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 13, "meter=\"0.002\"");
    std::ofstream(mesh_, std::ios::trunc) << text;
  }
  EXPECT_NE(meshCacheKey(mesh_, {}), before);
  const TriangleMesh reparsed = loadMesh(mesh_);
  EXPECT_EQ(reparsed.triangles.size(), 12u);
  EXPECT_EQ(meshCacheKey(mesh_, {Eigen::Vector3d(2, 2, 2)}) == meshCacheKey(mesh_, {}), false)
      << "the scale is part of the key";
}

TEST_F(MeshCache, CorruptOrForeignEntriesAreIgnored) {
  const TriangleMesh parsed = loadMesh(mesh_);
  const std::string key = meshCacheKey(mesh_, {});
  const fs::path entry = meshCacheFile(key);
  const auto size = fs::file_size(entry);
  for (const std::uintmax_t cut : {std::uintmax_t{0}, std::uintmax_t{5}, size / 2, size - 1}) {
    fs::resize_file(entry, cut);
    EXPECT_FALSE(readCachedMesh(key)) << "truncated to " << cut;
    EXPECT_EQ(loadMesh(mesh_).vertices, parsed.vertices) << "truncated to " << cut;
  }
  writeCachedMesh(key + "other", parsed);           // a different key …
  fs::rename(meshCacheFile(key + "other"), entry);  // … under this key's file name
  EXPECT_FALSE(readCachedMesh(key));
  {  // a triangle pointing past the vertices
    TriangleMesh bad = oneTriangle();
    bad.triangles[0] = {0, 1, 3};
    writeCachedMesh(key, bad);
    EXPECT_FALSE(readCachedMesh(key));
  }
}

TEST_F(MeshCache, OffMeansOff) {
  ::setenv("HG_MESH_CACHE", "off", 1);
  EXPECT_TRUE(meshCacheDirectory().empty());
  loadMesh(mesh_);
  EXPECT_TRUE(fs::is_empty(dir_ / "cache"));
  ::unsetenv("HG_MESH_CACHE");
}

}  // namespace
}  // namespace hg
