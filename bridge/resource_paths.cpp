#include "bridge/resource_paths.hpp"

#include <cstdlib>

#include "core/common/install_paths.hpp"

namespace hg {
namespace fs = std::filesystem;

fs::path resourceDir() {
  if (const char* dir = std::getenv("HANDGUIDE_RESOURCE_DIR"); dir && *dir) return fs::path(dir);
  std::error_code ec;
  if (const fs::path installed = installedDataDir();
      !installed.empty() && fs::exists(installed / "robots", ec))
    return installed;
  const fs::path source = fs::path(HG_RESOURCE_DIR);
  if (fs::exists(source / "robots", ec)) return source;
  return fs::path(HG_INSTALLED_RESOURCE_DIR);
}

fs::path bundledKr5Urdf() { return resourceDir() / "robots/kr5_arc/urdf/kr5_arc.urdf"; }

fs::path demoScanFile() { return resourceDir() / "scans/demo_cell.ply"; }

}  // namespace hg
