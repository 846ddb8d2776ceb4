// splitAtFootprintNecks on constructed voxel bins (table frame, 1 cm grid): two boxes of
// different sizes in contact (an L-shaped footprint with a deep notch on each side of the
// contact) and shapes that must stay whole. The neck cut is tested on a rendered scene of two
// touching cylinders (sim_scene_test.cpp).

#include "mop/scene/footprint_split.hpp"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "mop/core/error.hpp"

using namespace mop;
using namespace mop::scene;

namespace {

struct Bins {
  std::vector<Eigen::Vector3f> c;
  std::vector<int> truth;
  void add(float x, float y, float z, int object) {
    c.emplace_back(x, y, z);
    truth.push_back(object);
  }
  //! A box's visible top face and front face sampled every cm (x0..x1, y0..y1, height h).
  void box(float x0, float x1, float y0, float y1, float h, int object) {
    for (float x = x0; x <= x1 + 1e-4f; x += 0.01f)
      for (float y = y0; y <= y1 + 1e-4f; y += 0.01f) add(x, y, h, object);
    for (float x = x0; x <= x1 + 1e-4f; x += 0.01f)
      for (float z = 0.01f; z < h; z += 0.01f) add(x, y0, z, object);
  }
  //! A disc's top sampled on a 5 mm grid through the origin (so a contact at x = 0 is sampled).
  void disc(float cx, float cy, float r, float h, int object) {
    for (int i = -40; i <= 40; ++i)
      for (int j = -40; j <= 40; ++j) {
        const float x = 0.005f * i, y = 0.005f * j;
        if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r) add(x, y, h, object);
      }
  }
};

//! True when ≥ 98 % of every object's bins carry one label (the bins on the contact line may
//! go either way) and different objects have different majority labels.
bool separated(const std::vector<int>& labels, const std::vector<int>& truth) {
  std::map<int, std::map<int, int>> of;
  for (std::size_t i = 0; i < labels.size(); ++i) ++of[truth[i]][labels[i]];
  std::set<int> used;
  for (const auto& [object, counts] : of) {
    int total = 0, best = 0, label = -1;
    for (const auto& [l, n] : counts) {
      total += n;
      if (n > best) best = n, label = l;
    }
    if (best < 0.98 * total || used.count(label)) return false;
    used.insert(label);
  }
  return true;
}

}  // namespace

TEST(FootprintSplit, BoxesOfTwoSizesInContactAreCut) {
  Bins b;
  b.box(-0.12f, 0.0f, -0.04f, 0.04f, 0.10f, 0);  // 12 × 8 cm
  b.box(0.01f, 0.09f, -0.12f, 0.12f, 0.08f, 1);  // 8 × 24 cm, against it
  const std::vector<int> one(b.c.size(), 0);
  FootprintSplitOptions o;
  o.enabled = true;
  EXPECT_TRUE(separated(splitAtFootprintNecks(b.c, one, o), b.truth));
}

TEST(FootprintSplit, ConvexShapesStayWhole) {
  FootprintSplitOptions o;
  o.enabled = true;
  o.neck_ratio = 0.5;
  for (int shape = 0; shape < 3; ++shape) {
    Bins b;
    if (shape == 0) b.box(-0.15f, 0.15f, -0.1f, 0.1f, 0.1f, 0);   // a large box
    if (shape == 1) b.disc(0, 0, 0.1f, 0.06f, 0);                 // a bowl's rim and inside
    if (shape == 2) b.box(-0.03f, 0.03f, -0.2f, 0.2f, 0.05f, 0);  // a long thin box
    const std::vector<int> labels(b.c.size(), 3);
    EXPECT_EQ(splitAtFootprintNecks(b.c, labels, o), labels) << "shape " << shape;
  }
}

TEST(FootprintSplit, BadInput) {
  FootprintSplitOptions o;
  o.max_solidity = 0;
  EXPECT_THROW(o.validate(), InvalidArgument);
  o = {};
  o.neck_ratio = 1.5;
  try {
    o.validate();
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("FootprintSplitOptions.neck_ratio"), std::string::npos);
  }
  EXPECT_THROW(splitAtFootprintNecks({Eigen::Vector3f::Zero()}, {}, FootprintSplitOptions{}),
               InvalidArgument);
  EXPECT_TRUE(splitAtFootprintNecks({}, {}, FootprintSplitOptions{}).empty());
  o = {};
  o.neck_min_concave = -0.1;
  EXPECT_THROW(o.validate(), InvalidArgument);
  o = {};
  o.neck_max_part_concave = 0;
  EXPECT_THROW(o.validate(), InvalidArgument);
  // The concavity test of the neck cut needs a normal per bin.
  o = {};
  o.neck_ratio = 0.5;
  o.neck_min_concave = 0.5;
  try {
    splitAtFootprintNecks({Eigen::Vector3f::Zero()}, {0}, o);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("normal"), std::string::npos) << e.what();
  }
}
