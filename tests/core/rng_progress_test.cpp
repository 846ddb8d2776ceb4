#include <gtest/gtest.h>

#include <cstdio>
#include <set>
#include <string>

#include "mop/core/progress.hpp"
#include "mop/core/rng.hpp"

using namespace mop;

TEST(Rng, SameSeedSameSequenceDerivedStreamsDiffer) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const double x = a.uniform();
    EXPECT_EQ(x, b.uniform());
    EXPECT_GE(x, 0.0);
    EXPECT_LT(x, 1.0);
  }
  EXPECT_NE(Rng(42).uniform(), c.uniform());
  std::set<std::uint64_t> seeds;
  for (int s = 0; s < 1000; ++s) seeds.insert(deriveSeed(1, s));
  EXPECT_EQ(seeds.size(), 1000u);
  EXPECT_EQ(deriveSeed(5, 9), deriveSeed(5, 9));
}

// Published FNV-1a 64-bit test vectors (Fowler, Noll, Vo: draft-eastlake-fnv, the reference
// implementation's test suite): the hash must not depend on the standard library.
TEST(Rng, StableHashIsFnv1a) {
  EXPECT_EQ(stableHash(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(stableHash("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(stableHash("foobar"), 0x85944171f73967e8ULL);
  EXPECT_NE(stableHash("mug/1_1_1"), stableHash("mug/1_1_2"));
}

TEST(Progress, PlainLinesAndQuiet) {
  std::FILE* f = std::tmpfile();
  {
    ProgressOptions o;
    o.stream = f;
    o.bar = 0;
    o.plain_interval_s = 0.0;
    Progress p("extract", 3, o);
    p.advance();
    p.advance(2);
  }
  std::rewind(f);
  char buf[512] = {0};
  const size_t n = std::fread(buf, 1, sizeof buf - 1, f);
  std::fclose(f);
  const std::string s(buf, n);
  EXPECT_NE(s.find("extract: 3/3 (100%)"), std::string::npos) << s;
  EXPECT_NE(s.find("done"), std::string::npos) << s;

  std::FILE* q = std::tmpfile();
  {
    ProgressOptions o;
    o.stream = q;
    o.quiet = true;
    Progress p("x", 2, o);
    p.advance(2);
  }
  EXPECT_EQ(std::ftell(q), 0L);
  std::fclose(q);
}
