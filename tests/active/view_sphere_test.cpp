#include "mop/active/view_sphere.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "mop/active/exploration.hpp"
#include "mop/active/viewpoint_joint_map.hpp"
#include "mop/core/error.hpp"

using namespace mop;
using namespace mop::active;

TEST(ViewSphere, AngleBetweenMatchesDotProduct) {
  Rng rng(1);
  for (int i = 0; i < 1000; ++i) {
    const Viewpoint a{rng.uniform(0, kPi), rng.uniform(-kPi, kPi)};
    const Viewpoint b{rng.uniform(0, kPi), rng.uniform(-kPi, kPi)};
    const double ref = std::acos(std::clamp(a.direction().dot(b.direction()), -1.0, 1.0));
    EXPECT_NEAR(angleBetween(a, b), ref, 1e-7);
    const Viewpoint c = Viewpoint::fromDirection(a.direction());
    EXPECT_LT(angleBetween(a, c), 1e-7);
  }
}

TEST(ViewSphere, RegionSampleIsInsideAndAreaUniform) {
  ViewRegion r;  // 0-90° elevation, 160-270° azimuth
  Rng rng(2);
  int upper = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const Viewpoint v = r.sample(rng);
    ASSERT_TRUE(r.contains(v));
    if (v.theta < kPi / 3) ++upper;  // cap 0-60° holds half of the hemisphere's area
  }
  EXPECT_NEAR(static_cast<double>(upper) / n, 0.5, 0.02);
  EXPECT_FALSE(r.contains({0.5, deg2rad(100)}));
  EXPECT_TRUE(r.contains({0.5, deg2rad(-100)}));  // -100° = 260°
  const Viewpoint c = r.clamp({2.0, deg2rad(150)});
  EXPECT_DOUBLE_EQ(c.theta, kPi / 2);
  EXPECT_NEAR(c.phi, deg2rad(160), 1e-12);
  ViewRegion bad;
  bad.theta_max = -1;
  EXPECT_THROW(bad.validate(), InvalidArgument);
}

TEST(Exploration, CoversTheRegionAndPrefersUnseenNearbyViews) {
  ExplorationOptions o;
  ViewSphereExplorer ex(o);
  Viewpoint v{deg2rad(45), deg2rad(200)};
  double last = 0;
  for (int i = 0; i < 60; ++i) {
    ex.visit(v);
    const double cov = ex.coverage();
    EXPECT_GE(cov, last - 1e-12);  // coverage never drops
    last = cov;
    const Viewpoint n = ex.next(v);
    EXPECT_LT(ex.seenness(n), 1.0);  // never returns to an exactly seen view
    v = n;
  }
  EXPECT_GT(last, 0.9);
}

TEST(ViewpointJointMap, RecoversAnAnalyticMapping) {
  // Joints that are a smooth function of the viewpoint: q = (θ, φ, θ + φ).
  ViewpointJointMap map;
  Rng rng(3);
  ViewRegion r;
  for (int i = 0; i < 5000; ++i) {
    const Viewpoint v = r.sample(rng);
    map.addSample(v, Eigen::Vector3d(v.theta, v.phi, v.theta + v.phi));
  }
  double sum = 0;
  int over3 = 0;
  const int n = 400;
  for (int i = 0; i < n; ++i) {
    const Viewpoint t = r.sample(rng);
    const Eigen::VectorXd q = map.joints(t);
    // The viewpoint the returned joints produce, against the one asked for.
    const double err = rad2deg(angleBetween({q[0], q[1]}, t));
    sum += err;
    if (err > 3.0) ++over3;
  }
  // The dissertation: "a deviation of usually less than 3° from the desired viewpoint".
  EXPECT_LT(sum / n, 1.0);
  EXPECT_LT(over3, n / 20);
  EXPECT_THROW(map.addSample({0, 0}, Eigen::Vector2d(0, 0)), InvalidArgument);
}
