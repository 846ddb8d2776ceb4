#include "mop/sim/household.hpp"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "mop/core/error.hpp"
#include "mop/sim/object_set.hpp"

using namespace mop;
using namespace mop::sim;

TEST(Household, Table1InstanceCounts) {
  const auto cats = mpiIpaCategories();
  ASSERT_EQ(cats.size(), 18u);
  const std::map<std::string, int> table1 = {
      {"Books", 11},        {"Bottles", 10}, {"Binders", 10}, {"Cans", 10},
      {"Coffee pots", 10},  {"Cups", 14},    {"Plates", 10},  {"Dish liquids", 9},
      {"Drink cartons", 9}, {"Forks", 9},    {"Knives", 10},  {"Pens", 11},
      {"Perforators", 4},   {"Phones", 3},   {"Scissors", 5}, {"Screens", 10},
      {"Spoons", 10},       {"Mice", 8}};
  int total = 0;
  for (const auto& c : cats) {
    ASSERT_TRUE(table1.count(c.label)) << c.label;
    EXPECT_EQ(c.count, table1.at(c.label)) << c.label;
    total += c.count;
    EXPECT_EQ(c.on_stand, c.name == "forks" || c.name == "knives" || c.name == "spoons" ||
                              c.name == "scissors");
  }
  EXPECT_EQ(total, 163);
  const Json doc = mpiIpaObjectSet(0, 1);
  EXPECT_EQ(doc["objects"].size(), 163u);
  EXPECT_EQ(mpiIpaObjectSet(2, 1)["objects"].size(), 36u);  // every class has >= 3
}

TEST(Household, EveryInstanceBuildsAndClassesVary) {
  const ObjectSet set = objectSetFromJson(mpiIpaObjectSet(0, 7), "mpi-ipa");
  ASSERT_EQ(set.objects.size(), 163u);
  std::map<std::string, std::vector<const ObjectEntry*>> by;
  for (const auto& o : set.objects) by[o.category].push_back(&o);
  for (const auto& [cat, objs] : by) {
    std::set<std::string> colours;
    double min_h = 1e9, max_h = 0;
    for (const ObjectEntry* o : objs) {
      const auto b = o->model->bounds();
      ASSERT_FALSE(b.isEmpty()) << o->name;
      EXPECT_LT(b.sizes().maxCoeff(), 0.7) << o->name;  // fits the turntable scene
      EXPECT_GT(b.sizes().maxCoeff(), 0.05) << o->name;
      min_h = std::min(min_h, b.sizes().maxCoeff());
      max_h = std::max(max_h, b.sizes().maxCoeff());
      const Rgb c = o->model->parts[0].material.diffuse;
      colours.insert(std::to_string(int(c[0] * 20)) + "," + std::to_string(int(c[1] * 20)) + "," +
                     std::to_string(int(c[2] * 20)));
    }
    // Proportions vary within a class and no class has a single colour.
    EXPECT_GT(max_h / min_h, 1.05) << cat;
    EXPECT_GE(colours.size(), std::min<std::size_t>(objs.size(), 3)) << cat;
  }
}

TEST(Household, ConfusablePairsOverlapInSize) {
  auto heights = [](const std::string& cat, int n) {
    std::vector<double> h;
    for (int i = 0; i < n; ++i) {
      const ObjectEntry e = objectFromJson(householdObject(cat, i, 3), cat);
      h.push_back(e.model->bounds().sizes().z());
    }
    return std::make_pair(*std::min_element(h.begin(), h.end()),
                          *std::max_element(h.begin(), h.end()));
  };
  auto overlap = [](std::pair<double, double> a, std::pair<double, double> b) {
    return std::min(a.second, b.second) > std::max(a.first, b.first);
  };
  EXPECT_TRUE(overlap(heights("cans", 10), heights("drink_cartons", 9)));
  EXPECT_TRUE(overlap(heights("bottles", 10), heights("dish_liquids", 9)));
  EXPECT_TRUE(overlap(heights("drink_cartons", 9), heights("books", 11)));
}

TEST(Household, SeededDraws) {
  EXPECT_EQ(householdObject("cups", 3, 11), householdObject("cups", 3, 11));
  EXPECT_NE(householdObject("cups", 3, 11), householdObject("cups", 3, 12));
  EXPECT_NE(householdObject("cups", 3, 11), householdObject("cups", 4, 11));
  EXPECT_EQ(householdObject("cups", 3, 11)["name"], "cups_04");
  // Capping instances does not change the instances that remain.
  EXPECT_EQ(mpiIpaObjectSet(2, 5)["objects"][0], mpiIpaObjectSet(0, 5)["objects"][0]);
  EXPECT_THROW(householdObject("teapots", 0, 1), InvalidArgument);
  EXPECT_THROW(householdObject("cups", -1, 1), InvalidArgument);
}
