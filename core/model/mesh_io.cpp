#include "core/model/mesh_io.hpp"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <tinyxml2.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "core/common/error.hpp"
#include "core/model/mesh_cache.hpp"

namespace hg {
namespace {

/// The most rows (vertices, faces) a PLY mesh's header may announce; a header that claims more,
/// or more rows than the file's bytes can hold, is refused before assimp allocates for them.
constexpr std::size_t kMaxMeshElements = 100'000'000;

void appendNode(const aiScene& scene, const aiNode& node, const aiMatrix4x4& T_parent,
                const Eigen::Vector3d& scale, TriangleMesh& out) {
  const aiMatrix4x4 T = T_parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const auto offset = static_cast<std::uint32_t>(out.vertices.size());
    out.vertices.reserve(out.vertices.size() + mesh.mNumVertices);
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = T * mesh.mVertices[v];
      out.vertices.emplace_back(static_cast<float>(p.x * scale.x()),
                                static_cast<float>(p.y * scale.y()),
                                static_cast<float>(p.z * scale.z()));
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      out.triangles.emplace_back(face.mIndices[0] + offset, face.mIndices[1] + offset,
                                 face.mIndices[2] + offset);
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c)
    appendNode(scene, *node.mChildren[c], T, scale, out);
}

bool isPlyType(const std::string& name) {
  static const char* const types[] = {"char",  "uchar",  "short",   "ushort", "int",   "uint",
                                      "float", "double", "int8",    "uint8",  "int16", "uint16",
                                      "int32", "uint32", "float32", "float64"};
  for (const char* type : types)
    if (name == type) return true;
  return false;
}

/// assimp's PLY reader trusts its header: it reserves what the counts announce, and loops or
/// leaks on some malformed lines (found by tests/fuzz). So the header is checked first: only
/// the lines PLY defines, every count within kMaxMeshElements and within what the file's bytes
/// can hold (a row takes at least a byte per property in binary, two in ASCII).
void checkPlyHeader(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string line;
  if (!std::getline(in, line)) return;
  std::transform(line.begin(), line.end(), line.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (line.rfind("ply", 0) != 0) return;  // not PLY (assimp's test ignores case): assimp decides
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) return;
  const auto refuse = [&](const std::string& problem) {
    throw LoadError(file.string(), 0, "mesh", problem);
  };
  const auto isCount = [](const std::string& text) {
    return !text.empty() && text.size() <= 19 &&
           text.find_first_not_of("0123456789") == std::string::npos;
  };
  std::uintmax_t needed = 0, per_byte = 1, count = 0, row = 0;
  bool in_element = false;
  const auto closeElement = [&] {
    if (in_element) needed += count * row * per_byte;  // ≤ 1e8 · lines · 2: no overflow
  };
  while (std::getline(in, line)) {
    std::istringstream stream(line);
    const std::vector<std::string> words{std::istream_iterator<std::string>(stream), {}};
    const std::string key = words.empty() ? "" : words[0];
    if (key == "end_header") {
      closeElement();
      if (needed > size)
        refuse("truncated: the header's element counts need at least " + std::to_string(needed) +
               " bytes, the file has " + std::to_string(size));
      return;
    }
    bool valid = key == "comment" || key == "obj_info";
    if (key == "format") {
      valid = words.size() == 3 && (words[1] == "ascii" || words[1] == "binary_little_endian" ||
                                    words[1] == "binary_big_endian");
      per_byte = valid && words[1] == "ascii" ? 2 : 1;
    } else if (key == "element") {
      valid = words.size() == 3 && isCount(words[2]);
      if (valid) {
        closeElement();
        count = std::stoull(words[2]);
        row = 0;
        in_element = true;
        if (count > kMaxMeshElements)
          refuse("element '" + words[1] + "' count " + words[2] + " is over the limit of " +
                 std::to_string(kMaxMeshElements) + " (hg::kMaxMeshElements)");
      }
    } else if (key == "property") {
      const bool list = words.size() > 1 && words[1] == "list";
      valid = in_element && (list ? words.size() == 5 && isPlyType(words[2]) && isPlyType(words[3])
                                  : words.size() == 3 && isPlyType(words[1]));
      ++row;
    }
    if (!valid) refuse("bad PLY header line '" + line + "'");
  }
  refuse("truncated: the PLY header has no end_header line");  // assimp reads on forever
}

/// assimp's COLLADA reader loops forever on bytes other than numbers inside its number arrays
/// (found by tests/fuzz/mesh_fuzz): check them, and the XML, first.
void checkColladaArrays(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".dae") return;
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(file.c_str()) != tinyxml2::XML_SUCCESS)
    throw LoadError(file.string(), doc.ErrorLineNum(), "mesh",
                    std::string("COLLADA is not well-formed XML: ") + doc.ErrorStr());
  std::vector<const tinyxml2::XMLElement*> stack{doc.RootElement()};
  while (!stack.empty()) {
    const tinyxml2::XMLElement* element = stack.back();
    stack.pop_back();
    if (!element) continue;
    const std::string name = element->Name();
    if (name == "p" || name == "vcount" || name == "v" || name == "float_array" ||
        name == "int_array") {
      const char* text = element->GetText();
      const std::string_view numbers = text ? text : "";
      // Index lists hold whole numbers only: assimp reads "2." in a <p> as a number without
      // end and allocates until memory runs out (found by mesh_fuzz).
      const bool integers = name != "float_array";
      const char* allowed = !integers             ? "0123456789+-.eE \t\r\n"
                            : name == "int_array" ? "0123456789+- \t\r\n"
                                                  : "0123456789 \t\r\n";
      // assimp dereferences a missing count of a number array (a crash found by mesh_fuzz).
      if (name == "float_array" || name == "int_array") {
        const char* count = element->Attribute("count");
        const std::string_view digits = count ? count : "";
        if (digits.empty() || digits.find_first_not_of("0123456789") != std::string_view::npos)
          throw LoadError(file.string(), element->GetLineNum(), "mesh",
                          "<" + name + "> has no whole-number count attribute");
      }
      if (numbers.find_first_not_of(allowed) != std::string_view::npos)
        throw LoadError(file.string(), element->GetLineNum(), "mesh",
                        "<" + name + "> holds something other than " +
                            (integers ? "whole numbers" : "numbers"));
    }
    for (const auto* child = element->FirstChildElement(); child;
         child = child->NextSiblingElement())
      stack.push_back(child);
  }
}

/// Triangulation asserts (aborts) when a mesh claims polygons but has none: refuse such a mesh.
void checkPrimitiveTypes(const std::filesystem::path& file, const aiScene& scene) {
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[m];
    unsigned types = 0;
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const unsigned n = mesh.mFaces[f].mNumIndices;
      if (n == 0)
        throw LoadError(file.string(), 0, "mesh",
                        "corrupt mesh " + std::to_string(m) + ": face " + std::to_string(f) +
                            " has no vertices");
      types |= n == 1   ? aiPrimitiveType_POINT
               : n == 2 ? aiPrimitiveType_LINE
               : n == 3 ? aiPrimitiveType_TRIANGLE
                        : aiPrimitiveType_POLYGON;
    }
    if (types != (mesh.mPrimitiveTypes & types) || (mesh.mPrimitiveTypes & ~types) != 0)
      throw LoadError(
          file.string(), 0, "mesh",
          "corrupt mesh " + std::to_string(m) + ": its faces do not match its primitive types");
  }
}

}  // namespace

TriangleMesh loadMesh(const std::filesystem::path& file, const MeshLoadSettings& settings) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw LoadError(file.string(), 0, "mesh", "file not found");
  const std::string cache_key = settings.use_cache ? meshCacheKey(file, settings) : std::string();
  if (!cache_key.empty())
    if (std::optional<TriangleMesh> cached = readCachedMesh(cache_key)) return std::move(*cached);

  checkPlyHeader(file);
  checkColladaArrays(file);

  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS | aiComponent_COLORS |
                                                          aiComponent_TEXCOORDS |
                                                          aiComponent_TANGENTS_AND_BITANGENTS);
  // Two passes: read and validate, check what assimp's later steps assume (they abort the
  // process on some corrupt files, found by tests/fuzz/mesh_fuzz), then post-process.
  const auto failed = [&](const aiScene* scene) {
    if (scene && scene->mRootNode && !(scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) return;
    std::string reason = importer.GetErrorString();
    if (reason.empty()) reason = "unreadable or unsupported mesh";
    throw LoadError(file.string(), 0, "mesh", reason);
  };
  const aiScene* scene = importer.ReadFile(file.string(), aiProcess_ValidateDataStructure);
  failed(scene);
  checkPrimitiveTypes(file, *scene);
  const unsigned flags =
      aiProcess_Triangulate | aiProcess_RemoveComponent | aiProcess_SortByPType |
      (settings.join_identical_vertices ? unsigned{aiProcess_JoinIdenticalVertices} : 0u);
  scene = importer.ApplyPostProcessing(flags);
  failed(scene);

  TriangleMesh mesh;
  appendNode(*scene, *scene->mRootNode, aiMatrix4x4(), settings.scale, mesh);
  if (mesh.empty()) throw LoadError(file.string(), 0, "mesh", "the mesh has no triangles");
  if (!cache_key.empty()) writeCachedMesh(cache_key, mesh);
  return mesh;
}

}  // namespace hg
