// Fuzz target: the xacro expander — its XML handling (macros, blocks, includes, if/unless) and
// its ${...} Python-expression evaluator. The input is the .xacro file; an expansion that
// succeeds is then loaded as URDF as loadRobotModel() does (without meshes).
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/common/error.hpp"
#include "core/model/model_loader.hpp"
#include "core/model/xacro.hpp"
#include "tests/fuzz/fuzz_input_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static hg::fuzz::InputFile input("robot", ".xacro");
  const std::filesystem::path& file = input.write(data, size);
  hg::PackagePathSettings packages;
  packages.use_ros_package_path = false;
  const hg::PackageResolver resolver(packages, file);
  try {
    const std::string urdf = hg::expandXacro(file, resolver);
    hg::ModelLoadSettings settings;
    settings.load_meshes = false;
    settings.packages = packages;
    (void)hg::parseRobotModel(urdf, file, settings);
  } catch (const hg::LoadError&) {
  }
  return 0;
}
