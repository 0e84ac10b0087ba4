// Mesh loading through assimp: every format, COLLADA unit and up-axis, bad files.
#include <gtest/gtest.h>

#include "core/common/error.hpp"
#include "core/model/mesh_io.hpp"
#include "core/model/primitives.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/test_paths.hpp"

namespace hg {
namespace {

Eigen::Vector3f extent(const TriangleMesh& mesh) {
  Eigen::Vector3f lo = mesh.vertices.front(), hi = lo;
  for (const auto& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return hi - lo;
}

TEST(MeshIo, EveryFormatLoadsTheUnitCube) {
  for (const char* name : {"cube_ascii.stl", "cube_binary.stl", "cube.obj", "cube.ply"}) {
    const TriangleMesh mesh = loadMesh(test::dataDir() / "meshes" / name);
    EXPECT_EQ(mesh.triangles.size(), 12u) << name;
    EXPECT_TRUE(extent(mesh).isApprox(Eigen::Vector3f(1, 1, 1), 1e-5f)) << name;
    EXPECT_NEAR(mesh.area(), 6.0, 1e-5) << name;
  }
}

TEST(MeshIo, ColladaHonoursTheUnitAndIgnoresTheUpAxis) {
  const TriangleMesh mesh = loadMesh(test::dataDir() / "meshes/cube_mm_yup.dae");
  EXPECT_TRUE(extent(mesh).isApprox(Eigen::Vector3f(0.1f, 0.2f, 0.3f), 1e-5f))
      << extent(mesh).transpose();
}

TEST(MeshIo, ScaleIsAppliedPerAxis) {
  const TriangleMesh mesh =
      loadMesh(test::dataDir() / "meshes/cube_binary.stl", {Eigen::Vector3d(0.5, 2.0, 1.0)});
  EXPECT_TRUE(extent(mesh).isApprox(Eigen::Vector3f(0.5f, 2.0f, 1.0f), 1e-5f));
}

TEST(MeshIo, BadFilesGetOneMessageNamingTheFile) {
  for (const char* name : {"empty.stl", "garbage.stl", "truncated.stl", "missing.stl"}) {
    const auto file = test::dataDir() / "meshes" / name;
    try {
      loadMesh(file);
      ADD_FAILURE() << name << " loaded";
    } catch (const LoadError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(file.string() + ": mesh: ", 0), 0u) << e.what();
    }
  }
}

/// The message of the LoadError that loading `file` throws.
std::string meshErrorOf(const std::filesystem::path& file) {
  try {
    loadMesh(file);
  } catch (const LoadError& e) {
    return e.what();
  }
  return "<loaded>";
}

TEST(MeshIoLimits, PlyHeadersAreCheckedBeforeAssimpAllocates) {
  // Found by tests/fuzz/mesh_fuzz: assimp reserves what a PLY header announces and loops on
  // some malformed property lines. These are refused first, with the limit or the line.
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  const auto huge = test::writeTemp(
      "mesh_limits/huge.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 4294967296\n" +
                                  xyz + "end_header\n" + std::string(12, '\0'));
  EXPECT_EQ(meshErrorOf(huge), huge.string() +
                                   ": mesh: element 'vertex' count 4294967296 is over the limit "
                                   "of 100000000 (hg::kMaxMeshElements)");
  const auto claims = test::writeTemp(
      "mesh_limits/claims.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz +
          "element face 99999999\nproperty list uchar int vertex_indices\nend_header\n"
          "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(meshErrorOf(claims), claims.string() +
                                     ": mesh: truncated: the header's element counts need at "
                                     "least 200000016 bytes, the file has 187");
  const auto hang = test::writeTemp("mesh_limits/hang.ply",
                                    "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz +
                                        "element face 1\nproperty list uchar\nend_header\n"
                                        "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(meshErrorOf(hang), hang.string() + ": mesh: bad PLY header line 'property list uchar'");
  // A face without vertices made assimp's triangulation abort the process.
  const auto empty_face = test::writeTemp("mesh_limits/empty_face.ply",
                                          "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz +
                                              "element face 2\nproperty list uchar int "
                                              "vertex_indices\nend_header\n"
                                              "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n0\n");
  EXPECT_EQ(meshErrorOf(empty_face),
            empty_face.string() + ": mesh: corrupt mesh 0: face 1 has no vertices");
  // Bytes other than numbers in a COLLADA <p> made assimp loop forever.
  std::string dae = test::readText(test::dataDir() / "meshes/cube_mm_yup.dae");
  dae.replace(dae.find("<p>0 3 2"), 8, "<p>0 3 \xff");
  const auto bad_dae = test::writeTemp("mesh_limits/bad.dae", dae);
  const std::string message = meshErrorOf(bad_dae);
  EXPECT_EQ(message.rfind(bad_dae.string() + ":", 0), 0u) << message;
  EXPECT_TRUE(message.ends_with(": mesh: <p> holds something other than whole numbers")) << message;
  // "2." in a <p> made assimp allocate without end; a PLY header without end_header made it
  // read on forever (both found by mesh_fuzz with -seed=1).
  std::string dotted = test::readText(test::dataDir() / "meshes/cube_mm_yup.dae");
  dotted.replace(dotted.find("3 6 2 0 4 7"), 11, "3 6 2. 0 4 7");
  const auto dotted_dae = test::writeTemp("mesh_limits/dotted.dae", dotted);
  EXPECT_TRUE(
      meshErrorOf(dotted_dae).ends_with(": mesh: <p> holds something other than whole numbers"))
      << meshErrorOf(dotted_dae);
  const auto headless = test::writeTemp("mesh_limits/headless.ply",
                                        "ply\nformat ascii 1.0\ncomment no end of the header\n");
  EXPECT_EQ(meshErrorOf(headless),
            headless.string() + ": mesh: truncated: the PLY header has no end_header line");
  EXPECT_EQ(loadMesh(test::dataDir() / "meshes/cube.ply").triangles.size(), 12u)
      << "a well-formed PLY still loads";
}

/// Every edge of a closed, consistently oriented mesh appears once in each direction.
bool isClosedAndOriented(const TriangleMesh& mesh) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (const auto& t : mesh.triangles)
    for (int i = 0; i < 3; ++i) ++edges[{t[i], t[(i + 1) % 3]}];
  for (const auto& [edge, count] : edges)
    if (count != 1 || edges.count({edge.second, edge.first}) == 0) return false;
  return true;
}

double signedVolume(const TriangleMesh& mesh) {
  double volume = 0;
  for (const auto& t : mesh.triangles)
    volume += mesh.vertices[t[0]].cast<double>().dot(
                  mesh.vertices[t[1]].cast<double>().cross(mesh.vertices[t[2]].cast<double>())) /
              6.0;
  return volume;
}

TEST(Primitives, AreClosedOutwardAndOfTheRightSize) {
  const TriangleMesh box = makeBox(1, 2, 3);
  EXPECT_TRUE(isClosedAndOriented(box));
  EXPECT_NEAR(signedVolume(box), 6.0, 1e-6);
  const TriangleMesh cylinder = makeCylinder(0.5, 2.0, 64);
  EXPECT_TRUE(isClosedAndOriented(cylinder));
  EXPECT_NEAR(signedVolume(cylinder), M_PI * 0.25 * 2.0, 0.01);
  const TriangleMesh sphere = makeSphere(1.0, 32, 64);
  EXPECT_TRUE(isClosedAndOriented(sphere));
  EXPECT_NEAR(signedVolume(sphere), 4.0 / 3.0 * M_PI, 0.03);
}

TEST(BundledKr5, EveryMeshIsClosedOutwardAndInMetres) {
  for (const Link& link : test::kr5().model.links) {
    for (const auto* list : {&link.visuals, &link.collisions})
      for (const LinkGeometry& g : *list) {
        EXPECT_TRUE(isClosedAndOriented(g.mesh)) << link.name << " " << g.source;
        EXPECT_GT(signedVolume(g.mesh), 0.0) << link.name << " " << g.source;
        EXPECT_LT(g.mesh.maxExtent(), 0.9) << link.name;
        EXPECT_GT(g.mesh.maxExtent(), 0.05) << link.name;
      }
  }
}

}  // namespace
}  // namespace hg
