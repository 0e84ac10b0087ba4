#include "core/common/install_paths.hpp"

namespace hg {

std::filesystem::path installedDataDir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec || exe.empty()) return {};
  const std::filesystem::path dir = exe.parent_path().parent_path() / "share" / "handguide";
  return std::filesystem::is_directory(dir, ec) ? dir : std::filesystem::path();
}

std::filesystem::path installedDataPath(const std::filesystem::path& relative) {
  const std::filesystem::path dir = installedDataDir();
  return dir.empty() ? dir : dir / relative;
}

}  // namespace hg
