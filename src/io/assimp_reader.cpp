#include "io/assimp_reader.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cmath>

#include "balloon/errors.hpp"

namespace balloon::detail {

PolygonSoup read_with_assimp(const std::string& path, const ReadLimits& limits) {
  Assimp::Importer importer;
  // Drop what is not geometry so that no normals, UVs or colours split vertices.
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS | aiComponent_TEXCOORDS |
                                                          aiComponent_COLORS |
                                                          aiComponent_TANGENTS_AND_BITANGENTS);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_RemoveComponent | aiProcess_PreTransformVertices | aiProcess_ValidateDataStructure);
  if (scene == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) {
    throw IoError(printable(path) + ": assimp could not read it (" + printable(importer.GetErrorString(), 300) +
                  "); check that the file is a complete mesh in a format assimp knows");
  }
  PolygonSoup soup;
  soup.reader = "assimp";
  soup.format = file_extension(path);
  soup.parts = static_cast<int>(scene->mNumMeshes);
  long nv = 0, nf = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    nv += scene->mMeshes[m]->mNumVertices;
    nf += scene->mMeshes[m]->mNumFaces;
  }
  if (nv > limits.max_vertices || nf > limits.max_faces) {
    throw IoError(printable(path) + ": " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                  " faces exceed the limit (" + std::to_string(limits.max_vertices) + " / " +
                  std::to_string(limits.max_faces) + "); decimate the mesh or raise the limit");
  }
  soup.V.resize(nv, 3);
  const bool y_up = soup.format == "gltf" || soup.format == "glb";  // Y up by the glTF 2.0 specification
  soup.polygons.reserve(static_cast<size_t>(nf));
  int base = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    for (unsigned i = 0; i < mesh->mNumVertices; ++i) {
      const aiVector3D& p = mesh->mVertices[i];
      for (const double c : {static_cast<double>(p.x), static_cast<double>(p.y), static_cast<double>(p.z)})
        if (!std::isfinite(c) || std::abs(c) > limits.max_coordinate)
          throw IoError(printable(path) + ": vertex " + std::to_string(base + static_cast<int>(i)) +
                        " has a coordinate that is not finite or beyond " +
                        std::to_string(static_cast<long long>(limits.max_coordinate)) + "; fix the file or its units");
      if (y_up)  // glTF's +Y up is balloon's +Z: (x, y, z) -> (x, -z, y), a rotation (orientation kept)
        soup.V.row(base + static_cast<int>(i)) << p.x, -p.z, p.y;
      else
        soup.V.row(base + static_cast<int>(i)) << p.x, p.y, p.z;
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices < 3) {
        ++soup.skipped_elements;
        continue;
      }
      std::vector<int> poly(face.mNumIndices);
      for (unsigned k = 0; k < face.mNumIndices; ++k) poly[k] = base + static_cast<int>(face.mIndices[k]);
      soup.polygons.push_back(std::move(poly));
    }
    base += static_cast<int>(mesh->mNumVertices);
  }
  return soup;
}

}  // namespace balloon::detail
