// Fuzz target: mesh loading through assimp (the URDF's visual and collision meshes). The first
// byte picks the format (STL, OBJ, PLY, COLLADA), the rest is the file. A mesh that loads has
// every triangle index in range.
#include <cstddef>
#include <cstdint>

#include "core/common/error.hpp"
#include "core/model/mesh_io.hpp"
#include "tests/fuzz/fuzz_input_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static hg::fuzz::InputFile files[] = {
      {"mesh", ".stl"}, {"mesh", ".obj"}, {"mesh", ".ply"}, {"mesh", ".dae"}};
  hg::fuzz::InputFile& input = files[data[0] % 4];
  try {
    hg::MeshLoadSettings settings;
    settings.use_cache = false;  // the parser is under test, and the cache would fill the disk
    const hg::TriangleMesh mesh = hg::loadMesh(input.write(data + 1, size - 1), settings);
    for (const auto& triangle : mesh.triangles)
      for (int k = 0; k < 3; ++k)
        if (triangle[k] >= mesh.vertices.size()) __builtin_trap();
  } catch (const hg::LoadError&) {
  }
  return 0;
}
