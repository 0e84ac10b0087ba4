#pragma once
/// Where an installed HandGuide keeps its data: `<prefix>/share/handguide`, found from the
/// running executable (`<prefix>/bin/handguide…`), so a package installed under any prefix
/// (/usr from the .deb, /usr/local from `cmake --install`) finds its resources.

#include <filesystem>

namespace hg {

/// `<executable's folder>/../share/handguide` when it exists, else empty.
std::filesystem::path installedDataDir();
/// installedDataDir() / relative, or empty when there is no installed data folder.
std::filesystem::path installedDataPath(const std::filesystem::path& relative);

}  // namespace hg
