// The table-top scene rig (tabletop.hpp): labels against the rendered object ids and against
// the objects' geometry, physically plausible placement (no interpenetration, resting on the
// table or on a box), what each kind holds, determinism, and the dataset writer.

#include "mop/sim/tabletop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/io/pcd.hpp"
#include "mop/sim/object_set.hpp"

using namespace mop;
using namespace mop::sim;
namespace fs = std::filesystem;

namespace {

//! World-frame footprint of a placed object as a convex polygon (box: rectangle of its bounds;
//! round shapes: the circle through the bounds' half width, 32 points).
std::vector<Eigen::Vector2d> footprint(const PlacedObject& o, const Eigen::AlignedBox3d& b) {
  std::vector<Eigen::Vector2d> f;
  if (o.shape == "box") {
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d c(k == 1 || k == 2 ? b.max().x() : b.min().x(),
                              k >= 2 ? b.max().y() : b.min().y(), 0);
      f.push_back((o.T_model_in_world * c).head<2>());
    }
  } else {
    const double r = b.max().x();
    for (int k = 0; k < 32; ++k)
      f.push_back((o.T_model_in_world *
                   Eigen::Vector3d(r * std::cos(k * M_PI / 16), r * std::sin(k * M_PI / 16), 0))
                      .head<2>());
  }
  return f;
}

//! Separating-axis test for convex polygons: true when their interiors overlap by more than
//! `tolerance` along every edge normal.
bool interpenetrate(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b,
                    double tolerance) {
  for (const auto* poly : {&a, &b})
    for (std::size_t i = 0; i < poly->size(); ++i) {
      const Eigen::Vector2d e = (*poly)[(i + 1) % poly->size()] - (*poly)[i];
      const Eigen::Vector2d n(-e.y(), e.x());
      double amin = 1e9, amax = -1e9, bmin = 1e9, bmax = -1e9;
      for (const auto& p : a)
        amin = std::min(amin, p.dot(n.normalized())), amax = std::max(amax, p.dot(n.normalized()));
      for (const auto& p : b)
        bmin = std::min(bmin, p.dot(n.normalized())), bmax = std::max(bmax, p.dot(n.normalized()));
      if (amax <= bmin + tolerance || bmax <= amin + tolerance) return false;
    }
  return true;
}

struct Checked {
  TableTopSample sample;
  std::vector<Eigen::AlignedBox3d> bounds;  // model frame
};

Checked renderKind(Renderer& renderer, TableTopKind kind, int index, std::uint64_t seed) {
  TableTopRigOptions o;
  o.kind = kind;
  const TableTopRig rig(o);
  const TableTopArrangement a = rig.arrange(index, seed);
  Checked c{rig.render(renderer, a, seed), {}};
  for (const auto& obj : a.objects)
    c.bounds.push_back(objectFromJson(obj.object, "test").model->bounds());
  return c;
}

}  // namespace

TEST(TableTopRig, LabelsMatchRenderedIdsAndGeometryForEveryKind) {
  Renderer renderer;
  for (const char* name : {"boxes", "stacked", "occluded", "cylinders", "mixed", "complex"}) {
    const TableTopKind kind = tableTopKindFromString(name);
    const Checked c = renderKind(renderer, kind, 0, 11);
    const TableTopSample& s = c.sample;
    ASSERT_EQ(s.cloud->width, 640u) << name;
    ASSERT_EQ(s.cloud->height, 480u) << name;
    ASSERT_EQ(s.labels.size(), s.cloud->size());
    ASSERT_FALSE(s.objects.empty()) << name;
    const Eigen::Isometry3d T_cw = s.camera.T_camera_in_world();
    std::size_t table = 0;
    for (int v = 0; v < 480; ++v)
      for (int u = 0; u < 640; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * 640 + u;
        const auto& p = (*s.cloud)[i];
        const std::uint32_t l = s.labels[i];
        const std::int32_t id = s.image.object_id.at<std::int32_t>(v, u);
        if (!std::isfinite(p.z)) {
          EXPECT_EQ(l, 0u);
          continue;
        }
        // Rendered ids: 1 table, 2 floor and wall (cropped: never a valid point), 10 + k objects.
        ASSERT_NE(id, 2) << name << ": the floor and wall are cropped";
        ASSERT_NE(l, 0u) << name << ": a valid point without a label";
        const Eigen::Vector3d w = T_cw * Eigen::Vector3d(p.x, p.y, p.z);
        if (l == 1) {
          EXPECT_EQ(id, 1);
          // On the 3 cm thick table (top or front edge), up to the Kinect's noise.
          EXPECT_TRUE(w.z() > -0.045 && w.z() < 0.015) << name << ": table point at z = " << w.z();
          ++table;
          continue;
        }
        const std::size_t k = (l - 20) / 10;
        ASSERT_EQ(l % 10, 0u);
        ASSERT_LT(k, s.objects.size());
        EXPECT_EQ(id, static_cast<std::int32_t>(10 + k));
        // The point lies on object k: inside its bounds (model frame), up to the depth noise.
        const Eigen::Vector3d m = s.objects[k].T_model_in_world.inverse() * w;
        EXPECT_LT(c.bounds[k].exteriorDistance(m), 0.03) << name << " object " << k;
      }
    EXPECT_GT(table, 30000u) << name;
    std::size_t visible = 0;
    for (const auto& o : s.objects) visible += o.points > 300;
    EXPECT_GE(visible,
              s.objects.size() -
                  (kind == TableTopKind::Occluded || kind == TableTopKind::Complex ? 1 : 0))
        << name << ": objects must be in view";
  }
}

TEST(TableTopRig, PlacementIsPhysicallyPlausibleAndKindsHoldWhatTheySay) {
  std::map<std::string, int> stacked, touching, round, boxes, occluded;
  for (int index = 0; index < 12; ++index)
    for (const char* name : {"boxes", "stacked", "occluded", "cylinders", "mixed", "complex"}) {
      TableTopRigOptions o;
      o.kind = tableTopKindFromString(name);
      const TableTopArrangement a = TableTopRig(o).arrange(index, 5);
      std::vector<PlacedObject> placed;
      std::vector<Eigen::AlignedBox3d> bounds;
      for (const auto& obj : a.objects) {
        PlacedObject p;
        p.shape = obj.object["category"];
        p.T_model_in_world = obj.T_model_in_world;
        p.on_top_of = obj.on_top_of;
        placed.push_back(p);
        bounds.push_back(objectFromJson(obj.object, "test").model->bounds());
        stacked[name] += obj.on_top_of >= 0;
        touching[name] += obj.touching >= 0;
        round[name] += p.shape != "box";
        boxes[name] += p.shape == "box";
      }
      for (std::size_t i = 0; i < placed.size(); ++i) {
        const double base = (placed[i].T_model_in_world * bounds[i].min()).z();
        const Eigen::Matrix3d R = placed[i].T_model_in_world.linear();
        EXPECT_NEAR(R(2, 2), 1.0, 1e-9) << "upright";
        if (placed[i].on_top_of < 0) {
          EXPECT_NEAR(base, 0.0, 1e-9) << name << ": rests on the table";
        } else {
          const std::size_t j = static_cast<std::size_t>(placed[i].on_top_of);
          EXPECT_EQ(placed[j].shape, "box");
          EXPECT_NEAR(base, (placed[j].T_model_in_world * bounds[j].max()).z(), 1e-9)
              << name << ": rests on its box";
          for (const auto& p : footprint(placed[i], bounds[i])) {
            const Eigen::Vector3d q =
                placed[j].T_model_in_world.inverse() * Eigen::Vector3d(p.x(), p.y(), 0);
            EXPECT_TRUE(bounds[j].min().x() - 1e-4 <= q.x() &&
                        q.x() <= bounds[j].max().x() + 1e-4 &&
                        bounds[j].min().y() - 1e-4 <= q.y() && q.y() <= bounds[j].max().y() + 1e-4)
                << name << ": overhangs its support";
          }
        }
        for (std::size_t j = 0; j < i; ++j) {
          const bool same_level =
              (placed[i].on_top_of < 0) == (placed[j].on_top_of < 0) &&
              (placed[i].on_top_of < 0 || placed[i].on_top_of == placed[j].on_top_of);
          if (same_level) {
            EXPECT_FALSE(interpenetrate(footprint(placed[i], bounds[i]),
                                        footprint(placed[j], bounds[j]), 1e-3))
                << name << " scene " << index << ": objects " << i << " and " << j
                << " interpenetrate";
          }
        }
      }
    }
  EXPECT_EQ(round["boxes"], 0);
  EXPECT_EQ(boxes["cylinders"], 0);
  EXPECT_GE(stacked["stacked"], 12);
  EXPECT_GE(touching["mixed"], 12);
  EXPECT_GE(touching["complex"], 24);
  EXPECT_EQ(stacked["boxes"] + touching["boxes"] + stacked["cylinders"], 0);
}

TEST(TableTopRig, SameSeedSameSceneAndBadOptions) {
  Renderer renderer;
  TableTopRigOptions o;
  o.kind = TableTopKind::Mixed;
  const TableTopRig rig(o);
  const TableTopSample a = rig.render(renderer, 3, 8), b = rig.render(renderer, 3, 8),
                       c = rig.render(renderer, 4, 8);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.toJson(), b.toJson());
  EXPECT_NE(a.labels, c.labels);
  EXPECT_THROW(tableTopKindFromString("shelves"), InvalidArgument);
  o.camera_distance_min_m = 0.1;
  EXPECT_THROW(TableTopRig{o}, InvalidArgument);
}

TEST(TableTopRig, DatasetHoldsLabelledPcdsAndItsDescription) {
  TempDir tmp("mop_tabletop");
  TableTopRigOptions o;
  o.kind = TableTopKind::Stacked;
  const Json doc = writeTableTopDataset(tmp.path(), o, 2, 4);
  EXPECT_EQ(doc["format"], "mop-tabletop-dataset");
  for (const char* f : {"stacked0.pcd", "stacked1.pcd", "dataset.json"})
    EXPECT_TRUE(fs::exists(tmp.path() + "/" + f)) << f;
  const io::LabelledCloud c = io::readPcd(tmp.path() + "/stacked1.pcd");
  ASSERT_TRUE(c.hasLabels());
  EXPECT_EQ(c.cloud->width, 640u);
  EXPECT_EQ(c.cloud->height, 480u);
  std::set<std::uint32_t> labels(c.labels.begin(), c.labels.end());
  EXPECT_TRUE(labels.count(0) && labels.count(1) && labels.count(20));
  EXPECT_EQ(Json::parse(readTextFile(tmp.path() + "/dataset.json"))["scenes"][1]["file"],
            "stacked1.pcd");
}
