#pragma once
//! \file object_set.hpp
//! Object sets: named collections of objects described in JSON (format "mop-object-set",
//! docs/formats.md). Each object is a list of parts — a primitive (box, cylinder, ellipsoid,
//! revolve, extrude, flat, tube, rect) or a mesh file — with a transform, a material (colour,
//! Phong terms, procedural or file texture, time-of-flight properties) and markers (coloured
//! dots, tape) at given surface positions. The built-in sets of mop produce the same JSON, so
//! every object can be exported, edited and loaded back.

#include <memory>
#include <string>
#include <vector>

#include "mop/core/json.hpp"
#include "mop/sim/model.hpp"

namespace mop::sim {

constexpr int kObjectSetFormatVersion = 1;
constexpr const char* kObjectSetFormatName = "mop-object-set";

struct ObjectEntry {
  std::string name;      //!< unique within the set
  std::string category;  //!< class label (defaults to the name)
  //! How the object is placed on the turntable: "none" (rests on its base, the default) or
  //! "stand" (propped up on a stand, as the dissertation's silverware and scissors).
  std::string support = "none";
  std::shared_ptr<const Model> model;
};

struct ObjectSet {
  std::string name;
  std::string description;
  std::vector<ObjectEntry> objects;
  Json spec;  //!< the JSON document the set was built from

  //! Object by name; throws InvalidArgument listing the names when there is none.
  const ObjectEntry& find(const std::string& name) const;
  //! Distinct categories in order of first appearance.
  std::vector<std::string> categories() const;
};

//! Loads and builds a set from a file. Mesh and texture files are relative to the file's
//! directory. Unknown fields, wrong types, missing meshes/textures and impossible values give
//! IoError naming the file, the object, the field and the problem.
ObjectSet loadObjectSet(const std::string& path);

//! Builds a set from a JSON document; `where` names it in errors (a path or "preset NAME").
ObjectSet objectSetFromJson(const Json& doc, const std::string& where,
                            const std::string& base_dir = "");

//! Builds one object (an element of "objects") — used by generators that emit objects one at a
//! time. `where` prefixes errors.
ObjectEntry objectFromJson(const Json& obj, const std::string& where,
                           const std::string& base_dir = "");

//! Writes `spec` (a complete object-set document) atomically after checking that it builds.
void writeObjectSet(const std::string& path, const Json& spec);

}  // namespace mop::sim
