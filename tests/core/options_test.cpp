// mop/core/options.hpp: options structs that describe their own fields.

#include "mop/core/options.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "demo_options.hpp"
#include "mop/core/error.hpp"

namespace {

using Demo = mop::test::DemoOptions;
using mop::test::Shape;

TEST(Options, FieldsAreListedOnceInOrderWithTheirFlags) {
  const std::vector<mop::options::Field> f = mop::options::fieldsOf<Demo>();
  ASSERT_EQ(f.size(), 7u);
  EXPECT_EQ(f[0].flag, "-n,--views");
  EXPECT_EQ(f[0].name(), "views");
  EXPECT_EQ(f[0].longFlag(), "--views");
  EXPECT_EQ(f[0].help, "views per object");
  EXPECT_TRUE(f[0].hasRange());
  EXPECT_DOUBLE_EQ(f[0].min, 1);
  EXPECT_DOUBLE_EQ(f[0].max, 3600);
  EXPECT_FALSE(f[2].hasRange());
  EXPECT_EQ(f[3].choices, (std::vector<std::string>{"box", "sim"}));
  EXPECT_DOUBLE_EQ(f[5].min, 100);
  EXPECT_FALSE(std::isfinite(f[5].max));
  EXPECT_EQ(mop::options::fieldNamed<Demo>("scale").flag, "--scale");
  EXPECT_THROW(mop::options::fieldNamed<Demo>("not-described"), std::logic_error);
}

TEST(Options, CheckFieldsNamesTheFlagOfTheFirstFieldOutOfRange) {
  Demo d;
  EXPECT_NO_THROW(mop::options::checkFields(d));  // the defaults are in range
  d.views = 0;
  try {
    mop::options::checkFields(d);
    FAIL() << "views = 0 passed";
  } catch (const mop::InvalidArgument& e) {
    EXPECT_EQ(std::string(e.what()), "--views = 0: must be in [1, 3600]");
  }
  d.views = 3600;
  d.samples = 99;
  EXPECT_THROW(mop::options::checkFields(d), mop::InvalidArgument);
  d.samples = 100;
  d.world = "moon";
  try {
    mop::options::checkFields(d);
    FAIL() << "world = moon passed";
  } catch (const mop::InvalidArgument& e) {
    EXPECT_EQ(std::string(e.what()), "--world = moon: must be one of box, sim");
  }
}

TEST(Options, CommandLineGivesTheFlagsBack) {
  Demo d;
  d.views = 4;
  d.scale = 0.1;
  EXPECT_EQ(mop::options::commandLine(d),
            (std::vector<std::string>{"--views", "4", "--scale", "0.10000000000000001", "--world",
                                      "box", "--shape", "cylinder", "--samples", "200"}));
  d.mono = true;
  const auto args = mop::options::commandLine(d);
  EXPECT_NE(std::find(args.begin(), args.end(), "--mono"), args.end());
}

TEST(Options, ListsAndIncreasingIntegers) {
  EXPECT_EQ(mop::options::splitList("a,b,,c"), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_TRUE(mop::options::splitList("").empty());
  EXPECT_EQ(mop::options::parseIncreasingInts("1,3,6", "--curve"), (std::vector<int>{1, 3, 6}));
  EXPECT_TRUE(mop::options::parseIncreasingInts("", "--curve").empty());
  for (const char* bad : {"3,2", "x", "0", "1,1", ",", "2x"}) {
    try {
      mop::options::parseIncreasingInts(bad, "--curve");
      ADD_FAILURE() << bad << " passed";
    } catch (const mop::InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find("--curve"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
