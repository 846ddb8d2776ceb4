// The dissertation's in-hand object sets (sec. 3.2.5, 3.2.6, 3.5.2, 3.6.2) as built-in presets:
// the properties the dissertation states are checked on the preset data itself.

#include "mop/sim/inhand_presets.hpp"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/sim/object_set.hpp"

using namespace mop;
using namespace mop::sim;

namespace {

std::string colorKey(const Json& c) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f,%.3f,%.3f", c[0].get<double>(), c[1].get<double>(),
                c[2].get<double>());
  return buf;
}

// Marker in the model frame: (position, normal, colour).
struct MarkerInfo {
  Eigen::Vector3f p, n;
  Eigen::Vector3f color;
};

std::vector<MarkerInfo> modelMarkers(const Model& m) {
  std::vector<MarkerInfo> out;
  for (const Part& part : m.parts)
    for (const Marker& mk : part.markers) {
      const Eigen::Isometry3f T = part.T_part_in_model.cast<float>();
      out.push_back({T * mk.position, T.linear() * mk.normal, mk.color});
    }
  return out;
}

// Outside markers look away from the cup axis; inside ones look towards it or up off the floor.
bool isInside(const MarkerInfo& m) {
  const Eigen::Vector2f radial(m.p.x(), m.p.y());
  if (m.n.z() > 0.9f) return true;  // inner floor (the outer floor faces down)
  return radial.norm() > 1e-6f && Eigen::Vector2f(m.n.x(), m.n.y()).dot(radial.normalized()) < 0;
}

std::string markerSetKey(const std::vector<MarkerInfo>& ms) {
  std::multiset<std::string> keys;
  for (const auto& m : ms) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%.3f,%.3f,%.3f|%.2f,%.2f,%.2f|%.2f,%.2f,%.2f", m.p.x(), m.p.y(),
                  m.p.z(), m.n.x(), m.n.y(), m.n.z(), m.color.x(), m.color.y(), m.color.z());
    keys.insert(buf);
  }
  std::string s;
  for (const auto& k : keys) s += k + ";";
  return s;
}

double triangleArea(const Mesh& m) {
  double a = 0;
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const Eigen::Vector3f &p0 = m.positions[m.indices[t]], &p1 = m.positions[m.indices[t + 1]],
                          &p2 = m.positions[m.indices[t + 2]];
    a += 0.5 * (p1 - p0).cross(p2 - p0).norm();
  }
  return a;
}

}  // namespace

TEST(InHandPresets, AllBuildAndRoundTrip) {
  const std::map<std::string, std::size_t> counts = {
      {"boxes24", 24}, {"cups-dots", 6}, {"brown-cups", 6}, {"teaboxes", 4}, {"office8", 8}};
  ASSERT_EQ(inHandPresetNames().size(), counts.size());
  TempDir dir;
  for (const auto& name : inHandPresetNames()) {
    SCOPED_TRACE(name);
    const ObjectSet set = loadInHandPreset(name);
    EXPECT_EQ(set.name, name);
    EXPECT_EQ(set.objects.size(), counts.at(name));
    std::set<std::string> names;
    for (const auto& o : set.objects) {
      EXPECT_TRUE(names.insert(o.name).second) << "duplicate " << o.name;
      // Every object fits the iCub's hand and rests on z = 0.
      const Eigen::AlignedBox3d b = o.model->bounds();
      EXPECT_LT(b.sizes().maxCoeff(), 0.15) << o.name;
      EXPECT_NEAR(b.min().z(), 0.0, 2e-3) << o.name;
    }
    // Objects are classes of their own (recognition of individual objects, ch. 3).
    EXPECT_EQ(set.categories().size(), set.objects.size());
    // Written as a mop-object-set file and loaded back: the same objects and parts.
    const std::string path = dir.path() + "/" + name + ".json";
    writeObjectSet(path, inHandPresetJson(name));
    const ObjectSet back = loadObjectSet(path);
    ASSERT_EQ(back.objects.size(), set.objects.size());
    for (std::size_t i = 0; i < set.objects.size(); ++i) {
      EXPECT_EQ(back.objects[i].name, set.objects[i].name);
      EXPECT_EQ(back.objects[i].model->parts.size(), set.objects[i].model->parts.size());
      EXPECT_EQ(back.objects[i].model->triangleCount(), set.objects[i].model->triangleCount());
    }
  }
  EXPECT_THROW(inHandPresetJson("boxes25"), InvalidArgument);
  EXPECT_FALSE(isInHandPreset("mpi-ipa"));
}

TEST(InHandPresets, Boxes24SidesAreAmbiguousCombinationsAreNot) {
  const Json doc = inHandPresetJson("boxes24");
  const char* faces[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  const std::string white = colorKey(doc["objects"][0]["parts"][0]["material"]["color"]);
  // A side as seen by the camera: its shape (which axis; the three face shapes differ) and colour.
  const Json size = doc["objects"][0]["parts"][0]["box"]["size"];
  const std::set<double> dims = {size[0].get<double>(), size[1].get<double>(),
                                 size[2].get<double>()};
  EXPECT_EQ(dims.size(), 3u) << "face shapes must differ so the axis of a side is visible";
  std::map<std::string, std::set<std::string>> boxes_with_side;  // "axis|colour" → boxes
  std::set<std::multiset<std::string>> combos;
  std::map<std::string, std::set<std::string>> colours_of;  // box → colours
  for (const Json& o : doc["objects"]) {
    const std::string name = o["name"];
    const Json& part = o["parts"][0];
    EXPECT_EQ(part["box"]["size"], size) << name << ": all boxes have the same form";
    std::multiset<std::string> combo;
    for (int f = 0; f < 6; ++f) {
      const std::string c = colorKey(part["face_materials"][faces[f]]["color"]);
      const std::string side = std::string(1, faces[f][1]) + "|" + c;
      boxes_with_side[side].insert(name);
      combo.insert(side);
      colours_of[name].insert(c);
    }
    EXPECT_TRUE(combos.insert(combo).second) << name << " has the same sides as another box";
  }
  EXPECT_EQ(combos.size(), 24u);
  // Every side appears on other boxes too: no single side identifies a box.
  for (const auto& [side, boxes] : boxes_with_side) EXPECT_GE(boxes.size(), 2u) << "side " << side;
  // Single-colour boxes and the all-white box.
  for (const char* n : {"box_yellow", "box_red", "box_blue", "box_w"}) {
    ASSERT_TRUE(colours_of.count(n)) << n;
    EXPECT_EQ(colours_of[n].size(), 1u) << n;
  }
  EXPECT_EQ(*colours_of["box_w"].begin(), white);
  // The other 20 have three differently coloured sides and white otherwise.
  int three = 0;
  for (const auto& [name, cs] : colours_of)
    if (cs.size() == 4 && cs.count(white)) ++three;
  EXPECT_EQ(three, 20);
}

TEST(InHandPresets, CupsDotsDifferOnlyInside) {
  const ObjectSet set = loadInHandPreset("cups-dots");
  const Json doc = inHandPresetJson("cups-dots");
  std::map<std::string, std::string> outside, inside;
  int inside_only = 0;
  for (std::size_t i = 0; i < set.objects.size(); ++i) {
    const auto& o = set.objects[i];
    // All six are the same white mug; only the dots differ.
    Json parts = doc["objects"][i]["parts"];
    EXPECT_EQ(parts, doc["objects"][0]["parts"]) << o.name;
    const auto ms = modelMarkers(*o.model);
    ASSERT_FALSE(ms.empty()) << o.name;
    std::vector<MarkerInfo> out, in;
    for (const auto& m : ms) {
      const bool blue =
          m.color.z() > 0.5f && m.color.x()<0.3f, red = m.color.x()> 0.5f && m.color.z() < 0.3f;
      EXPECT_TRUE(blue || red) << o.name << ": dots are blue or red";
      (isInside(m) ? in : out).push_back(m);
    }
    outside[o.name] = markerSetKey(out);
    inside[o.name] = markerSetKey(in);
    if (out.empty()) ++inside_only;
  }
  // Some cups look the same from outside and differ only inside (Fig. 41).
  int pairs = 0;
  for (const auto& [a, oa] : outside)
    for (const auto& [b, ob] : outside)
      if (a < b && oa == ob && inside[a] != inside[b]) ++pairs;
  EXPECT_GE(pairs, 2);
  EXPECT_GE(inside_only, 1);
  std::set<std::string> all;
  for (const auto& [n, o] : outside) EXPECT_TRUE(all.insert(o + "#" + inside[n]).second) << n;
}

TEST(InHandPresets, BrownCupsIdenticalButForOneMarker) {
  const ObjectSet set = loadInHandPreset("brown-cups");
  const Json doc = inHandPresetJson("brown-cups");
  int unmarked = 0, rim = 0, side = 0, floor = 0;
  std::set<std::string> side_colours, floor_colours;
  for (std::size_t i = 0; i < set.objects.size(); ++i) {
    const auto& o = set.objects[i];
    EXPECT_EQ(doc["objects"][i]["parts"], doc["objects"][0]["parts"])
        << o.name << ": identical cups";
    const auto ms = modelMarkers(*o.model);
    if (ms.empty()) {
      ++unmarked;
      continue;
    }
    // One place: all tape pieces of a cup lie within 2 cm of each other.
    for (const auto& a : ms)
      for (const auto& b : ms) EXPECT_LT((a.p - b.p).norm(), 0.02f) << o.name;
    const double h = o.model->bounds().max().z();
    const MarkerInfo& m = ms[0];
    char c[32];
    std::snprintf(c, sizeof c, "%.2f,%.2f,%.2f", m.color.x(), m.color.y(), m.color.z());
    if (m.p.z() > h - 0.01) {
      ++rim;
    } else if (isInside(m) && m.p.z() < 0.01) {
      ++floor;
      floor_colours.insert(c);
    } else {
      EXPECT_FALSE(isInside(m)) << o.name;
      ++side;
      side_colours.insert(c);
    }
  }
  EXPECT_EQ(unmarked, 1);
  EXPECT_EQ(rim, 1);
  EXPECT_EQ(side, 2);
  EXPECT_EQ(floor, 2);
  EXPECT_EQ(side_colours.size(), 2u) << "side markers in two colours";
  EXPECT_EQ(floor_colours.size(), 2u) << "inside-bottom markers in two colours";
}

TEST(InHandPresets, TeaboxesSameFormDifferentIllustrations) {
  const Json doc = inHandPresetJson("teaboxes");
  const ObjectSet set = loadInHandPreset("teaboxes");
  ASSERT_EQ(doc["objects"].size(), 4u);
  std::set<std::string> fronts, sides;
  int rotated = 0;
  const Json size0 = doc["objects"][0]["parts"][0]["box"]["size"];
  for (std::size_t i = 0; i < 4; ++i) {
    const Json& part = doc["objects"][i]["parts"][0];
    EXPECT_EQ(part["box"]["size"], size0) << "same form";
    fronts.insert(part["face_materials"]["+y"]["texture"].dump());
    sides.insert(part["face_materials"]["+x"]["texture"].dump());
    const Json rot = part["transform"]["rotation_deg"];
    if (std::abs(rot[2].get<double>()) == 90.0) ++rotated;
    // Same brand: every face texture uses the same background.
    EXPECT_EQ(part["face_materials"]["+y"]["texture"]["background"],
              doc["objects"][0]["parts"][0]["face_materials"]["+y"]["texture"]["background"]);
    // Rotated boxes turn a small side (x extent 6.5 cm) to where the others have their front.
    const Eigen::Vector3d ext = set.objects[i].model->bounds().sizes();
    if (std::abs(rot[2].get<double>()) == 90.0) {
      EXPECT_NEAR(ext.x(), size0[1].get<double>(), 1e-3);
    } else {
      EXPECT_NEAR(ext.x(), size0[0].get<double>(), 1e-3);
    }
  }
  EXPECT_EQ(fronts.size(), 4u) << "different illustrations";
  EXPECT_EQ(sides.size(), 4u);
  EXPECT_EQ(rotated, 2);
}

TEST(InHandPresets, Office8SubgroupsShareColours) {
  const ObjectSet set = loadInHandPreset("office8");
  const Json doc = inHandPresetJson("office8");
  ASSERT_EQ(set.objects.size(), 8u);
  // Area-weighted mean albedo of each object; its nearest other object in colour belongs to the
  // same subgroup, and every subgroup has two members.
  std::vector<Eigen::Vector3d> mean;
  std::vector<std::string> group;
  std::map<std::string, int> group_size;
  for (std::size_t i = 0; i < set.objects.size(); ++i) {
    Eigen::Vector3d acc = Eigen::Vector3d::Zero();
    double area = 0;
    for (const Part& p : set.objects[i].model->parts) {
      const double a = triangleArea(*p.mesh);
      acc += a * p.material.diffuse.cast<double>();
      area += a;
    }
    mean.push_back(acc / area);
    const std::string d = doc["objects"][i]["description"];
    group.push_back(d.substr(d.rfind(' ') + 1));
    ++group_size[group.back()];
  }
  EXPECT_EQ(group_size.size(), 4u);
  for (const auto& [g, n] : group_size) EXPECT_EQ(n, 2) << g;
  for (std::size_t i = 0; i < mean.size(); ++i) {
    std::size_t best = i;
    double bd = 1e9;
    for (std::size_t j = 0; j < mean.size(); ++j)
      if (j != i && (mean[j] - mean[i]).norm() < bd) bd = (mean[j] - mean[i]).norm(), best = j;
    EXPECT_EQ(group[best], group[i])
        << set.objects[i].name << " nearest " << set.objects[best].name;
  }
}
