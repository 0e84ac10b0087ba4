#pragma once
/// Where the tests find the bundled resources and their own data files.

#include <filesystem>
#include <string>

namespace hg::test {

/// The repository's resources/ folder.
std::filesystem::path resourceDir();
/// tests/data/.
std::filesystem::path dataDir();
/// The bundled KR 5 arc URDF.
std::filesystem::path kr5Urdf();
/// Reads a whole file into a string (throws std::runtime_error when missing).
std::string readText(const std::filesystem::path& file);
/// Writes `text` to a fresh file under a per-test temporary folder and returns its path.
std::filesystem::path writeTemp(const std::string& name, const std::string& text);

}  // namespace hg::test
