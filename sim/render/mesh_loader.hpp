// Loading triangle meshes from files (OBJ, STL, DAE, anything assimp reads) into MeshData.
#pragma once

#include "render/scene.hpp"
#include "ersa/expected.hpp"

#include <memory>
#include <string>

namespace ersa::render {

struct MeshLoadOptions {
  double scale = 1.0;  // file units -> metres (STL files are often in millimetres: 0.001)
};

// All meshes of the file, with node transforms applied, merged into one mesh in the file's root
// frame. Missing normals are generated (smooth). Errors name the file.
ersa::Expected<std::shared_ptr<const MeshData>> load_mesh(const std::string& path, const MeshLoadOptions& options = {});

}  // namespace ersa::render
