#include "core/model/mesh_io.hpp"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <system_error>

#include "core/common/error.hpp"
#include "core/model/mesh_cache.hpp"

namespace hg {
namespace {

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

}  // namespace

TriangleMesh loadMesh(const std::filesystem::path& file, const MeshLoadSettings& settings) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw LoadError(file.string(), 0, "mesh", "file not found");
  const std::string cache_key = settings.use_cache ? meshCacheKey(file, settings) : std::string();
  if (!cache_key.empty())
    if (std::optional<TriangleMesh> cached = readCachedMesh(cache_key)) return std::move(*cached);

  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS | aiComponent_COLORS |
                                                          aiComponent_TEXCOORDS |
                                                          aiComponent_TANGENTS_AND_BITANGENTS);
  const unsigned flags =
      aiProcess_Triangulate | aiProcess_RemoveComponent | aiProcess_SortByPType |
      (settings.join_identical_vertices ? unsigned{aiProcess_JoinIdenticalVertices} : 0u);
  const aiScene* scene = importer.ReadFile(file.string(), flags);
  if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
    std::string reason = importer.GetErrorString();
    if (reason.empty()) reason = "unreadable or unsupported mesh";
    throw LoadError(file.string(), 0, "mesh", reason);
  }

  TriangleMesh mesh;
  appendNode(*scene, *scene->mRootNode, aiMatrix4x4(), settings.scale, mesh);
  if (mesh.empty()) throw LoadError(file.string(), 0, "mesh", "the mesh has no triangles");
  if (!cache_key.empty()) writeCachedMesh(cache_key, mesh);
  return mesh;
}

}  // namespace hg
