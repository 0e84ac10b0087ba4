// Scan files: every format round-trips, the bundled fixtures load, damaged files fail with one
// message that names the file.
#include <gtest/gtest.h>

#include <cstring>

#include "core/common/error.hpp"
#include "core/model/primitives.hpp"
#include "core/registration/scan_io.hpp"
#include "tests/support/test_paths.hpp"

namespace hg {
namespace {

PointCloud sampleCloud(bool normals) {
  PointCloud cloud;
  for (int i = 0; i < 57; ++i) {
    cloud.points.emplace_back(0.01f * i, -0.02f * i, 1.0f + 0.5f * std::sin(0.3f * i));
    if (normals) cloud.normals.push_back(Eigen::Vector3f(1, i, 2).normalized());
  }
  return cloud;
}

double area(const TriangleMesh& mesh) { return mesh.area(); }

/// Expects `run` to throw a LoadError whose message starts with the file and contains `text`.
template <typename Run>
void expectLoadError(const std::filesystem::path& file, const std::string& text, Run run) {
  try {
    run();
    ADD_FAILURE() << file << " loaded";
  } catch (const LoadError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(file.string() + ":", 0), 0u) << what;
    EXPECT_NE(what.find(text), std::string::npos) << what;
  }
}

TEST(ScanIo, CloudsRoundTripInEveryFormat) {
  for (const char* name :
       {"cloud_bin.ply", "cloud_ascii.ply", "cloud_bin.pcd", "cloud_ascii.pcd"}) {
    for (bool normals : {false, true}) {
      const PointCloud cloud = sampleCloud(normals);
      const auto file = test::writeTemp(std::string(normals ? "n_" : "") + name, "");
      saveCloud(file, cloud, {std::string(name).find("ascii") == std::string::npos});
      const Scan scan = loadScan(file);
      ASSERT_FALSE(scan.isMesh()) << name;
      ASSERT_EQ(scan.cloud.size(), cloud.size()) << name;
      EXPECT_EQ(scan.cloud.hasNormals(), normals) << name;
      for (std::size_t i = 0; i < cloud.size(); ++i) {
        EXPECT_TRUE(scan.cloud.points[i].isApprox(cloud.points[i], 1e-6f)) << name << " " << i;
        if (normals) {
          EXPECT_TRUE(scan.cloud.normals[i].isApprox(cloud.normals[i], 1e-6f));
        }
      }
    }
  }
}

TEST(ScanIo, MeshesRoundTripInEveryFormat) {
  TriangleMesh mesh = makeBox(1.0, 2.0, 0.5);
  mesh.append(makeCylinder(0.2, 1.0, 16));
  for (const char* name : {"m_bin.ply", "m_ascii.ply", "m.obj", "m_bin.stl", "m_ascii.stl"}) {
    const auto file = test::writeTemp(name, "");
    saveMesh(file, mesh, {std::string(name).find("ascii") == std::string::npos});
    const Scan scan = loadScan(file);
    ASSERT_TRUE(scan.isMesh()) << name;
    EXPECT_EQ(scan.mesh.triangles.size(), mesh.triangles.size()) << name;
    EXPECT_NEAR(area(scan.mesh), area(mesh), 1e-4) << name;
  }
}

TEST(ScanIo, TheMeshFixturesLoad) {
  for (const char* name : {"cube_ascii.stl", "cube_binary.stl", "cube_binary_solid_header.stl",
                           "cube.obj", "cube.ply"}) {
    const Scan scan = loadScan(test::dataDir() / "meshes" / name);
    EXPECT_EQ(scan.mesh.triangles.size(), 12u) << name;
    EXPECT_NEAR(area(scan.mesh), 6.0, 1e-5) << name;
  }
}

TEST(ScanIo, PcdBinaryCompressedAndInvalidPoints) {
  // Three points, structure of arrays, LZF literal runs; the middle point is NaN ("no
  // measurement" in a cloud that is not dense) and is dropped.
  const float nan = std::nanf("");
  const float soa[9] = {1, nan, 3, 4, 5, 6, 7, 8, 9};
  std::string raw(reinterpret_cast<const char*>(soa), sizeof soa);
  std::string packed;
  for (std::size_t at = 0; at < raw.size(); at += 32) {
    const std::size_t n = std::min<std::size_t>(32, raw.size() - at);
    packed += static_cast<char>(n - 1);
    packed += raw.substr(at, n);
  }
  std::string text =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\n"
      "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA binary_compressed\n";
  const auto sizes = std::array<std::uint32_t, 2>{static_cast<std::uint32_t>(packed.size()),
                                                  static_cast<std::uint32_t>(raw.size())};
  text.append(reinterpret_cast<const char*>(sizes.data()), 8);
  text += packed;
  const Scan scan = loadScan(test::writeTemp("compressed.pcd", text));
  ASSERT_EQ(scan.cloud.size(), 2u);
  EXPECT_TRUE(scan.cloud.points[0].isApprox(Eigen::Vector3f(1, 4, 7)));
  EXPECT_TRUE(scan.cloud.points[1].isApprox(Eigen::Vector3f(3, 6, 9)));
}

TEST(ScanIo, DamagedFilesNameTheFileAndTheProblem) {
  const auto missing = test::writeTemp("gone/none.ply", "").parent_path() / "nothing.ply";
  expectLoadError(missing, "file not found", [&] { loadScan(missing); });
  const auto empty = test::writeTemp("empty.ply", "");
  expectLoadError(empty, "empty", [&] { loadScan(empty); });
  const auto unknown = test::writeTemp("scan.xyz", "1 2 3\n");
  expectLoadError(unknown, "unsupported", [&] { loadScan(unknown); });

  // A binary PLY that announces 100 vertices and holds 10.
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float x\nproperty float "
      "y\nproperty float z\nend_header\n";
  ply += std::string(10 * 12, '\0');
  const auto truncated_ply = test::writeTemp("truncated.ply", ply);
  expectLoadError(truncated_ply, "truncated", [&] { loadScan(truncated_ply); });
  const auto no_header =
      test::writeTemp("noheader.ply", "ply\nformat ascii 1.0\nelement vertex 1\n");
  expectLoadError(no_header, "end_header", [&] { loadScan(no_header); });
  const auto bad_number = test::writeTemp(
      "badnumber.ply",
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty "
      "float z\nend_header\n1 2 3\n4 five 6\n");
  expectLoadError(bad_number, "not a number", [&] { loadScan(bad_number); });
  const auto bad_face = test::writeTemp(
      "badface.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty "
      "float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 "
      "0\n0 1 0\n3 0 1 7\n");
  expectLoadError(bad_face, "refers to vertex 7", [&] { loadScan(bad_face); });

  // STL: binary cut short, ASCII without its end.
  std::string stl(80, ' ');
  const std::uint32_t count = 1000;
  stl.append(reinterpret_cast<const char*>(&count), 4);
  stl += std::string(50 * 10, '\0');
  const auto truncated_stl = test::writeTemp("truncated.stl", stl);
  expectLoadError(truncated_stl, "truncated", [&] { loadScan(truncated_stl); });
  const auto open_stl = test::writeTemp(
      "open.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n");
  expectLoadError(open_stl, "endsolid", [&] { loadScan(open_stl); });
  expectLoadError(test::dataDir() / "meshes/garbage.stl", "truncated",
                  [&] { loadScan(test::dataDir() / "meshes/garbage.stl"); });

  const auto bad_obj = test::writeTemp("bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 9\n");
  expectLoadError(bad_obj, "does not exist", [&] { loadScan(bad_obj); });
  const auto no_xyz = test::writeTemp("noxyz.pcd",
                                      "FIELDS a b\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\n"
                                      "POINTS 1\nDATA ascii\n1 2\n");
  expectLoadError(no_xyz, "no x, y and z", [&] { loadScan(no_xyz); });
  const auto short_pcd = test::writeTemp(
      "short.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nPOINTS 5\nDATA binary\n" +
                       std::string(12, '\0'));
  expectLoadError(short_pcd, "truncated", [&] { loadScan(short_pcd); });
}

/// The message of the LoadError that loading `file` throws.
std::string loadErrorOf(const std::filesystem::path& file) {
  try {
    loadScan(file);
  } catch (const LoadError& e) {
    return e.what();
  }
  return "<loaded>";
}

TEST(ScanIoLimits, HeaderCountsAboveTheLimitAreRefusedNamingIt) {
  // A 128-byte PLY that claims 2^32 vertices.
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4294967296\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  ply += std::string(128 - ply.size(), '\0');
  ASSERT_EQ(ply.size(), 128u);
  const auto huge_ply = test::writeTemp("limits/huge.ply", ply);
  EXPECT_EQ(loadErrorOf(huge_ply), huge_ply.string() +
                                       ": header: element 'vertex' count 4294967296 is over the "
                                       "limit of 100000000 (hg::kMaxScanElements)");

  const auto huge_pcd =
      test::writeTemp("limits/huge.pcd",
                      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 4294967295\n"
                      "HEIGHT 1\nDATA binary\n" +
                          std::string(12, '\0'));
  EXPECT_EQ(loadErrorOf(huge_pcd), huge_pcd.string() +
                                       ": header: WIDTH 4294967295 is over the limit of "
                                       "100000000 (hg::kMaxScanElements)");
  // WIDTH × HEIGHT, each within the limit, whose product is not.
  const auto product_pcd =
      test::writeTemp("limits/product.pcd",
                      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 100000\n"
                      "HEIGHT 100000\nDATA ascii\n1 2 3\n");
  EXPECT_EQ(loadErrorOf(product_pcd), product_pcd.string() +
                                          ": header: WIDTH × HEIGHT 10000000000 is over the "
                                          "limit of 100000000 (hg::kMaxScanElements)");
}

TEST(ScanIoLimits, CountsTheFileCannotHoldAreRefusedBeforeAllocating) {
  // Below the limit, but 12 bytes cannot hold 50 million float rows (or ASCII rows of 3 values).
  const auto binary_ply =
      test::writeTemp("limits/claims.ply",
                      "ply\nformat binary_little_endian 1.0\nelement vertex 50000000\n"
                      "property float x\nproperty float y\nproperty float z\nend_header\n" +
                          std::string(12, '\0'));
  EXPECT_EQ(loadErrorOf(binary_ply),
            binary_ply.string() +
                ": element 'vertex': truncated: 50000000 rows need at least 600000000 bytes, "
                "12 remain");
  const auto ascii_faces = test::writeTemp(
      "limits/faces.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 99999999\nproperty list uchar int vertex_indices\n"
      "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(loadErrorOf(ascii_faces),
            ascii_faces.string() +
                ": element 'face': truncated: 99999999 rows need at least 199999998 bytes, 8 "
                "remain");
  const auto ascii_pcd = test::writeTemp(
      "limits/claims.pcd",
      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nPOINTS 1000000\nDATA ascii\n1 2 3\n");
  EXPECT_EQ(
      loadErrorOf(ascii_pcd),
      ascii_pcd.string() + ": DATA: truncated: 1000000 rows need at least 6000000 bytes, 6 remain");
  // A compressed block may not claim more than LZF can expand its bytes to.
  std::string lzf =
      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nPOINTS 1000000\nDATA "
      "binary_compressed\n";
  const std::uint32_t sizes[2] = {4, 12000000};
  lzf.append(reinterpret_cast<const char*>(sizes), 8);
  lzf += std::string("\x1f\0\0\0", 4);
  const auto lzf_pcd = test::writeTemp("limits/lzf.pcd", lzf);
  EXPECT_EQ(loadErrorOf(lzf_pcd), lzf_pcd.string() +
                                      ": DATA: the compressed block claims 12000000 bytes from 4, "
                                      "more than LZF can expand to (132:1)");
}

}  // namespace
}  // namespace hg
