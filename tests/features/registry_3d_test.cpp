#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mop/core/error.hpp"
#include "mop/features/registry.hpp"
#include "mop/features/synthetic_view.hpp"

using namespace mop;
using namespace mop::features;

TEST(Registry3d, Knows3dDescriptorsWithTable2Dims) {
  const auto r = builtinRegistry();
  const std::vector<std::tuple<std::string, int, bool>> expected = {{"d2", 64, false},
                                                                    {"shape_index", 50, false},
                                                                    {"sc3d", 165, true},
                                                                    {"depth_buffer", 256, false}};
  for (const auto& [name, dim, bow] : expected) {
    ASSERT_TRUE(r.contains(name)) << name;
    const auto d = r.create(name);
    EXPECT_EQ(d.name, name);
    EXPECT_EQ(d.dim(), dim) << name;
    EXPECT_EQ(d.isBagOfWords(), bow) << name;
    EXPECT_EQ(d.modality, Modality::k3D);
    EXPECT_EQ(r.create(name, d.options).options, d.options);  // options round-trip
  }
  // 3D names come after the 2D ones, in Table 2 order.
  const auto names = r.names();
  const auto pos = [&](const std::string& n) { return std::find(names.begin(), names.end(), n); };
  EXPECT_LT(pos("d2"), pos("shape_index"));
  EXPECT_LT(pos("shape_index"), pos("sc3d"));
  EXPECT_LT(pos("sc3d"), pos("depth_buffer"));
}

TEST(Registry3d, OptionsFromJsonAreCheckedAndApplied) {
  const auto r = builtinRegistry();
  EXPECT_EQ(r.create("d2", {{"bins", 32}}).dim(), 32);
  EXPECT_EQ(r.create("sc3d", {{"elevation_bins", 5}, {"radial_bins", 6}}).dim(), 30);
  EXPECT_EQ(r.create("depth_buffer", {{"window", 8}}).dim(), 64);
  EXPECT_THROW(r.create("d2", {{"pairs", 3}}), InvalidArgument);
  EXPECT_THROW(r.create("shape_index", {{"radius", "wide"}}), InvalidArgument);
  EXPECT_THROW(r.create("sc3d", {{"keypoint_step", 7}}), InvalidArgument);
  try {
    r.create("depth_buffer", {{"image_size", 3}});
    ADD_FAILURE();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("image_size"), std::string::npos) << e.what();
  }
}

TEST(Registry3d, RegisteredDescriptorsComputeFiniteVectors) {
  const auto r = builtinRegistry();
  const ObjectView v = renderSyntheticView(householdObjectViewOptions(9));
  for (const char* name : {"d2", "shape_index", "depth_buffer"}) {
    const auto d = r.create(name);
    const auto f = d.global->compute(v);
    ASSERT_EQ(static_cast<int>(f.size()), d.dim()) << name;
    for (float x : f) ASSERT_TRUE(std::isfinite(x)) << name;
  }
  const cv::Mat l = r.create("sc3d").local->computeLocal(v);
  EXPECT_GT(l.rows, 0);
  EXPECT_TRUE(cv::checkRange(l));
}
