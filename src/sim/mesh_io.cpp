#include "mop/sim/mesh_io.hpp"

#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"

namespace mop::sim {

namespace {
Rgb toRgb(const aiColor4D& c) {
  return Rgb(std::clamp(c.r, 0.0f, 1.0f), std::clamp(c.g, 0.0f, 1.0f), std::clamp(c.b, 0.0f, 1.0f));
}

std::shared_ptr<Texture> loadTexture(const aiScene* scene, const aiMaterial* mat,
                                     const std::string& mesh_path) {
  for (aiTextureType type : {aiTextureType_BASE_COLOR, aiTextureType_DIFFUSE}) {
    if (mat->GetTextureCount(type) == 0) continue;
    aiString rel;
    if (mat->GetTexture(type, 0, &rel) != AI_SUCCESS) continue;
    auto tex = std::make_shared<Texture>();
    if (const aiTexture* emb = scene->GetEmbeddedTexture(rel.C_Str())) {
      if (emb->mHeight == 0) {  // compressed (PNG/JPEG) bytes
        const cv::Mat buf(1, static_cast<int>(emb->mWidth), CV_8UC1, emb->pcData);
        tex->image = cv::imdecode(buf, cv::IMREAD_COLOR);
      } else {  // raw BGRA texels
        cv::Mat bgra(static_cast<int>(emb->mHeight), static_cast<int>(emb->mWidth), CV_8UC4,
                     emb->pcData);
        cv::cvtColor(bgra, tex->image, cv::COLOR_BGRA2BGR);
      }
      if (tex->image.empty())
        throw IoError(mesh_path,
                      std::string("cannot decode embedded texture '") + rel.C_Str() + "'");
      return tex;
    }
    std::string name = rel.C_Str();
    std::replace(name.begin(), name.end(), '\\', '/');
    const auto file = (std::filesystem::path(mesh_path).parent_path() / name).string();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec))
      throw IoError(mesh_path, "texture '" + name + "' not found (looked for " + file + ")");
    tex->image = cv::imread(file, cv::IMREAD_COLOR);
    if (tex->image.empty())
      throw IoError(file, "cannot decode texture image (referenced by " + mesh_path + ")");
    return tex;
  }
  return nullptr;
}
}  // namespace

std::vector<LoadedMeshPart> loadMeshFile(const std::string& path, const Eigen::Vector3f& scale) {
  requireFile(path);
  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_GenSmoothNormals | aiProcess_JoinIdenticalVertices |
                aiProcess_FlipUVs | aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (!scene || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) || !scene->mRootNode)
    throw IoError(path, std::string("cannot load mesh: ") + importer.GetErrorString());
  std::vector<LoadedMeshPart> parts;
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    const aiMesh* am = scene->mMeshes[mi];
    if (!(am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) || am->mNumFaces == 0) continue;
    auto mesh = std::make_shared<Mesh>();
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D& p = am->mVertices[v];
      mesh->positions.emplace_back(p.x * scale.x(), p.y * scale.y(), p.z * scale.z());
      Eigen::Vector3f n =
          am->mNormals ? Eigen::Vector3f(am->mNormals[v].x, am->mNormals[v].y, am->mNormals[v].z)
                       : Eigen::Vector3f::UnitZ();
      n = n.cwiseQuotient(scale);  // normals transform with the inverse scale
      mesh->normals.push_back(n.norm() > 0 && n.allFinite() ? n.normalized()
                                                            : Eigen::Vector3f::UnitZ());
      if (am->mTextureCoords[0])
        mesh->uvs.emplace_back(am->mTextureCoords[0][v].x, am->mTextureCoords[0][v].y);
      else
        mesh->uvs.emplace_back(0.0f, 0.0f);
    }
    const bool mirrored = scale.x() * scale.y() * scale.z() < 0;
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;
      mesh->indices.push_back(face.mIndices[0]);
      mesh->indices.push_back(face.mIndices[mirrored ? 2 : 1]);
      mesh->indices.push_back(face.mIndices[mirrored ? 1 : 2]);
    }
    if (mesh->empty()) continue;
    try {
      mesh->validate(path);
    } catch (const DataError& e) {
      throw IoError(path, e.what());
    }
    LoadedMeshPart part;
    part.name = am->mName.length ? am->mName.C_Str() : "mesh" + std::to_string(mi);
    part.mesh = mesh;
    if (am->mMaterialIndex < scene->mNumMaterials) {
      const aiMaterial* mat = scene->mMaterials[am->mMaterialIndex];
      aiColor4D c;
      if (aiGetMaterialColor(mat, AI_MATKEY_BASE_COLOR, &c) == AI_SUCCESS ||
          aiGetMaterialColor(mat, AI_MATKEY_COLOR_DIFFUSE, &c) == AI_SUCCESS)
        part.material.diffuse = toRgb(c);
      if (aiGetMaterialColor(mat, AI_MATKEY_COLOR_SPECULAR, &c) == AI_SUCCESS)
        part.material.specular = toRgb(c);
      float f = 0;
      if (aiGetMaterialFloat(mat, AI_MATKEY_SHININESS, &f) == AI_SUCCESS && f >= 1)
        part.material.shininess = std::min(f, 10000.0f);
      if (aiGetMaterialFloat(mat, AI_MATKEY_OPACITY, &f) == AI_SUCCESS && f > 0 && f <= 1)
        part.material.opacity = f;
      part.material.texture = loadTexture(scene, mat, path);
      if (part.material.texture)
        part.material.diffuse = part.material.diffuse.cwiseMax(Rgb(0, 0, 0));
    }
    parts.push_back(std::move(part));
  }
  if (parts.empty()) throw IoError(path, "mesh file contains no triangles");
  return parts;
}

void writeObj(const std::string& path, const Model& model) {
  std::ostringstream s;
  s << "# written by mop (" << model.name << ")\n";
  std::size_t base = 1;
  for (const auto& part : model.parts) {
    if (!part.mesh) continue;
    s << "o " << (part.name.empty() ? "part" : part.name) << "\n";
    const Eigen::Isometry3f T = part.T_part_in_model.cast<float>();
    for (const auto& p : part.mesh->positions) {
      const Eigen::Vector3f q = T * p;
      s << "v " << q.x() << " " << q.y() << " " << q.z() << "\n";
    }
    for (const auto& n : part.mesh->normals) {
      const Eigen::Vector3f q = T.linear() * n;
      s << "vn " << q.x() << " " << q.y() << " " << q.z() << "\n";
    }
    for (const auto& t : part.mesh->uvs) s << "vt " << t.x() << " " << 1.0f - t.y() << "\n";
    for (std::size_t i = 0; i + 2 < part.mesh->indices.size(); i += 3) {
      s << "f";
      for (int k = 0; k < 3; ++k) {
        const std::size_t v = base + part.mesh->indices[i + k];
        s << " " << v << "/" << v << "/" << v;
      }
      s << "\n";
    }
    base += part.mesh->positions.size();
  }
  writeTextAtomic(path, s.str());
}

}  // namespace mop::sim
