#include "tests/support/test_paths.hpp"

#include <unistd.h>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace hg::test {

std::filesystem::path resourceDir() { return HG_RESOURCE_DIR; }
std::filesystem::path dataDir() { return HG_TEST_DATA_DIR; }
std::filesystem::path kr5Urdf() { return resourceDir() / "robots/kr5_arc/urdf/kr5_arc.urdf"; }

std::string readText(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::filesystem::path writeTemp(const std::string& name, const std::string& text) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("handguide-tests-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / std::filesystem::path(name).parent_path());
  const auto file = dir / name;
  std::ofstream(file, std::ios::binary) << text;
  return file;
}

}  // namespace hg::test
