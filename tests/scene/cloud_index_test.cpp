// The fixed-radius neighbour lists of the cluster refinements (src/scene/cloud_index.hpp)
// against a brute-force search over every pair.
#include "../../src/scene/cloud_index.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "mop/core/rng.hpp"

using namespace mop;

namespace {
std::vector<Eigen::Vector3f> randomPoints(std::size_t n, std::uint64_t seed, float extent) {
  Rng rng(seed);
  std::vector<Eigen::Vector3f> p(n);
  for (auto& q : p)
    q = Eigen::Vector3f(static_cast<float>(rng.uniform(-extent, extent)),
                        static_cast<float>(rng.uniform(-extent, extent)),
                        static_cast<float>(rng.uniform(0.5, 0.5 + extent)));
  return p;
}
}  // namespace

TEST(Neighbours, EqualBruteForceRadiusSearch) {
  for (const double radius : {0.018, 0.025, 0.04}) {
    const auto p = randomPoints(1500, 5, 0.2f);
    for (const bool self : {false, true}) {
      const scene::detail::Neighbours nb(p, radius, self);
      ASSERT_EQ(nb.size(), p.size());
      const float r2 = static_cast<float>(radius * radius);
      std::size_t total = 0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        std::vector<std::uint32_t> want;
        for (std::size_t j = 0; j < p.size(); ++j)
          if ((self || j != i) && (p[i] - p[j]).squaredNorm() < r2)
            want.push_back(static_cast<std::uint32_t>(j));
        const auto got = nb[i];
        ASSERT_EQ(std::vector<std::uint32_t>(got.begin(), got.end()), want) << "point " << i;
        total += want.size();
      }
      EXPECT_GT(total, p.size());  // the test is not vacuous
    }
  }
}

TEST(Neighbours, NegativeCoordinatesAndEmptyInput) {
  const scene::detail::Neighbours none(std::vector<Eigen::Vector3f>{}, 0.02, true);
  EXPECT_EQ(none.size(), 0u);
  // Points straddling cell boundaries at negative coordinates.
  const std::vector<Eigen::Vector3f> p = {
      {-0.001f, 0, 0}, {0.001f, 0, 0}, {-0.0199f, 0, 0}, {-0.0395f, 0, 0}};
  const scene::detail::Neighbours nb(p, 0.02, false);
  EXPECT_EQ(std::vector<std::uint32_t>(nb[0].begin(), nb[0].end()),
            (std::vector<std::uint32_t>{1, 2}));
  EXPECT_EQ(std::vector<std::uint32_t>(nb[2].begin(), nb[2].end()),
            (std::vector<std::uint32_t>{0, 3}));
  EXPECT_EQ(std::vector<std::uint32_t>(nb[3].begin(), nb[3].end()),
            (std::vector<std::uint32_t>{2}));
}

TEST(Neighbours, SelectedPointsGetTheFullListsTheOthersNone) {
  const auto p = randomPoints(1200, 9, 0.15f);
  std::vector<char> only(p.size(), 0);
  for (std::size_t i = 0; i < p.size(); i += 7) only[i] = 1;
  for (std::size_t i = 300; i < 340; ++i) only[i] = 1;  // a run of selected points
  for (const bool self : {false, true}) {
    const scene::detail::Neighbours all(p, 0.04, self), some(p, 0.04, self, &only);
    ASSERT_EQ(some.size(), p.size());
    std::size_t listed = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const auto a = all[i], s = some[i];
      if (only[i]) {
        EXPECT_EQ(std::vector<std::uint32_t>(s.begin(), s.end()),
                  std::vector<std::uint32_t>(a.begin(), a.end()))
            << "point " << i;
        listed += s.size();
      } else {
        EXPECT_EQ(s.size(), 0u) << "point " << i;
      }
    }
    EXPECT_GT(listed, 200u);
  }
}

TEST(Neighbours, FilteredFromALargerRadiusEqualTheDirectLists) {
  const auto p = randomPoints(1500, 11, 0.2f);
  const scene::detail::Neighbours wide(p, 0.025, true);
  for (const double radius : {0.025, 0.018, 0.01})
    for (const bool self : {false, true}) {
      const scene::detail::Neighbours direct(p, radius, self), filtered(wide, p, radius, self);
      ASSERT_EQ(filtered.size(), p.size());
      std::size_t total = 0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        ASSERT_EQ(std::vector<std::uint32_t>(filtered[i].begin(), filtered[i].end()),
                  std::vector<std::uint32_t>(direct[i].begin(), direct[i].end()))
            << "point " << i << ", radius " << radius;
        total += direct[i].size();
      }
      EXPECT_GT(total, self ? p.size() : 0u);
    }
}
