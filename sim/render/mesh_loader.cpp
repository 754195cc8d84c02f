#include "render/mesh_loader.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <filesystem>

namespace ersa::render {

ersa::Expected<std::shared_ptr<const MeshData>> load_mesh(const std::string& path, const MeshLoadOptions& options) {
  if (!std::filesystem::exists(path)) return ersa::make_error("mesh file '" + path + "' does not exist");
  Assimp::Importer importer;
  // Drop lines and points so only triangles remain after triangulation.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_GenSmoothNormals |
                aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (!scene || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) || scene->mNumMeshes == 0)
    return ersa::make_error("mesh file '" + path + "': " + std::string(importer.GetErrorString()[0]
                                                                            ? importer.GetErrorString()
                                                                            : "no meshes"));
  auto out = std::make_shared<MeshData>();
  const float s = static_cast<float>(options.scale);
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    if (!(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const auto base = static_cast<std::uint32_t>(out->positions.size());
    for (unsigned i = 0; i < mesh->mNumVertices; ++i) {
      const aiVector3D& p = mesh->mVertices[i];
      out->positions.emplace_back(s * p.x, s * p.y, s * p.z);
      if (mesh->HasNormals()) {
        const aiVector3D& n = mesh->mNormals[i];
        out->normals.emplace_back(n.x, n.y, n.z);
      } else {
        out->normals.emplace_back(0.0f, 0.0f, 1.0f);
      }
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      for (int k = 0; k < 3; ++k) out->indices.push_back(base + face.mIndices[k]);
    }
  }
  if (out->indices.empty()) return ersa::make_error("mesh file '" + path + "' has no triangles");
  return std::shared_ptr<const MeshData>(std::move(out));
}

}  // namespace ersa::render
