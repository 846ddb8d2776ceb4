#include "mop/features/registry.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"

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

// createDescriptors: the options file changes the named descriptors only; every problem names
// the file.
TEST(CreateDescriptors, OptionsFileAppliesToTheNamedDescriptors) {
  const DescriptorRegistry r = builtinRegistry();
  const std::vector<DescriptorInstance> plain = createDescriptors(r, {"color", "phog"}, "");
  ASSERT_EQ(plain.size(), 2u);
  EXPECT_EQ(plain[0].options, r.create("color").options);
  EXPECT_EQ(plain[1].options, r.create("phog").options);
  TempDir dir("reg");
  const std::string file = dir.path() + "/o.json";
  writeJsonFile(file, {{"color", {{"bins", 10}}}});
  const std::vector<DescriptorInstance> set = createDescriptors(r, {"color", "phog"}, file);
  EXPECT_EQ(set[0].dim(), 100);  // 10 × 10 bins
  EXPECT_EQ(set[1].options, r.create("phog").options);
  for (const Json& bad : {Json{{"nosuch", Json::object()}}, Json{{"d2", Json::object()}},
                          Json{{"color", 3}}, Json{{"color", {{"bins", 0}}}}, Json::array()}) {
    writeJsonFile(file, bad);
    try {
      createDescriptors(r, {"color", "phog"}, file);
      FAIL() << bad.dump();
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    }
  }
}
