// Fuzz target: our scan readers (PLY, OBJ, STL, PCD with its LZF decompressor). The first byte
// picks the format, the rest is the file. A scan that loads has every triangle index in range and
// as many normals as points (or none); header counts never allocate beyond the file's size.
#include <cstddef>
#include <cstdint>

#include "core/common/error.hpp"
#include "core/registration/scan_io.hpp"
#include "tests/fuzz/fuzz_input_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static hg::fuzz::InputFile files[] = {
      {"scan", ".ply"}, {"scan", ".obj"}, {"scan", ".stl"}, {"scan", ".pcd"}};
  hg::fuzz::InputFile& input = files[data[0] % 4];
  try {
    const hg::Scan scan = hg::loadScan(input.write(data + 1, size - 1));
    for (const auto& triangle : scan.mesh.triangles)
      for (int k = 0; k < 3; ++k)
        if (triangle[k] >= scan.mesh.vertices.size()) __builtin_trap();
    if (!scan.cloud.normals.empty() && scan.cloud.normals.size() != scan.cloud.points.size())
      __builtin_trap();
  } catch (const hg::LoadError&) {
  }
  return 0;
}
