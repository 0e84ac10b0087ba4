#pragma once
/// Resolves `package://` and `file://` URIs and `$(find pkg)` through a package path list.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace hg {

struct PackagePathSettings {
  std::vector<std::filesystem::path> package_paths;  ///< from --package-path, searched first
  bool use_ros_package_path = true;                  ///< also search $ROS_PACKAGE_PATH
};

class PackageResolver {
 public:
  /// `model_file` adds the model's own package: walk up from it to a folder with package.xml.
  PackageResolver(const PackagePathSettings& settings, const std::filesystem::path& model_file);

  /// Folder of the named package, if found.
  std::optional<std::filesystem::path> findPackage(const std::string& package) const;
  /// Resolves a mesh URI (package://, file://, absolute or relative to `base_dir`).
  /// Returns nullopt when the file does not exist; searchedFolders() then says where it looked.
  std::optional<std::filesystem::path> resolve(const std::string& uri,
                                               const std::filesystem::path& base_dir) const;
  /// Every folder searched for packages, in order (for error messages).
  const std::vector<std::filesystem::path>& searchRoots() const { return m_roots; }
  /// Human-readable list of the folders a failed resolve() looked in.
  std::string describeSearch(const std::string& uri, const std::filesystem::path& base_dir) const;

 private:
  std::vector<std::filesystem::path> m_roots;  ///< folders that hold packages (or are one)
};

}  // namespace hg
