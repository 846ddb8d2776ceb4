#include "mop/sim/object_set.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/sim/mesh_io.hpp"
#include "mop/sim/renderer.hpp"
#include "mop/sim/texture.hpp"

using namespace mop;
using namespace mop::sim;
namespace fs = std::filesystem;

namespace {
void writeText(const std::string& path, const std::string& s) { std::ofstream(path) << s; }

Json minimalSet() {
  return Json::parse(R"({
    "format": "mop-object-set", "version": 1, "name": "t",
    "objects": [
      {"name": "cube", "category": "box",
       "parts": [{"box": {"size": [0.1, 0.1, 0.1]}, "transform": {"translation": [0, 0, 0.05]},
                  "material": {"color": [0.5, 0.5, 0.5]}}]}
    ]})");
}

std::string expectIoError(const Json& doc, const std::string& base = "") {
  try {
    objectSetFromJson(doc, "set.json", base);
  } catch (const IoError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no IoError for " << doc.dump();
  return "";
}
}  // namespace

TEST(ObjectSet, BuildsPrimitivesFaceMaterialsAndMarkers) {
  const Json doc = Json::parse(R"({
    "format": "mop-object-set", "version": 1, "name": "demo", "description": "test",
    "objects": [
      {"name": "box1", "category": "box",
       "parts": [{"name": "body", "box": {"size": [0.1, 0.2, 0.3]}, "transform": {"translation": [0, 0, 0.15]},
                  "material": {"color": "#ff0000"},
                  "face_materials": {"+x": {"color": [0, 1, 0]}, "-z": {"color": [0, 0, 1]}}}],
       "markers": [{"shape": "dot", "position": [0.05, 0, 0.2], "radius": 0.01, "color": [1, 1, 0]}]},
      {"name": "cup", "category": "cup",
       "parts": [{"revolve": {"profile": [[0, 0], [0.04, 0], [0.045, 0.1], [0.042, 0.1], [0.037, 0.004], [0, 0.004]]},
                  "material": {"color": [1, 1, 1], "texture": {"width": 64, "height": 32, "background": [1, 1, 1],
                     "layers": [{"type": "stripes", "colors": [[1, 0, 0], [1, 1, 1]], "count": 4},
                                {"type": "noise", "amplitude": 0.1, "seed": 3},
                                {"type": "text_blocks", "rect": [0.1, 0.3, 0.9, 0.7], "lines": 3, "seed": 1},
                                {"type": "text", "text": "AB", "position": [0.1, 0.9], "height": 0.2}]}},
                  "markers": [{"shape": "dot", "position": [0, 0, 0.004], "color": [1, 0, 0]},
                              {"shape": "tape", "position": [0.0425, 0, 0.05], "length": 0.02, "width": 0.01}]},
                 {"tube": {"path": [[0.044, 0, 0.08], [0.07, 0, 0.06], [0.044, 0, 0.025]], "radius": 0.005}},
                 {"extrude": {"outline": [[0, 0], [0.01, 0], [0.01, 0.01]], "height": 0.01}},
                 {"flat": {"outline": [[0, 0], [0.01, 0], [0.01, 0.01]], "thickness": 0.001}},
                 {"ellipsoid": {"radii": [0.01, 0.02, 0.03]}}, {"cylinder": {"radius": 0.01, "height": 0.02}},
                 {"rect": {"size": [0.01, 0.02]}}]}
    ]})");
  const ObjectSet set = objectSetFromJson(doc, "demo.json");
  ASSERT_EQ(set.objects.size(), 2u);
  EXPECT_EQ(set.categories(), (std::vector<std::string>{"box", "cup"}));
  const Model& box = *set.find("box1").model;
  ASSERT_EQ(box.parts.size(), 6u);                                    // one per face
  EXPECT_TRUE(box.parts[0].material.diffuse.isApprox(Rgb(0, 1, 0)));  // +x
  EXPECT_TRUE(box.parts[2].material.diffuse.isApprox(Rgb(1, 0, 0)));  // +y: default material
  EXPECT_TRUE(box.parts[5].material.diffuse.isApprox(Rgb(0, 0, 1)));  // -z
  // The object-level dot lies on the +x face, in that part's frame, with the face normal.
  ASSERT_EQ(box.parts[0].markers.size(), 1u);
  EXPECT_TRUE(box.parts[0].markers[0].normal.isApprox(Eigen::Vector3f::UnitX()));
  EXPECT_NEAR(box.parts[0].markers[0].position.z(), 0.05f, 1e-6f);  // 0.2 - 0.15 in the part frame
  EXPECT_NEAR(box.bounds().max().z(), 0.3, 1e-6);
  const Model& cup = *set.find("cup").model;
  ASSERT_EQ(cup.parts.size(), 7u);
  ASSERT_EQ(cup.parts[0].markers.size(), 2u);
  EXPECT_TRUE(cup.parts[0].markers[0].normal.isApprox(Eigen::Vector3f::UnitZ(),
                                                      1e-4f));  // inside bottom faces up
  EXPECT_GT(cup.parts[0].markers[1].normal.x(), 0.9f);          // tape on the outer wall
  EXPECT_NEAR(std::abs(cup.parts[0].markers[1].direction.z()), 0.0f,
              1e-4f);  // horizontal by default
  ASSERT_TRUE(cup.parts[0].material.texture);
  EXPECT_EQ(cup.parts[0].material.texture->image.cols, 64);
  EXPECT_THROW(set.find("nothing"), InvalidArgument);
}

TEST(ObjectSet, ProceduralTexturesAreSeeded) {
  const Json spec =
      Json::parse(R"({"width": 64, "height": 64, "layers": [{"type": "noise", "seed": 5},
                                   {"type": "text_blocks", "lines": 4, "seed": 9}]})");
  const auto a = textureFromJson(spec, "t", ""), b = textureFromJson(spec, "t", "");
  EXPECT_EQ(cv::norm(a->image, b->image, cv::NORM_INF), 0);
  Json other = spec;
  other["layers"][0]["seed"] = 6;
  EXPECT_GT(cv::norm(a->image, textureFromJson(other, "t", "")->image, cv::NORM_INF), 0);
}

TEST(ObjectSet, LoadsMeshFilesInSeveralFormats) {
  TempDir dir("mop_sim_mesh");
  const std::string d = dir.path();
  // OBJ + MTL + texture
  cv::imwrite(d + "/tex.png", cv::Mat(8, 8, CV_8UC3, cv::Scalar(0, 255, 0)));
  writeText(d + "/quad.mtl", "newmtl m\nKd 1 0.5 0.25\nmap_Kd tex.png\n");
  writeText(d + "/quad.obj",
            "mtllib quad.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 "
            "1\nusemtl m\n"
            "f 1/1 2/2 3/3\nf 1/1 3/3 4/4\n");
  // OFF tetrahedron
  writeText(d + "/tet.off",
            "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  // ASCII PLY triangle
  writeText(d + "/tri.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty "
            "float z\n"
            "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 "
            "0\n3 0 1 2\n");
  // glTF 2.0 triangle, buffer as a data URI (3 float3 positions + 3 uint16 indices + 2 pad bytes)
  {
    std::vector<unsigned char> bin(3 * 12 + 8, 0);
    const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    std::memcpy(bin.data(), pos, sizeof pos);
    const std::uint16_t idx[3] = {0, 1, 2};
    std::memcpy(bin.data() + 36, idx, sizeof idx);
    static const char* b64 = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string enc;
    for (std::size_t i = 0; i < bin.size(); i += 3) {
      const unsigned v = (bin[i] << 16) | ((i + 1 < bin.size() ? bin[i + 1] : 0) << 8) |
                         (i + 2 < bin.size() ? bin[i + 2] : 0);
      enc += b64[(v >> 18) & 63];
      enc += b64[(v >> 12) & 63];
      enc += i + 1 < bin.size() ? b64[(v >> 6) & 63] : '=';
      enc += i + 2 < bin.size() ? b64[v & 63] : '=';
    }
    writeText(d + "/tri.gltf",
              R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "scene": 0,
      "nodes": [{"mesh": 0}], "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]}],
      "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.4, 0.6, 1.0]}}],
      "buffers": [{"byteLength": 44, "uri": "data:application/octet-stream;base64,)" +
                  enc + R"("}],
      "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                    {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}]})");
  }
  // COLLADA triangle
  writeText(d + "/tri.dae", R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
 <asset><unit meter="1"/><up_axis>Z_UP</up_axis></asset>
 <library_geometries><geometry id="g"><mesh>
  <source id="p"><float_array id="pa" count="9">0 0 0 1 0 0 0 1 0</float_array>
   <technique_common><accessor source="#pa" count="3" stride="3"><param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source>
  <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
  <triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
 </mesh></geometry></library_geometries>
 <library_visual_scenes><visual_scene id="s"><node id="n"><instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
 <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>)");

  const auto obj = loadMeshFile(d + "/quad.obj", Eigen::Vector3f::Constant(0.1f));
  ASSERT_EQ(obj.size(), 1u);
  EXPECT_EQ(obj[0].mesh->triangleCount(), 2u);
  EXPECT_NEAR(obj[0].mesh->bounds().max().x(), 0.1f, 1e-6f);
  EXPECT_TRUE(obj[0].material.diffuse.isApprox(Rgb(1, 0.5f, 0.25f)));
  ASSERT_TRUE(obj[0].material.texture);
  EXPECT_EQ(obj[0].material.texture->image.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 255, 0));
  EXPECT_EQ(loadMeshFile(d + "/tet.off")[0].mesh->triangleCount(), 4u);
  EXPECT_EQ(loadMeshFile(d + "/tri.ply")[0].mesh->triangleCount(), 1u);
  const auto gl = loadMeshFile(d + "/tri.gltf");
  EXPECT_EQ(gl[0].mesh->triangleCount(), 1u);
  EXPECT_NEAR(gl[0].material.diffuse.y(), 0.4f, 1e-3f);
  EXPECT_EQ(loadMeshFile(d + "/tri.dae")[0].mesh->triangleCount(), 1u);

  // Through an object set, relative to the set's directory; OBJ round trip via writeObj.
  Json doc = minimalSet();
  doc["objects"][0]["parts"].push_back(
      Json::parse(R"({"mesh": {"file": "tet.off", "scale": 0.05}})"));
  writeObjectSet(d + "/set.json", doc);
  const ObjectSet set = loadObjectSet(d + "/set.json");
  EXPECT_EQ(set.objects[0].model->parts.size(), 2u);
  writeObj(d + "/out.obj", *set.objects[0].model);
  std::size_t tris = 0;
  for (const auto& p : loadMeshFile(d + "/out.obj")) tris += p.mesh->triangleCount();
  EXPECT_EQ(tris, set.objects[0].model->triangleCount());
}

TEST(ObjectSet, BadInputNamesObjectFileAndField) {
  TempDir dir("mop_sim_bad");
  const std::string d = dir.path();
  {
    Json j = minimalSet();
    j["objects"][0]["parts"][0]["colour"] = 1;
    const std::string m = expectIoError(j);
    EXPECT_NE(m.find("set.json"), std::string::npos) << m;
    EXPECT_NE(m.find("cube"), std::string::npos) << m;
    EXPECT_NE(m.find("'colour'"), std::string::npos) << m;
  }
  {
    Json j = minimalSet();
    j["objects"][0]["parts"][0]["material"]["texture"] = {{"file", "nope.png"}};
    const std::string m = expectIoError(j, d);
    EXPECT_NE(m.find("nope.png"), std::string::npos) << m;
    EXPECT_NE(m.find("cube"), std::string::npos) << m;
  }
  {
    Json j = minimalSet();
    j["objects"][0]["parts"].push_back({{"mesh", {{"file", "missing.obj"}}}});
    const std::string m = expectIoError(j, d);
    EXPECT_NE(m.find("missing.obj"), std::string::npos) << m;
    EXPECT_NE(m.find("cube"), std::string::npos) << m;
  }
  {  // a mesh that exists but references a missing texture
    writeText(d + "/m.mtl", "newmtl m\nmap_Kd gone.png\n");
    writeText(d + "/m.obj",
              "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nusemtl m\nf 1/1 2/1 3/1\n");
    Json j = minimalSet();
    j["objects"][0]["parts"].push_back({{"mesh", {{"file", "m.obj"}}}});
    const std::string m = expectIoError(j, d);
    EXPECT_NE(m.find("gone.png"), std::string::npos) << m;
  }
  {  // a file that is not a mesh
    writeText(d + "/junk.obj", "this is not\x01\x02 a mesh file at all {{{");
    Json j = minimalSet();
    j["objects"][0]["parts"].push_back({{"mesh", {{"file", "junk.ply"}}}});
    writeText(d + "/junk.ply", "ply\nformat ascii 1.0\nelement vertex 3\nend_header\n1 2\n");
    const std::string m = expectIoError(j, d);
    EXPECT_NE(m.find("junk.ply"), std::string::npos) << m;
  }
  {
    Json j = minimalSet();
    j["objects"][0]["parts"][0]["box"]["size"] = {0.1, -0.1, 0.1};
    EXPECT_NE(expectIoError(j).find("size"), std::string::npos);
  }
  {
    Json j = minimalSet();
    j["objects"][0]["parts"][0]["material"]["color"] = {2, 0, 0};
    EXPECT_NE(expectIoError(j).find("color"), std::string::npos);
  }
  {
    Json j = minimalSet();
    j["objects"][0]["markers"] = {{{"shape", "dot"}, {"position", {1.0, 1.0, 1.0}}}};
    EXPECT_NE(expectIoError(j).find("from the surface"), std::string::npos);
  }
  {
    Json j = minimalSet();
    j["version"] = 99;
    EXPECT_NE(expectIoError(j).find("version"), std::string::npos);
  }
  {
    Json j = minimalSet();
    j["objects"].push_back(j["objects"][0]);
    EXPECT_NE(expectIoError(j).find("duplicate"), std::string::npos);
  }
  {
    Json j = minimalSet();
    j["objects"][0]["parts"][0]["material"]["texture"] = {{"layers", {{{"type", "plaid"}}}}};
    EXPECT_NE(expectIoError(j).find("plaid"), std::string::npos);
  }
  EXPECT_THROW(loadObjectSet(d + "/does_not_exist.json"), IoError);
  writeText(d + "/trunc.json", "{\"format\": \"mop-object-set\", \"vers");
  EXPECT_THROW(loadObjectSet(d + "/trunc.json"), IoError);
  // writeObjectSet validates first and leaves nothing behind on failure
  Json bad = minimalSet();
  bad["objects"][0]["parts"][0]["oops"] = true;
  EXPECT_THROW(writeObjectSet(d + "/bad.json", bad), IoError);
  EXPECT_FALSE(fs::exists(d + "/bad.json"));
}

TEST(ObjectSet, PrimitiveScale) {
  Json doc = minimalSet();
  doc["objects"][0]["parts"].push_back(
      Json::parse(R"({"cylinder": {"radius": 0.04, "height": 0.1}, "scale": [1, 0.5, 2]})"));
  const ObjectSet set = objectSetFromJson(doc, "s.json");
  const auto b = set.objects[0].model->parts[1].mesh->bounds();
  EXPECT_NEAR(b.max().x(), 0.04f, 1e-6f);
  EXPECT_NEAR(b.max().y(), 0.02f, 1e-6f);
  EXPECT_NEAR(b.max().z(), 0.2f, 1e-6f);
  doc["objects"][0]["parts"][1]["scale"] = {1, 0, 1};
  EXPECT_NE(expectIoError(doc).find("scale"), std::string::npos);
}
