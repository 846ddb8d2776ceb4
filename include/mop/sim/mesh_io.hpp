#pragma once
//! \file mesh_io.hpp
//! Mesh files through assimp: OBJ (+MTL and its textures), PLY, OFF, glTF 2.0 (.gltf/.glb),
//! COLLADA (.dae), STL and every other format assimp reads. Each mesh of the file becomes one
//! part with the file's material (diffuse colour, specular, shininess, opacity, diffuse/base
//! colour texture); node transforms are baked into the vertices.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "mop/sim/model.hpp"

namespace mop::sim {

struct LoadedMeshPart {
  std::string name;
  std::shared_ptr<Mesh> mesh;
  Material material;
};

//! Loads a mesh file; vertices are multiplied by `scale` (per axis). Throws IoError naming the
//! file when it is missing, assimp cannot read it, it has no triangles, or a texture it
//! references is missing (the message names the texture too).
std::vector<LoadedMeshPart> loadMeshFile(const std::string& path,
                                         const Eigen::Vector3f& scale = Eigen::Vector3f::Ones());

//! Writes a model (all parts, transforms baked, no materials) as Wavefront OBJ — for
//! inspecting generated objects in a mesh viewer and for round-trip tests.
void writeObj(const std::string& path, const Model& model);

}  // namespace mop::sim
