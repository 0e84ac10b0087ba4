#include "core/headset/robot_assets.hpp"

#include <tinyxml2.h>

#include <map>

#include "core/common/error.hpp"

namespace hg::headset {
namespace {

/// Every <mesh filename="…"> under `element`, depth first.
void collectMeshes(tinyxml2::XMLElement* element, std::vector<tinyxml2::XMLElement*>& out) {
  for (auto* child = element->FirstChildElement(); child; child = child->NextSiblingElement()) {
    if (std::string(child->Name()) == "mesh" && child->Attribute("filename")) out.push_back(child);
    collectMeshes(child, out);
  }
}

}  // namespace

RobotAssets buildRobotAssets(const RobotModel& model, const std::filesystem::path& model_file,
                             const ModelLoadSettings& settings, const std::string& mesh_base_url) {
  // The loader resolved every URI once; the same URI resolves to the same file here.
  std::map<std::string, std::filesystem::path> resolved;
  for (const Link& link : model.links) {
    for (const auto* geometries : {&link.visuals, &link.collisions})
      for (const LinkGeometry& g : *geometries)
        if (g.kind == GeometryKind::Mesh && !g.resolved_file.empty())
          resolved.emplace(g.source, g.resolved_file);
  }
  const std::string xml = loadRobotXml(model_file, settings);
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS || !doc.RootElement())
    throw LoadError(model_file.string(), 0, "robot", "the URDF cannot be parsed");
  std::vector<tinyxml2::XMLElement*> meshes;
  collectMeshes(doc.RootElement(), meshes);

  RobotAssets assets;
  std::map<std::filesystem::path, std::size_t> index_of;
  for (tinyxml2::XMLElement* mesh : meshes) {
    const auto it = resolved.find(mesh->Attribute("filename"));
    if (it == resolved.end()) continue;  // not loaded (e.g. meshes off): left as written
    auto [slot, added] = index_of.emplace(it->second, assets.files.size());
    if (added) {
      assets.files.push_back(it->second);
      assets.names.push_back(it->second.filename().string());
    }
    const std::size_t k = slot->second;
    const std::string url = mesh_base_url + "/" + std::to_string(k) + "/" + assets.names[k];
    mesh->SetAttribute("filename", url.c_str());
  }
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  assets.urdf = printer.CStr();
  return assets;
}

std::filesystem::path assetFile(const RobotAssets& assets, const std::string& relative_path) {
  const auto slash = relative_path.find('/');
  if (slash == std::string::npos || slash == 0) return {};
  std::size_t k = 0;
  for (std::size_t i = 0; i < slash; ++i) {
    const char c = relative_path[i];
    if (c < '0' || c > '9' || k > assets.files.size()) return {};
    k = k * 10 + static_cast<std::size_t>(c - '0');
  }
  if (k >= assets.files.size() || relative_path.substr(slash + 1) != assets.names[k]) return {};
  return assets.files[k];
}

}  // namespace hg::headset
