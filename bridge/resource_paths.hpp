#pragma once
/// Where the bundled resources are: $HANDGUIDE_RESOURCE_DIR, the share folder of the prefix the
/// program runs from (installedDataDir()), the source tree (HG_RESOURCE_DIR) or the configured
/// install prefix's share folder, in that order — as handguide-cli looks them up.

#include <filesystem>

namespace hg {

/// The resource folder (may not exist when nothing was found).
std::filesystem::path resourceDir();
/// The bundled KR 5 arc URDF, the embedded default robot.
std::filesystem::path bundledKr5Urdf();
/// The demo spatial scan of the robot cell.
std::filesystem::path demoScanFile();

}  // namespace hg
