// glTF 2.0 binary (.glb) frames through assimp's "glb2" exporter: one mesh and node per body.
#include <assimp/Exporter.hpp>
#include <assimp/material.h>
#include <assimp/scene.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "balloon/errors.hpp"
#include "balloon/io/render.hpp"
#include "balloon/geometry/measures.hpp"
#include "io/mesh_formats.hpp"

namespace balloon::detail {

std::string glb_bytes(const std::string& path, const Vertices& V, const Faces& F, const ExportOptions& o) {
  const Eigen::Index nv = V.rows();
  // The bodies: contiguous vertex ranges (write_mesh checked that vertex_body does not decrease
  // and that no face joins two bodies).
  std::vector<Eigen::Index> first{0};
  std::vector<int> ids;
  if (o.vertex_body && nv > 0) {
    ids.push_back((*o.vertex_body)(0));
    for (Eigen::Index i = 1; i < nv; ++i)
      if ((*o.vertex_body)(i) != (*o.vertex_body)(i - 1)) {
        first.push_back(i);
        ids.push_back((*o.vertex_body)(i));
      }
  } else {
    ids.push_back(0);
  }
  first.push_back(nv);
  const size_t nb = ids.size();
  std::vector<std::vector<Eigen::Index>> faces(nb);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const auto b = static_cast<size_t>(std::upper_bound(first.begin(), first.end() - 1, F(f, 0)) - first.begin() - 1);
    faces[b].push_back(f);
  }
  const Eigen::MatrixXd N = o.normals ? vertex_normals(V, F) : Eigen::MatrixXd();
  double smax = o.strain_colour_max;
  if (o.vertex_strain && !(smax > 0)) smax = std::max(1e-6, o.vertex_strain->size() ? o.vertex_strain->maxCoeff() : 0.0);

  // glTF is +Y up: balloon's (x, y, z) (Z up) is stored as (x, z, -y), a rotation about x.
  auto gltf = [](double x, double y, double z) {
    return aiVector3D(static_cast<ai_real>(x), static_cast<ai_real>(z), static_cast<ai_real>(-y));
  };
  auto scene = std::make_unique<aiScene>();
  scene->mNumMaterials = 1;
  scene->mMaterials = new aiMaterial*[1];
  scene->mMaterials[0] = new aiMaterial();
  {
    const aiString name("balloon rubber");
    scene->mMaterials[0]->AddProperty(&name, AI_MATKEY_NAME);
    const aiColor4D white(1, 1, 1, 1);
    scene->mMaterials[0]->AddProperty(&white, 1, AI_MATKEY_COLOR_DIFFUSE);
  }
  scene->mRootNode = new aiNode("balloon");
  scene->mRootNode->mNumChildren = static_cast<unsigned>(nb);
  scene->mRootNode->mChildren = new aiNode*[nb];
  scene->mNumMeshes = static_cast<unsigned>(nb);
  scene->mMeshes = new aiMesh*[nb];
  for (size_t b = 0; b < nb; ++b) {
    const Eigen::Index v0 = first[b], n = first[b + 1] - first[b];
    const std::string name = static_cast<size_t>(ids[b]) < o.body_names.size() && ids[b] >= 0
                                 ? printable(o.body_names[static_cast<size_t>(ids[b])], 80)
                                 : "body_" + std::to_string(ids[b]);
    aiMesh* m = new aiMesh();
    scene->mMeshes[b] = m;
    m->mName = aiString(name);
    m->mMaterialIndex = 0;
    m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
    m->mNumVertices = static_cast<unsigned>(n);
    m->mVertices = new aiVector3D[static_cast<size_t>(n)];
    if (o.normals) m->mNormals = new aiVector3D[static_cast<size_t>(n)];
    if (o.vertex_strain) m->mColors[0] = new aiColor4D[static_cast<size_t>(n)];
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Index g = v0 + i;
      m->mVertices[i] = gltf(V(g, 0), V(g, 1), V(g, 2));
      if (o.normals) m->mNormals[i] = gltf(N(g, 0), N(g, 1), N(g, 2));
      if (o.vertex_strain) {
        const auto c = strain_colour((*o.vertex_strain)(g) / smax);
        m->mColors[0][i] = aiColor4D(c[0] / 255.0f, c[1] / 255.0f, c[2] / 255.0f, 1.0f);
      }
    }
    m->mNumFaces = static_cast<unsigned>(faces[b].size());
    m->mFaces = new aiFace[faces[b].size()];
    for (size_t k = 0; k < faces[b].size(); ++k) {
      aiFace& face = m->mFaces[k];
      face.mNumIndices = 3;
      face.mIndices = new unsigned[3];
      for (int c = 0; c < 3; ++c) face.mIndices[c] = static_cast<unsigned>(F(faces[b][k], c) - v0);
    }
    aiNode* node = new aiNode(name);
    node->mParent = scene->mRootNode;
    node->mNumMeshes = 1;
    node->mMeshes = new unsigned[1];
    node->mMeshes[0] = static_cast<unsigned>(b);
    scene->mRootNode->mChildren[b] = node;
  }
  Assimp::Exporter exporter;
  const aiExportDataBlob* blob = exporter.ExportToBlob(scene.get(), "glb2", 0u);
  if (!blob || !blob->data || blob->size == 0)
    throw IoError(printable(path) + ": assimp could not write the glTF binary (" + printable(exporter.GetErrorString(), 300) +
                  "); nothing was written");
  return std::string(static_cast<const char*>(blob->data), blob->size);
}

}  // namespace balloon::detail
