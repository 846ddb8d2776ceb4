#include "mop/scene/table_top.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "mop/core/error.hpp"
#include "mop/core/rng.hpp"
#include "mop/scene/table_top_parameters.hpp"

using namespace mop;
using namespace mop::scene;

namespace {

// A constructed scene: a 1 m × 1 m table sampled every 5 mm and three 10 cm boxes standing on
// it (sides and top sampled every 5 mm), seen by a camera 1 m away looking down at 35°.
// Known answer: the object points above the default min_height belong to their box.
struct ConstructedScene {
  CloudXYZRGBA cloud;
  std::vector<int> box_of_point;  // -1 table, else box index; -2 box point below min_height
  Eigen::Isometry3d T_table_in_camera;
};

ConstructedScene makeScene(int boxes = 3, bool with_table = true, double noise = 0.0003) {
  ConstructedScene s;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  // camera looks along +z; table normal points back towards the camera and up (−y).
  T.linear() = Eigen::AngleAxisd(-(M_PI / 2 + 0.6), Eigen::Vector3d::UnitX()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.05, 0.3, 1.0);
  s.T_table_in_camera = T;
  Rng rng(42);
  auto add = [&](const Eigen::Vector3d& q, int label) {
    const Eigen::Vector3d p =
        T * q + noise * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
    PointXYZRGBA pt;
    pt.x = static_cast<float>(p.x());
    pt.y = static_cast<float>(p.y());
    pt.z = static_cast<float>(p.z());
    pt.r = pt.g = pt.b = 128;
    pt.a = 255;
    s.cloud.push_back(pt);
    s.box_of_point.push_back(label);
  };
  const double step = 0.005;
  if (with_table)
    for (double x = -0.5; x <= 0.5; x += step)
      for (double y = -0.5; y <= 0.5; y += step) add({x, y, 0.0}, -1);
  const std::vector<Eigen::Vector3d> centres = {{-0.3, 0.0, 0}, {0.05, 0.25, 0}, {0.3, -0.2, 0}};
  const double a = 0.1;  // box edge [m]
  for (int k = 0; k < boxes; ++k) {
    const Eigen::Vector3d c = centres[k];
    auto label = [&](double z) { return z > RegionOfInterest().min_height ? k : -2; };
    for (double u = step / 2; u < a; u += step)
      for (double z = step / 2; z < a; z += step) {  // four sides
        add({c.x() - a / 2 + u, c.y() - a / 2, z}, label(z));
        add({c.x() - a / 2 + u, c.y() + a / 2, z}, label(z));
        add({c.x() - a / 2, c.y() - a / 2 + u, z}, label(z));
        add({c.x() + a / 2, c.y() - a / 2 + u, z}, label(z));
      }
    for (double u = step / 2; u < a; u += step)
      for (double v = step / 2; v < a; v += step) add({c.x() - a / 2 + u, c.y() - a / 2 + v, a}, k);
  }
  s.cloud.width = static_cast<std::uint32_t>(s.cloud.size());
  s.cloud.height = 1;
  s.cloud.is_dense = true;
  return s;
}

std::set<int> truthOf(const ConstructedScene& s, int box) {
  std::set<int> out;
  for (std::size_t i = 0; i < s.box_of_point.size(); ++i)
    if (s.box_of_point[i] == box) out.insert(static_cast<int>(i));
  return out;
}

}  // namespace

TEST(TableTop, PlanePlusThreeBoxesGivesThreeExactClusters) {
  const ConstructedScene s = makeScene();
  const TableTopScene r = segmentTableTop(s.cloud);
  ASSERT_TRUE(r.plane.found) << r.plane.message;
  // Plane normal = table z axis (up, towards the camera).
  const Eigen::Vector3d n_true = s.T_table_in_camera.linear().col(2);
  EXPECT_GT(r.plane.coefficients.head<3>().dot(n_true), std::cos(0.5 * M_PI / 180));
  EXPECT_NEAR(r.plane.signedDistance(s.T_table_in_camera.translation()), 0.0, 0.001);
  ASSERT_EQ(r.candidates.size(), 3u) << r.message;
  EXPECT_TRUE(r.message.empty());
  std::set<int> matched;
  for (const SceneCandidate& c : r.candidates) {
    const int box = s.box_of_point[c.indices.front()];
    ASSERT_GE(box, 0);
    EXPECT_TRUE(matched.insert(box).second);
    const std::set<int> got(c.indices.begin(), c.indices.end());
    EXPECT_EQ(got, truthOf(s, box)) << "box " << box;
    // Box bounds in table coordinates: 10 cm cube above min_height (the lowest sample row
    // kept lies within one 5 mm sampling step of it).
    EXPECT_NEAR(c.box_in_table.min().z(), RegionOfInterest().min_height, 0.005 + 0.001);
    EXPECT_NEAR(c.box_in_table.max().z(), 0.1, 0.002);
    EXPECT_TRUE(c.image_box.empty());  // unorganized cloud
  }
}

TEST(TableTop, SameSeedSameResult) {
  const ConstructedScene s = makeScene();
  TableTopOptions o;
  o.plane.seed = 99;
  const TableTopScene a = segmentTableTop(s.cloud, o), b = segmentTableTop(s.cloud, o);
  EXPECT_EQ(a.plane.coefficients, b.plane.coefficients);
  ASSERT_EQ(a.candidates.size(), b.candidates.size());
  for (std::size_t i = 0; i < a.candidates.size(); ++i)
    EXPECT_EQ(a.candidates[i].indices, b.candidates[i].indices);
}

TEST(TableTop, NoValidPoints) {
  CloudXYZRGBA cloud(16, 8);
  for (auto& p : cloud.points) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
  const TableTopScene r = segmentTableTop(cloud);
  EXPECT_TRUE(r.candidates.empty());
  EXPECT_FALSE(r.plane.found);
  EXPECT_NE(r.message.find("no valid points"), std::string::npos) << r.message;
  EXPECT_NE(segmentTableTop(CloudXYZRGBA()).message.find("no valid points"), std::string::npos);
}

TEST(TableTop, NoPlaneInUniformNoise) {
  CloudXYZRGBA cloud;
  Rng rng(1);
  for (int i = 0; i < 20000; ++i) {
    PointXYZRGBA p;
    p.x = static_cast<float>(rng.uniform(-0.5, 0.5));
    p.y = static_cast<float>(rng.uniform(-0.5, 0.5));
    p.z = static_cast<float>(rng.uniform(0.5, 1.5));
    cloud.push_back(p);
  }
  const TableTopScene r = segmentTableTop(cloud);
  EXPECT_FALSE(r.plane.found);
  EXPECT_TRUE(r.candidates.empty());
  EXPECT_NE(r.message.find("no supporting plane"), std::string::npos) << r.message;
}

TEST(TableTop, EverythingOnThePlane) {
  const ConstructedScene s = makeScene(0);
  const TableTopScene r = segmentTableTop(s.cloud);
  EXPECT_TRUE(r.plane.found);
  EXPECT_TRUE(r.candidates.empty());
  EXPECT_NE(r.message.find("everything lies on the plane"), std::string::npos) << r.message;
}

TEST(TableTop, EmptyRegionOfInterest) {
  const ConstructedScene s = makeScene();
  TableTopOptions o;
  o.roi.size_x = o.roi.size_y = 0.05;  // a 5 cm square between the boxes
  o.roi.center = Eigen::Vector2d(-0.1, -0.3);
  const TableTopScene r = segmentTableTop(s.cloud, o);
  EXPECT_TRUE(r.candidates.empty());
  EXPECT_GT(r.above_table_points, 0u);
  EXPECT_NE(r.message.find("region of interest is empty"), std::string::npos) << r.message;
}

TEST(TableTop, RegionOfInterestKeepsOnlyBoxesInside) {
  const ConstructedScene s = makeScene();
  TableTopOptions o;
  o.roi.size_x = 0.4;  // |x| <= 0.2 around the centroid of the table: only the middle box
  o.roi.size_y = 2.0;
  const TableTopScene r = segmentTableTop(s.cloud, o);
  ASSERT_EQ(r.candidates.size(), 1u) << r.message;
  EXPECT_EQ(s.box_of_point[r.candidates[0].indices.front()], 1);
}

TEST(TableTop, SmallClustersDropped) {
  const ConstructedScene s = makeScene();
  TableTopOptions o;
  o.min_cluster_points = 100000;
  const TableTopScene r = segmentTableTop(s.cloud, o);
  EXPECT_TRUE(r.candidates.empty());
  EXPECT_EQ(r.dropped_clusters, 3u);
  EXPECT_NE(r.message.find("fewer than 100000 points"), std::string::npos) << r.message;
}

TEST(TableTop, OptionsValidateNamesTheField) {
  TableTopOptions o;
  o.roi.max_height = 0.0;
  try {
    segmentTableTop(CloudXYZRGBA(), o);
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("RegionOfInterest.max_height"), std::string::npos);
  }
  o = {};
  o.plane.distance_threshold = 0;
  EXPECT_THROW(o.validate(), InvalidArgument);
}

namespace {
// Samples the visible faces (four sides and top) of an axis-aligned box [lo, hi] in table
// coordinates every `step` metres, mapped into the camera frame by T.
void addBox(CloudXYZRGBA& cloud, std::vector<int>& truth, int id, const Eigen::Vector3d& lo,
            const Eigen::Vector3d& hi, const Eigen::Isometry3d& T, double step = 0.005) {
  auto add = [&](double x, double y, double z) {
    const Eigen::Vector3d p = T * Eigen::Vector3d(x, y, z);
    PointXYZRGBA pt;
    pt.x = static_cast<float>(p.x());
    pt.y = static_cast<float>(p.y());
    pt.z = static_cast<float>(p.z());
    cloud.push_back(pt);
    truth.push_back(z > RegionOfInterest().min_height ? id : -2);
  };
  for (double u = lo.x() + step / 2; u < hi.x(); u += step)
    for (double z = lo.z() + step / 2; z < hi.z(); z += step) {
      add(u, lo.y(), z);
      add(u, hi.y(), z);
    }
  for (double u = lo.y() + step / 2; u < hi.y(); u += step)
    for (double z = lo.z() + step / 2; z < hi.z(); z += step) {
      add(lo.x(), u, z);
      add(hi.x(), u, z);
    }
  for (double u = lo.x() + step / 2; u < hi.x(); u += step)
    for (double v = lo.y() + step / 2; v < hi.y(); v += step) add(u, v, hi.z());
}

Eigen::Isometry3d tableInCamera() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(-(M_PI / 2 + 0.6), Eigen::Vector3d::UnitX()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.05, 0.3, 1.0);
  return T;
}

void addTable(CloudXYZRGBA& cloud, std::vector<int>& truth, const Eigen::Isometry3d& T) {
  for (double x = -0.5; x <= 0.5; x += 0.005)
    for (double y = -0.5; y <= 0.5; y += 0.005) {
      const Eigen::Vector3d p = T * Eigen::Vector3d(x, y, 0);
      PointXYZRGBA pt;
      pt.x = static_cast<float>(p.x());
      pt.y = static_cast<float>(p.y());
      pt.z = static_cast<float>(p.z());
      cloud.push_back(pt);
      truth.push_back(-1);
    }
}

}  // namespace

TEST(TableTopConvexMerge, LargeBoxSplitByMeanShiftIsJoined) {
  // A 40 × 30 × 12 cm box: a 4 cm flat kernel leaves several modes on its faces; the fragments
  // meet at convex edges or flat seams, so the convex merge joins them into one candidate.
  CloudXYZRGBA cloud;
  std::vector<int> truth;
  const Eigen::Isometry3d T = tableInCamera();
  addTable(cloud, truth, T);
  addBox(cloud, truth, 0, {-0.2, -0.15, 0}, {0.2, 0.15, 0.12}, T);
  TableTopOptions o = TableTopOptions::dissertation();
  o.mean_shift.bandwidth = 0.04;
  o.mean_shift.seed_spacing = 0.01;
  const TableTopScene plain = segmentTableTop(cloud, o);
  EXPECT_GT(plain.clusters, 1u);  // the dissertation's pipeline over-segments here
  o.convex_merge.enabled = true;
  const TableTopScene merged = segmentTableTop(cloud, o);
  ASSERT_EQ(merged.candidates.size(), 1u) << merged.message;
  std::size_t expected = 0;
  for (int t : truth) expected += t == 0;
  EXPECT_EQ(merged.candidates[0].indices.size(), expected);
}

TEST(TableTopConvexMerge, OptionsValidate) {
  ConvexMergeOptions o;
  o.flat_tolerance_deg = 95;
  EXPECT_THROW(o.validate(), InvalidArgument);
  EXPECT_THROW(
      mergeConvexFragments({Eigen::Vector3f::Zero()}, {}, {0}, Eigen::Vector3f::Zero(), {}),
      InvalidArgument);
  EXPECT_TRUE(mergeConvexFragments({}, {}, {}, Eigen::Vector3f::Zero(), {}).empty());
}

namespace {

// Best IoU of `id`'s points (truth) with any candidate, and the candidate index.
std::pair<double, int> bestIou(const TableTopScene& s, const std::vector<int>& truth, int id) {
  std::size_t n_truth = 0;
  for (int t : truth) n_truth += t == id;
  double best = 0;
  int arg = -1;
  for (std::size_t k = 0; k < s.candidates.size(); ++k) {
    std::size_t inter = 0;
    for (int i : s.candidates[k].indices) inter += truth[i] == id;
    const double iou = static_cast<double>(inter) /
                       static_cast<double>(n_truth + s.candidates[k].indices.size() - inter);
    if (iou > best) {
      best = iou;
      arg = static_cast<int>(k);
    }
  }
  return {best, arg};
}

}  // namespace

TEST(TableTopSupportSplit, BoxStandingOnABoxBecomesItsOwnCandidate) {
  // A 12 cm cube standing in the middle of a 36 × 36 × 10 cm box. Mean shift (8 cm) cuts this
  // densely sampled scene into many modes; the convex merge joins them again, the cube with
  // the box (their crease looks flat to normals blurred over 2.5 cm). The visible top face of
  // the lower box (a horizontal ring at 10 cm) is a support and the cube rises above it inside
  // its hull, so the support split gives two candidates, each its own box.
  CloudXYZRGBA cloud;
  std::vector<int> truth;
  const Eigen::Isometry3d T = tableInCamera();
  addTable(cloud, truth, T);
  addBox(cloud, truth, 0, {-0.18, -0.18, 0}, {0.18, 0.18, 0.10}, T);
  addBox(cloud, truth, 1, {-0.06, -0.06, 0.10}, {0.06, 0.06, 0.22}, T);
  TableTopOptions o = TableTopOptions::dissertation();
  o.convex_merge.enabled = true;
  const TableTopScene merged = segmentTableTop(cloud, o);
  EXPECT_LT(bestIou(merged, truth, 1).first, 0.5);  // without the split: one candidate for both
  o.support_split.enabled = true;                   // = the --cues preset
  const TableTopScene split = segmentTableTop(cloud, o);
  ASSERT_EQ(split.candidates.size(), 2u) << split.message;
  const auto lower = bestIou(split, truth, 0), upper = bestIou(split, truth, 1);
  EXPECT_GT(lower.first, 0.95);
  EXPECT_GT(upper.first, 0.95);
  EXPECT_NE(lower.second, upper.second);
  // The lower object keeps nothing higher than the face plus the clearance.
  EXPECT_LE(split.candidates[lower.second].box_in_table.max().z(),
            0.10 + SupportSplitOptions().clearance + 0.002);
}

TEST(TableTopSupportSplit, TallBoxBesideALowBoxIsNotCut) {
  // A 10 × 10 × 25 cm box touching a 20 × 20 × 5 cm box (beside it, not on it) and a single
  // box: the low box's top face is a horizontal patch, but the tall box's upper part lies
  // outside its hull, so nothing is split: the support split leaves the convex merge's
  // clusters as they are.
  CloudXYZRGBA cloud;
  std::vector<int> truth;
  const Eigen::Isometry3d T = tableInCamera();
  addTable(cloud, truth, T);
  addBox(cloud, truth, 0, {-0.20, -0.10, 0}, {0.0, 0.10, 0.05}, T);
  addBox(cloud, truth, 1, {0.0, -0.05, 0}, {0.10, 0.05, 0.25}, T);
  addBox(cloud, truth, 2, {0.25, 0.2, 0}, {0.40, 0.35, 0.12}, T);
  TableTopOptions o = TableTopOptions::dissertation();
  o.convex_merge.enabled = true;
  const TableTopScene plain = segmentTableTop(cloud, o);
  o.support_split.enabled = true;
  const TableTopScene split = segmentTableTop(cloud, o);
  ASSERT_EQ(split.candidates.size(), plain.candidates.size());
  for (std::size_t k = 0; k < plain.candidates.size(); ++k)
    EXPECT_EQ(split.candidates[k].indices, plain.candidates[k].indices) << k;
  EXPECT_GT(bestIou(split, truth, 2).first, 0.95);
}

TEST(TableTopSupportSplit, BadInput) {
  SupportSplitOptions o;
  o.min_face_bins = 2;
  EXPECT_THROW(o.validate(), InvalidArgument);
  o = {};
  o.horizontal_tolerance_deg = 90;
  EXPECT_THROW(o.validate(), InvalidArgument);
  o = {};
  o.clearance = std::numeric_limits<double>::quiet_NaN();
  try {
    o.validate();
    ADD_FAILURE() << "no throw";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("SupportSplitOptions.clearance"), std::string::npos);
  }
  TableTopOptions t;
  t.support_split.min_inside_fraction = 0;
  EXPECT_THROW(segmentTableTop(CloudXYZRGBA(), t), InvalidArgument);
  // Per-bin inputs of different sizes; no bins at all.
  const std::vector<Eigen::Vector3f> one{Eigen::Vector3f::Zero()};
  EXPECT_THROW(splitAtSupportFaces(one, {}, {1.f}, {0}, {}), InvalidArgument);
  EXPECT_THROW(splitAtSupportFaces(one, one, {1.f}, {0, 1}, {}), InvalidArgument);
  EXPECT_TRUE(splitAtSupportFaces({}, {}, {}, {}, {}).empty());
  // A single bin is left alone (label renumbered from 0).
  EXPECT_EQ(splitAtSupportFaces(one, one, {1.f}, {5}, {}), std::vector<int>{0});
}

namespace {

// Bins (5 mm apart, weight 10) on a bowl in table coordinates: a hemisphere of radius R
// (bottom at the table, rim at z = R). The inside is seen over the rim where y > y_in (the back
// wall and the bottom; normals towards the centre), the outside where y < y_out (the front
// wall; normals away from the centre): between them the rim gives no depth.
struct Bins {
  std::vector<Eigen::Vector3f> c, n;
  std::vector<float> w;
  std::vector<int> label;
  void add(const Eigen::Vector3f& p, const Eigen::Vector3f& nrm, int l) {
    c.push_back(p);
    n.push_back(nrm.normalized());
    w.push_back(10.f);
    label.push_back(l);
  }
};

void addBowl(Bins& b, const Eigen::Vector3f& centre, float R, int inside, int outside,
             float y_in = -0.01f, float y_out = -0.035f, float outside_top = 1.f) {
  const Eigen::Vector3f o = centre + Eigen::Vector3f(0, 0, R);  // sphere centre at rim height
  const int steps = static_cast<int>(std::lround(R / 0.005f));
  for (int i = -steps; i <= steps; ++i)
    for (int j = -steps; j <= steps; ++j) {
      const float x = 0.005f * static_cast<float>(i), y = 0.005f * static_cast<float>(j);
      const float r2 = x * x + y * y;
      if (r2 > R * R) continue;
      const float depth = std::sqrt(R * R - r2);  // below the rim plane
      const Eigen::Vector3f p = o + Eigen::Vector3f(x, y, -depth);
      if (y > y_in) b.add(p, o - p, inside);                            // inner surface, concave
      if (y < y_out && p.z() <= outside_top) b.add(p, p - o, outside);  // outer surface, convex
    }
}

// The outside of an upright box [lo, hi] (four walls and the top), normals outwards.
void addBoxBins(Bins& b, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, int l) {
  for (float z = lo.z() + 0.005f; z < hi.z(); z += 0.01f) {
    for (float x = lo.x(); x <= hi.x(); x += 0.01f) {
      b.add({x, lo.y(), z}, {0, -1, 0}, l);
      b.add({x, hi.y(), z}, {0, 1, 0}, l);
    }
    for (float y = lo.y() + 0.01f; y < hi.y(); y += 0.01f) {
      b.add({lo.x(), y, z}, {-1, 0, 0}, l);
      b.add({hi.x(), y, z}, {1, 0, 0}, l);
    }
  }
  for (float x = lo.x(); x <= hi.x(); x += 0.01f)
    for (float y = lo.y(); y <= hi.y(); y += 0.01f) b.add({x, y, hi.z()}, {0, 0, 1}, l);
}

}  // namespace

// New label of every old label (fails when an old label was cut in two).
std::map<int, int> labelMap(const std::vector<int>& before, const std::vector<int>& after) {
  std::map<int, std::set<int>> m;
  for (std::size_t i = 0; i < before.size(); ++i) m[before[i]].insert(after[i]);
  std::map<int, int> out;
  for (const auto& [l, s] : m) {
    EXPECT_EQ(s.size(), 1u) << "label " << l << " was cut";
    out[l] = *s.begin();
  }
  return out;
}

TEST(ContainerMerge, BowlInsideAndOutsideBecomeOneCluster) {
  // Known answer: the two surfaces of a 16 cm bowl (labels 0, 1; 2.5 cm gap between them) are
  // one object; a box of the same height 3 cm beside it (label 2) and a second box touching
  // that one (label 3) stay apart: neither is concave.
  Bins b;
  addBowl(b, {0, 0, 0}, 0.08f, 0, 1);
  addBoxBins(b, {0.11f, -0.05f, 0}, {0.21f, 0.05f, 0.08f}, 2);
  addBoxBins(b, {0.22f, -0.05f, 0}, {0.32f, 0.05f, 0.08f}, 3);
  ContainerMergeOptions o;
  o.enabled = true;
  o.min_points = 0;
  auto m = labelMap(b.label, mergeContainerParts(b.c, b.n, b.w, b.label, o));
  EXPECT_EQ(m[0], m[1]);
  EXPECT_NE(m[0], m[2]);
  EXPECT_NE(m[2], m[3]);
  // A gap wider than the bridge radius, or an outside that does not reach the inside's height
  // (no common rim: a concave surface behind a lower object), keeps them apart.
  Bins far;
  addBowl(far, {0, 0, 0}, 0.08f, 0, 1, 0.02f, -0.03f);
  for (auto& p : far.c)
    if (p.y() < -0.029f) p.y() -= 0.03f;  // move the outside 3 cm further away
  m = labelMap(far.label, mergeContainerParts(far.c, far.n, far.w, far.label, o));
  EXPECT_NE(m[0], m[1]);
  Bins low;
  addBowl(low, {0, 0, 0}, 0.08f, 0, 1, -0.01f, -0.035f, 0.04f);
  m = labelMap(low.label, mergeContainerParts(low.c, low.n, low.w, low.label, o));
  EXPECT_NE(m[0], m[1]);
}

TEST(ContainerMerge, BadInput) {
  ContainerMergeOptions o;
  o.bridge_radius = 0;
  try {
    o.validate();
    ADD_FAILURE() << "no throw";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("ContainerMergeOptions.bridge_radius"), std::string::npos);
  }
  o = {};
  o.min_concave_fraction = 1.5;
  EXPECT_THROW(o.validate(), InvalidArgument);
  TableTopOptions t;
  t.container_merge.flat_tolerance_deg = -1;
  EXPECT_THROW(segmentTableTop(CloudXYZRGBA(), t), InvalidArgument);
  const std::vector<Eigen::Vector3f> one{Eigen::Vector3f::Zero()};
  EXPECT_THROW(mergeContainerParts(one, {}, {1.f}, {0}, {}), InvalidArgument);
  EXPECT_THROW(mergeContainerParts(one, one, {1.f, 2.f}, {0}, {}), InvalidArgument);
  EXPECT_TRUE(mergeContainerParts({}, {}, {}, {}, {}).empty());
}

// The key/value options of the Python module and the ROS node are TableTopOptions' own field
// descriptions (the flags of `mop scene`): every name is a flag with '_' for '-', each value set
// is the value read back, and plain/cues act as applyPlainAndCues.
TEST(TableTopParameters, AreTheDescribedFieldsByName) {
  std::vector<std::string> flag_names;
  for (const options::Field& f : options::fieldsOf<TableTopOptions>()) {
    std::string n = f.name();
    std::replace(n.begin(), n.end(), '-', '_');
    flag_names.push_back(n);
  }
  const TableTopOptions defaults;
  std::vector<std::string> names;
  for (const auto& p : tableTopParameters()) names.push_back(p.name);
  ASSERT_EQ(names.size(), flag_names.size() + 2);
  EXPECT_TRUE(std::equal(flag_names.begin(), flag_names.end(), names.begin()));
  EXPECT_EQ(names[names.size() - 2], "plain");
  EXPECT_EQ(names.back(), "cues");

  for (const auto& p : tableTopParameters()) {
    if (p.name == "plain" || p.name == "cues") continue;
    TableTopValue changed;
    switch (p.type) {
      case TableTopParameter::Type::kBool:
        changed = !std::get<bool>(p.get(defaults));
        break;
      case TableTopParameter::Type::kInt:
        changed = std::get<std::int64_t>(p.get(defaults)) + 7;
        break;
      case TableTopParameter::Type::kDouble:
        changed = std::get<double>(p.get(defaults)) * 0.5 + 0.001;
        break;
      case TableTopParameter::Type::kString:
        changed =
            std::string(std::get<std::string>(p.get(defaults)) == "flat" ? "gaussian" : "flat");
        break;
    }
    TableTopOptions o;
    try {
      o = tableTopOptionsFrom({{p.name, changed}});
    } catch (const InvalidArgument&) {
      continue;  // the changed value is outside the field's range (validate()); covered below
    }
    EXPECT_EQ(p.get(o), changed) << p.name;
    for (const auto& q : tableTopParameters()) {
      if (q.name == p.name || q.name == "cues") continue;
      EXPECT_EQ(q.get(o), q.get(defaults)) << q.name;
    }
  }
  EXPECT_EQ(toJson(tableTopOptionsFrom({{"plain", true}})),
            toJson(TableTopOptions::dissertation()));
  const TableTopOptions plain_cues =
      tableTopOptionsFrom({{"plain", true}, {"cues", true}, {"bandwidth", 0.07}});
  EXPECT_DOUBLE_EQ(plain_cues.mean_shift.bandwidth, 0.07);
  EXPECT_TRUE(plain_cues.convex_merge.enabled && plain_cues.support_split.enabled &&
              plain_cues.container_merge.enabled);
  EXPECT_FALSE(plain_cues.footprint_split.enabled);
  EXPECT_EQ(plain_cues.convex_merge.color_edge,
            TableTopOptions::dissertation().convex_merge.color_edge);
  for (const auto& [name, bad] : std::vector<std::pair<std::string, TableTopValue>>{
           {"kernel", std::string("box")}, {"min_points", std::int64_t{-1}}}) {
    try {
      tableTopOptionsFrom({{name, bad}});
      ADD_FAILURE() << name << " accepted";
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
}
