#include <gtest/gtest.h>

#include <algorithm>

#include "mop/core/error.hpp"
#include "mop/features/registry.hpp"

using namespace mop;
using namespace mop::features;

TEST(Registry, Knows2dDescriptorsWithTable2Dims) {
  const auto r = builtinRegistry();
  const std::vector<std::pair<std::string, int>> expected = {
      {"surf", 64}, {"phog", 150}, {"selfsim", 91}, {"color", 225}};
  for (const auto& [name, dim] : expected) {
    ASSERT_TRUE(r.contains(name)) << name;
    const auto d = r.create(name);
    EXPECT_EQ(d.name, name);
    EXPECT_EQ(d.dim(), dim) << name;
    EXPECT_EQ(d.modality, Modality::k2D);
    // The recorded options recreate the same descriptor.
    EXPECT_EQ(r.create(name, d.options).options, d.options);
  }
}

TEST(Registry, UnknownNamesAndOptionsAreClearErrors) {
  const auto r = builtinRegistry();
  try {
    r.create("sift");
    ADD_FAILURE();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("'sift'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("color"), std::string::npos);
  }
  try {
    r.create("color", {{"binz", 3}});
    ADD_FAILURE();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("color.binz"), std::string::npos) << e.what();
  }
  EXPECT_THROW(r.create("color", {{"bins", "many"}}), InvalidArgument);
  EXPECT_THROW(r.create("color", {{"bins", 0}}), InvalidArgument);
  EXPECT_EQ(r.create("color", {{"bins", 10}}).dim(), 100);
  DescriptorRegistry mine;
  mine.add("x", [](const Json&) { return DescriptorInstance{}; });
  EXPECT_THROW(mine.add("x", [](const Json&) { return DescriptorInstance{}; }), InvalidArgument);
  EXPECT_THROW(mine.create("x"), InvalidArgument);  // inconsistent instance
}
