#include "core/model/package_resolver.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace hg {
namespace fs = std::filesystem;
namespace {

void splitPathList(const char* list, std::vector<fs::path>& out) {
  if (!list) return;
  std::stringstream stream(list);
  std::string item;
  while (std::getline(stream, item, ':'))
    if (!item.empty()) out.emplace_back(item);
}

/// The folder holding package.xml above `file`, if any.
std::optional<fs::path> owningPackage(const fs::path& file) {
  std::error_code ec;
  fs::path dir = fs::absolute(file, ec).parent_path();
  while (!dir.empty()) {
    if (fs::exists(dir / "package.xml", ec)) return dir;
    if (dir == dir.root_path()) break;
    dir = dir.parent_path();
  }
  return std::nullopt;
}

/// The <name> of a package.xml, or the folder name when it has none.
std::string packageName(const fs::path& package_dir) {
  std::error_code ec;
  const fs::path manifest = package_dir / "package.xml";
  if (fs::exists(manifest, ec)) {
    std::ifstream in(manifest);
    std::stringstream text;
    text << in.rdbuf();
    const std::string xml = text.str();
    const auto open = xml.find("<name>");
    const auto close = xml.find("</name>", open);
    if (open != std::string::npos && close != std::string::npos) {
      std::string name = xml.substr(open + 6, close - open - 6);
      const auto first = name.find_first_not_of(" \t\r\n");
      const auto last = name.find_last_not_of(" \t\r\n");
      if (first != std::string::npos) return name.substr(first, last - first + 1);
    }
  }
  return package_dir.filename().string();
}

}  // namespace

PackageResolver::PackageResolver(const PackagePathSettings& settings, const fs::path& model_file) {
  m_roots = settings.package_paths;
  if (settings.use_ros_package_path) splitPathList(std::getenv("ROS_PACKAGE_PATH"), m_roots);
  if (!model_file.empty()) {
    if (auto own = owningPackage(model_file)) {
      m_roots.push_back(*own);
      m_roots.push_back(own->parent_path());  // sibling packages of a workspace
    }
  }
}

std::optional<fs::path> PackageResolver::findPackage(const std::string& package) const {
  std::error_code ec;
  for (const auto& root : m_roots) {
    // The root may itself be the package, or hold it directly, or hold it one level down
    // (a catkin workspace's src/<repo>/<package>).
    if (fs::exists(root / "package.xml", ec) && packageName(root) == package) return root;
    if (fs::is_directory(root / package, ec)) return root / package;
    for (const auto& entry : fs::directory_iterator(root, ec)) {
      if (!entry.is_directory(ec)) continue;
      if (fs::is_directory(entry.path() / package, ec)) return entry.path() / package;
    }
  }
  return std::nullopt;
}

std::optional<fs::path> PackageResolver::resolve(const std::string& uri,
                                                 const fs::path& base_dir) const {
  std::error_code ec;
  const std::string package_scheme = "package://";
  const std::string file_scheme = "file://";
  if (uri.rfind(package_scheme, 0) == 0) {
    const std::string rest = uri.substr(package_scheme.size());
    const auto slash = rest.find('/');
    if (slash == std::string::npos) return std::nullopt;
    const auto package = findPackage(rest.substr(0, slash));
    if (!package) return std::nullopt;
    const fs::path file = *package / rest.substr(slash + 1);
    if (fs::exists(file, ec)) return file;
    return std::nullopt;
  }
  fs::path file =
      uri.rfind(file_scheme, 0) == 0 ? fs::path(uri.substr(file_scheme.size())) : fs::path(uri);
  if (file.is_relative()) file = base_dir / file;
  if (fs::exists(file, ec)) return file;
  return std::nullopt;
}

std::string PackageResolver::describeSearch(const std::string& uri,
                                            const fs::path& base_dir) const {
  std::string text;
  if (uri.rfind("package://", 0) == 0) {
    text = "searched package roots:";
    if (m_roots.empty()) text += " (none; give --package-path or set ROS_PACKAGE_PATH)";
    for (const auto& root : m_roots) text += " " + root.string();
  } else {
    text = "searched: " + base_dir.string();
  }
  return text;
}

}  // namespace hg
