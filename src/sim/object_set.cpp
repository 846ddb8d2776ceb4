#include "mop/sim/object_set.hpp"

#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "mop/core/files.hpp"
#include "mop/core/geometry.hpp"
#include "mop/sim/mesh_io.hpp"
#include "mop/sim/texture.hpp"

namespace mop::sim {

namespace {

constexpr float kMarkerSnapTolerance = 0.01f;  // a marker may be this far off the surface [m]

using MeshCache = std::map<std::string, std::vector<LoadedMeshPart>>;

float number(const Json& j, const std::string& key, const std::string& where) {
  if (!j.contains(key)) throw IoError(where, "missing field '" + key + "'");
  if (!j[key].is_number()) throw IoError(where, "field '" + key + "': expected a number");
  const float v = j[key].get<float>();
  if (!std::isfinite(v)) throw IoError(where, "field '" + key + "': not finite");
  return v;
}

float positive(const Json& j, const std::string& key, const std::string& where) {
  const float v = number(j, key, where);
  if (!(v > 0))
    throw IoError(where, "field '" + key + "' = " + std::to_string(v) + ": must be > 0");
  return v;
}

float optNumber(const Json& j, const std::string& key, float def, const std::string& where) {
  return j.contains(key) ? number(j, key, where) : def;
}

int optInt(const Json& j, const std::string& key, int def, int lo, int hi,
           const std::string& where) {
  if (!j.contains(key)) return def;
  if (!j[key].is_number_integer()) throw IoError(where, "field '" + key + "': expected an integer");
  const int v = j[key].get<int>();
  if (v < lo || v > hi)
    throw IoError(where, "field '" + key + "' = " + std::to_string(v) + ": must be in " +
                             std::to_string(lo) + ".." + std::to_string(hi));
  return v;
}

Eigen::Vector3f vec3(const Json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3) throw IoError(where, "expected [x, y, z]");
  Eigen::Vector3f v;
  for (int i = 0; i < 3; ++i) {
    if (!j[i].is_number()) throw IoError(where, "expected numbers");
    v[i] = j[i].get<float>();
  }
  if (!v.allFinite()) throw IoError(where, "not finite");
  return v;
}

Eigen::Vector3f vec3(const Json& obj, const std::string& key, const std::string& where) {
  if (!obj.contains(key)) throw IoError(where, "missing field '" + key + "'");
  return vec3(obj[key], where + "." + key);
}

std::vector<Eigen::Vector2f> points2(const Json& obj, const std::string& key, std::size_t min_n,
                                     const std::string& where) {
  if (!obj.contains(key)) throw IoError(where, "missing field '" + key + "'");
  const Json& a = obj[key];
  if (!a.is_array() || a.size() < min_n)
    throw IoError(where, "field '" + key + "': expected at least " + std::to_string(min_n) +
                             " [a, b] points");
  std::vector<Eigen::Vector2f> pts;
  for (const auto& p : a) {
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
      throw IoError(where, "field '" + key + "': every point must be [a, b] numbers");
    pts.emplace_back(p[0].get<float>(), p[1].get<float>());
    if (!pts.back().allFinite()) throw IoError(where, "field '" + key + "': point not finite");
  }
  return pts;
}

Eigen::Isometry3d transformFromJson(const Json& j, const std::string& where) {
  if (!j.is_object())
    throw IoError(where, "expected an object {translation, rotation_deg} or {matrix}");
  if (j.contains("matrix")) {
    rejectUnknownFields(j, {"matrix"}, where);
    return isometryFromJson(j["matrix"], where + ".matrix");
  }
  rejectUnknownFields(j, {"translation", "rotation_deg"}, where);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (j.contains("translation"))
    T.translation() = vec3(j["translation"], where + ".translation").cast<double>();
  if (j.contains("rotation_deg")) {
    const Eigen::Vector3d r =
        vec3(j["rotation_deg"], where + ".rotation_deg").cast<double>() * kPi / 180.0;
    // R = Rz · Ry · Rx: rotate about x first, then y, then z (fixed axes).
    T.linear() = (Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
  }
  return T;
}

Material materialFromJson(const Json& j, const std::string& where, const std::string& base_dir) {
  rejectUnknownFields(j,
                      {"color", "specular", "shininess", "opacity", "tof_reflectance",
                       "tof_specularity", "texture"},
                      where);
  Material m;
  if (j.contains("color")) m.diffuse = colorFromJson(j["color"], where + ".color");
  if (j.contains("specular")) {
    if (j["specular"].is_number()) {
      const float s = j["specular"].get<float>();
      if (!(s >= 0 && s <= 1))
        throw IoError(where, "field 'specular' = " + std::to_string(s) + ": must be in [0, 1]");
      m.specular = Rgb(s, s, s);
    } else {
      m.specular = colorFromJson(j["specular"], where + ".specular");
    }
  }
  m.shininess = optNumber(j, "shininess", m.shininess, where);
  m.opacity = optNumber(j, "opacity", m.opacity, where);
  m.tof_reflectance = optNumber(j, "tof_reflectance", m.tof_reflectance, where);
  m.tof_specularity = optNumber(j, "tof_specularity", m.tof_specularity, where);
  if (j.contains("texture"))
    m.texture = textureFromJson(j["texture"], where + ".texture", base_dir);
  try {
    m.validate(where);
  } catch (const InvalidArgument& e) {
    throw IoError(where, e.what());
  }
  return m;
}

// A marker as written in JSON, before it is attached to a part.
struct MarkerSpec {
  Marker marker;
  bool has_normal = false, has_direction = false;
  std::string part;  // object-level markers: optional part name
  std::string where;
};

MarkerSpec markerFromJson(const Json& j, const std::string& where, bool object_level) {
  if (object_level)
    rejectUnknownFields(
        j,
        {"shape", "position", "normal", "direction", "radius", "length", "width", "color", "part"},
        where);
  else
    rejectUnknownFields(
        j, {"shape", "position", "normal", "direction", "radius", "length", "width", "color"},
        where);
  MarkerSpec s;
  s.where = where;
  const std::string shape = j.value("shape", std::string("dot"));
  if (shape == "dot")
    s.marker.shape = Marker::Shape::Dot;
  else if (shape == "tape")
    s.marker.shape = Marker::Shape::Tape;
  else
    throw IoError(where, "field 'shape' = '" + shape + "': expected \"dot\" or \"tape\"");
  s.marker.position = vec3(j, "position", where);
  if (j.contains("normal")) {
    const Eigen::Vector3f n = vec3(j["normal"], where + ".normal");
    if (n.norm() < 1e-6f) throw IoError(where, "field 'normal' is the zero vector");
    s.marker.normal = n.normalized();
    s.has_normal = true;
  }
  if (j.contains("direction")) {
    const Eigen::Vector3f d = vec3(j["direction"], where + ".direction");
    if (d.norm() < 1e-6f) throw IoError(where, "field 'direction' is the zero vector");
    s.marker.direction = d.normalized();
    s.has_direction = true;
  }
  if (j.contains("color")) s.marker.color = colorFromJson(j["color"], where + ".color");
  if (s.marker.shape == Marker::Shape::Dot) {
    if (j.contains("length") || j.contains("width") || j.contains("direction"))
      throw IoError(where, "a dot has 'radius', not 'length'/'width'/'direction'");
    s.marker.radius = j.contains("radius") ? positive(j, "radius", where) : 0.005f;
  } else {
    if (j.contains("radius")) throw IoError(where, "tape has 'length' and 'width', not 'radius'");
    s.marker.length = j.contains("length") ? positive(j, "length", where) : 0.02f;
    s.marker.width = j.contains("width") ? positive(j, "width", where) : 0.01f;
  }
  if (object_level && j.contains("part")) s.part = requireJson<std::string>(j, "part", where);
  return s;
}

// Attaches a marker given in the part frame: snaps it to the surface, fills normal/direction.
Marker attachMarker(const MarkerSpec& s, const Part& part, const Eigen::Vector3f& p_in_part,
                    const Eigen::Matrix3f& R_model_to_part) {
  const SurfacePoint sp = closestSurfacePoint(*part.mesh, p_in_part);
  if (sp.distance > kMarkerSnapTolerance)
    throw IoError(s.where, "marker position is " + std::to_string(sp.distance) +
                               " m from the surface of part '" + part.name + "' (at most " +
                               std::to_string(kMarkerSnapTolerance) + " m)");
  Marker m = s.marker;
  m.position = sp.point;
  m.normal = s.has_normal ? Eigen::Vector3f(R_model_to_part * s.marker.normal) : sp.normal;
  if (m.shape == Marker::Shape::Tape) {
    Eigen::Vector3f d = s.has_direction ? Eigen::Vector3f(R_model_to_part * s.marker.direction)
                                        : Eigen::Vector3f(Eigen::Vector3f::UnitZ().cross(m.normal));
    if (!s.has_direction && d.norm() < 1e-3f) d = Eigen::Vector3f::UnitX();
    d -= m.normal * m.normal.dot(d);  // make it tangent
    if (d.norm() < 1e-3f)
      throw IoError(s.where, "tape 'direction' is parallel to the surface normal");
    m.direction = d.normalized();
  }
  try {
    m.validate(s.where);
  } catch (const InvalidArgument& e) {
    throw IoError(s.where, e.what());
  }
  return m;
}

const char* kGeometryKeys[] = {"box",  "cylinder", "ellipsoid", "revolve", "extrude",
                               "flat", "tube",     "rect",      "mesh"};

std::shared_ptr<Mesh> primitiveFromJson(const std::string& kind, const Json& g,
                                        const std::string& where) {
  if (!g.is_object()) throw IoError(where, "expected an object with the " + kind + "'s parameters");
  auto mesh = std::make_shared<Mesh>();
  try {
    if (kind == "box") {
      rejectUnknownFields(g, {"size"}, where);
      const Eigen::Vector3f s = vec3(g, "size", where);
      if (s.minCoeff() <= 0) throw IoError(where, "field 'size': every edge must be > 0");
      *mesh = makeBox(s);
    } else if (kind == "cylinder") {
      rejectUnknownFields(g, {"radius", "height", "segments"}, where);
      *mesh = makeCylinder(positive(g, "radius", where), positive(g, "height", where),
                           optInt(g, "segments", 48, 3, 1024, where));
    } else if (kind == "ellipsoid") {
      rejectUnknownFields(g, {"radii", "segments", "rings"}, where);
      const Eigen::Vector3f r = vec3(g, "radii", where);
      if (r.minCoeff() <= 0) throw IoError(where, "field 'radii': every radius must be > 0");
      *mesh = makeEllipsoid(r, optInt(g, "segments", 32, 3, 1024, where),
                            optInt(g, "rings", 16, 2, 1024, where));
    } else if (kind == "revolve") {
      rejectUnknownFields(g, {"profile", "segments", "crease_deg"}, where);
      *mesh =
          makeRevolution(points2(g, "profile", 2, where), optInt(g, "segments", 48, 3, 1024, where),
                         optNumber(g, "crease_deg", 35.0f, where));
    } else if (kind == "extrude") {
      rejectUnknownFields(g, {"outline", "height"}, where);
      *mesh = makeExtrusion(points2(g, "outline", 3, where), positive(g, "height", where));
    } else if (kind == "flat") {
      rejectUnknownFields(g, {"outline", "thickness"}, where);
      *mesh = makeFlatPart(points2(g, "outline", 3, where), positive(g, "thickness", where));
    } else if (kind == "tube") {
      rejectUnknownFields(g, {"path", "radius", "segments", "caps"}, where);
      if (!g.contains("path") || !g["path"].is_array() || g["path"].size() < 2)
        throw IoError(where, "field 'path': expected at least 2 [x, y, z] points");
      std::vector<Eigen::Vector3f> path;
      for (std::size_t i = 0; i < g["path"].size(); ++i)
        path.push_back(vec3(g["path"][i], where + ".path[" + std::to_string(i) + "]"));
      *mesh = makeTube(path, positive(g, "radius", where),
                       optInt(g, "segments", 16, 3, 1024, where), g.value("caps", true));
    } else if (kind == "rect") {
      rejectUnknownFields(g, {"size"}, where);
      if (!g.contains("size") || !g["size"].is_array() || g["size"].size() != 2 ||
          !g["size"][0].is_number() || !g["size"][1].is_number())
        throw IoError(where, "field 'size': expected [width, height]");
      const float w = g["size"][0].get<float>(), h = g["size"][1].get<float>();
      if (!(w > 0 && h > 0)) throw IoError(where, "field 'size': must be > 0");
      *mesh = makeRect(w, h);
    }
  } catch (const DataError& e) {
    throw IoError(where, e.what());
  } catch (const InvalidArgument& e) {
    throw IoError(where, e.what());
  }
  return mesh;
}

// The parts of a mesh file (`pj["mesh"]`: file relative to base_dir, optional scale), loaded
// once per file and scale; each gets `material` when the part has one, else its own.
void meshParts(const Json& pj, const std::string& where, const std::string& base_dir,
               MeshCache& cache, const std::string& name, const Eigen::Isometry3d& T,
               bool has_material, const Material& material, Model& model) {
  const Json& g = pj["mesh"];
  const std::string gw = where + ".mesh";
  if (!g.is_object()) throw IoError(gw, "expected {\"file\": ..., \"scale\": ...}");
  rejectUnknownFields(g, {"file", "scale"}, gw);
  const std::string rel = requireJson<std::string>(g, "file", gw);
  const std::filesystem::path rp(rel);
  const std::string file =
      rp.is_absolute() || base_dir.empty() ? rel : (std::filesystem::path(base_dir) / rp).string();
  Eigen::Vector3f scale = Eigen::Vector3f::Ones();
  if (g.contains("scale")) {
    if (g["scale"].is_number())
      scale.setConstant(g["scale"].get<float>());
    else
      scale = vec3(g["scale"], gw + ".scale");
    if (!(scale.cwiseAbs().minCoeff() > 0)) throw IoError(gw, "field 'scale' must be non-zero");
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw IoError(file, "mesh file not found (" + gw + ".file)");
  std::ostringstream key;
  key << file << "|" << scale.x() << "," << scale.y() << "," << scale.z();
  auto it = cache.find(key.str());
  if (it == cache.end()) it = cache.emplace(key.str(), loadMeshFile(file, scale)).first;
  for (const auto& lp : it->second) {
    Part p;
    p.name = name + "/" + lp.name;
    p.mesh = lp.mesh;
    p.material = has_material ? material : lp.material;
    p.T_part_in_model = T;
    model.parts.push_back(std::move(p));
  }
}

// A box with a material per face (`face_materials`): six parts.
void boxFaceParts(const Json& pj, const std::string& where, const std::string& base_dir,
                  const std::string& name, const Eigen::Isometry3d& T, const Material& material,
                  Model& model) {
  const Json& fm = pj["face_materials"];
  const std::string fw = where + ".face_materials";
  rejectUnknownFields(fm, {"+x", "-x", "+y", "-y", "+z", "-z"}, fw);
  const Json& g = pj["box"];
  rejectUnknownFields(g, {"size"}, where + ".box");
  const Eigen::Vector3f s = vec3(g, "size", where + ".box");
  if (s.minCoeff() <= 0) throw IoError(where + ".box", "field 'size': every edge must be > 0");
  const char* faces[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  for (int f = 0; f < 6; ++f) {
    Part p;
    p.name = name + "/" + faces[f];
    p.mesh = std::make_shared<Mesh>(makeBoxFace(s, f));
    p.material = fm.contains(faces[f])
                     ? materialFromJson(fm[faces[f]], fw + "." + faces[f], base_dir)
                     : material;
    p.T_part_in_model = T;
    model.parts.push_back(std::move(p));
  }
}

// A primitive part (box, cylinder, …), optionally scaled per axis.
void primitivePart(const Json& pj, const std::string& where, const std::string& kind,
                   const std::string& name, const Eigen::Isometry3d& T, const Material& material,
                   Model& model) {
  Part p;
  p.name = name;
  auto mesh = primitiveFromJson(kind, pj[kind], where + "." + kind);
  if (pj.contains("scale")) {  // per-axis scale of a primitive (e.g. an oval bottle from a revolve)
    const Eigen::Vector3f s = vec3(pj["scale"], where + ".scale");
    if (!(s.minCoeff() > 0)) throw IoError(where, "field 'scale': every factor must be > 0");
    mesh->transform(Eigen::Affine3f(Eigen::Scaling(s)));
  }
  p.mesh = mesh;
  p.material = material;
  p.T_part_in_model = T;
  model.parts.push_back(std::move(p));
}

// The part's `markers`, in the part frame; with several sub-parts (box faces, multi-mesh files,
// from index `first` on) the closest one takes each.
void attachPartMarkers(const Json& pj, const std::string& where, std::size_t first, Model& model) {
  const Json& mk = pj["markers"];
  if (!mk.is_array()) throw IoError(where, "field 'markers': expected an array");
  for (std::size_t i = 0; i < mk.size(); ++i) {
    const MarkerSpec s =
        markerFromJson(mk[i], where + ".markers[" + std::to_string(i) + "]", false);
    // In the part frame; with several sub-parts (box faces, multi-mesh files) the closest one
    // takes it.
    std::size_t best = first;
    float best_d = std::numeric_limits<float>::infinity();
    for (std::size_t k = first; k < model.parts.size(); ++k) {
      const float d = closestSurfacePoint(*model.parts[k].mesh, s.marker.position).distance;
      if (d < best_d) best_d = d, best = k;
    }
    Part& target = model.parts[best];
    target.markers.push_back(
        attachMarker(s, target, s.marker.position, Eigen::Matrix3f::Identity()));
    if (static_cast<int>(target.markers.size()) > kMaxMarkersPerPart)
      throw IoError(s.where, "more than " + std::to_string(kMaxMarkersPerPart) +
                                 " markers on part '" + target.name + "'");
  }
}

void partsFromJson(const Json& pj, const std::string& where, const std::string& base_dir,
                   MeshCache& cache, Model& model) {
  rejectUnknownFields(
      pj,
      {"name", "box", "cylinder", "ellipsoid", "revolve", "extrude", "flat", "tube", "rect", "mesh",
       "scale", "transform", "material", "face_materials", "markers"},
      where);
  std::string kind;
  for (const char* k : kGeometryKeys)
    if (pj.contains(k)) {
      if (!kind.empty())
        throw IoError(where, "has both '" + kind + "' and '" + k + "' (one geometry per part)");
      kind = k;
    }
  if (kind.empty())
    throw IoError(where,
                  "no geometry: expected one of box, cylinder, ellipsoid, revolve, extrude, flat, "
                  "tube, rect, mesh");
  const std::string name = pj.contains("name") ? requireJson<std::string>(pj, "name", where)
                                               : kind + std::to_string(model.parts.size());
  const Eigen::Isometry3d T = pj.contains("transform")
                                  ? transformFromJson(pj["transform"], where + ".transform")
                                  : Eigen::Isometry3d::Identity();
  const bool has_material = pj.contains("material");
  const Material material =
      has_material ? materialFromJson(pj["material"], where + ".material", base_dir) : Material{};
  const std::size_t first = model.parts.size();
  if (pj.contains("face_materials") && kind != "box")
    throw IoError(where, "'face_materials' is only for box parts");
  if (pj.contains("scale") && (kind == "mesh" || pj.contains("face_materials")))
    throw IoError(
        where,
        "'scale' is for primitives (a mesh has its own 'scale'; scale a box through its size)");
  if (kind == "mesh")
    meshParts(pj, where, base_dir, cache, name, T, has_material, material, model);
  else if (kind == "box" && pj.contains("face_materials"))
    boxFaceParts(pj, where, base_dir, name, T, material, model);
  else
    primitivePart(pj, where, kind, name, T, material, model);
  if (pj.contains("markers")) attachPartMarkers(pj, where, first, model);
}

}  // namespace

const ObjectEntry& ObjectSet::find(const std::string& n) const {
  for (const auto& o : objects)
    if (o.name == n) return o;
  std::string names;
  for (const auto& o : objects) names += (names.empty() ? "" : ", ") + o.name;
  throw InvalidArgument("object set '" + name + "': no object '" + n + "' (objects: " + names +
                        ")");
}

std::vector<std::string> ObjectSet::categories() const {
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (const auto& o : objects)
    if (seen.insert(o.category).second) out.push_back(o.category);
  return out;
}

namespace {
ObjectEntry objectFromJsonCached(const Json& oj, const std::string& where_in,
                                 const std::string& base_dir, MeshCache& cache) {
  if (!oj.is_object()) throw IoError(where_in, "object must be a JSON object");
  const std::string oname = requireJson<std::string>(oj, "name", where_in);
  const std::string where = where_in + ": object '" + oname + "'";
  rejectUnknownFields(oj, {"name", "category", "description", "support", "parts", "markers"},
                      where);
  ObjectEntry e;
  e.name = oname;
  if (oname.empty()) throw IoError(where_in, "object name is empty");
  e.category = oj.contains("category") ? requireJson<std::string>(oj, "category", where) : oname;
  if (oj.contains("support")) {
    e.support = requireJson<std::string>(oj, "support", where);
    if (e.support != "none" && e.support != "stand")
      throw IoError(where, "field 'support' = '" + e.support + "': expected \"none\" or \"stand\"");
  }
  if (!oj.contains("parts") || !oj["parts"].is_array() || oj["parts"].empty())
    throw IoError(where, "field 'parts': expected a non-empty array");
  auto model = std::make_shared<Model>();
  model->name = oname;
  for (std::size_t i = 0; i < oj["parts"].size(); ++i)
    partsFromJson(oj["parts"][i], where + " parts[" + std::to_string(i) + "]", base_dir, cache,
                  *model);
  if (oj.contains("markers")) {
    const Json& mk = oj["markers"];
    if (!mk.is_array()) throw IoError(where, "field 'markers': expected an array");
    for (std::size_t i = 0; i < mk.size(); ++i) {
      const MarkerSpec s =
          markerFromJson(mk[i], where + " markers[" + std::to_string(i) + "]", true);
      // Model frame: attach to the named part or to the part whose surface is closest.
      std::size_t best = model->parts.size();
      float best_d = std::numeric_limits<float>::infinity();
      for (std::size_t k = 0; k < model->parts.size(); ++k) {
        const Part& p = model->parts[k];
        if (!s.part.empty() && p.name != s.part && p.name.rfind(s.part + "/", 0) != 0) continue;
        const Eigen::Vector3f q =
            (p.T_part_in_model.inverse() * s.marker.position.cast<double>()).cast<float>();
        const float d = closestSurfacePoint(*p.mesh, q).distance;
        if (d < best_d) best_d = d, best = k;
      }
      if (best == model->parts.size()) throw IoError(s.where, "no part named '" + s.part + "'");
      Part& target = model->parts[best];
      const Eigen::Isometry3d Tinv = target.T_part_in_model.inverse();
      const Eigen::Vector3f q = (Tinv * s.marker.position.cast<double>()).cast<float>();
      target.markers.push_back(attachMarker(s, target, q, Tinv.linear().cast<float>()));
      if (static_cast<int>(target.markers.size()) > kMaxMarkersPerPart)
        throw IoError(s.where, "more than " + std::to_string(kMaxMarkersPerPart) +
                                   " markers on part '" + target.name + "'");
    }
  }
  e.model = model;
  return e;
}
}  // namespace

ObjectEntry objectFromJson(const Json& obj, const std::string& where, const std::string& base_dir) {
  MeshCache cache;
  return objectFromJsonCached(obj, where, base_dir, cache);
}

ObjectSet objectSetFromJson(const Json& doc, const std::string& where,
                            const std::string& base_dir) {
  if (!doc.is_object()) throw IoError(where, "object set must be a JSON object");
  rejectUnknownFields(doc, {"format", "version", "name", "description", "objects"}, where);
  const std::string format = requireJson<std::string>(doc, "format", where);
  if (format != kObjectSetFormatName)
    throw IoError(where,
                  "field 'format' = '" + format + "': expected '" + kObjectSetFormatName + "'");
  const int version = requireJson<int>(doc, "version", where);
  if (version != kObjectSetFormatVersion)
    throw IoError(where, "field 'version' = " + std::to_string(version) +
                             ": this mop reads version " + std::to_string(kObjectSetFormatVersion));
  ObjectSet set;
  set.name = requireJson<std::string>(doc, "name", where);
  set.description = doc.value("description", std::string());
  if (!doc.contains("objects") || !doc["objects"].is_array() || doc["objects"].empty())
    throw IoError(where, "field 'objects': expected a non-empty array");
  MeshCache cache;
  std::set<std::string> names;
  for (std::size_t i = 0; i < doc["objects"].size(); ++i) {
    ObjectEntry e = objectFromJsonCached(
        doc["objects"][i], where + " objects[" + std::to_string(i) + "]", base_dir, cache);
    if (!names.insert(e.name).second)
      throw IoError(where, "duplicate object name '" + e.name + "'");
    set.objects.push_back(std::move(e));
  }
  set.spec = doc;
  return set;
}

ObjectSet loadObjectSet(const std::string& path) {
  const Json doc = readJsonFile(path);
  return objectSetFromJson(doc, path, std::filesystem::path(path).parent_path().string());
}

void writeObjectSet(const std::string& path, const Json& spec) {
  objectSetFromJson(spec, path, std::filesystem::path(path).parent_path().string());
  writeJsonFile(path, spec);
}

}  // namespace mop::sim
