#include "mop/sim/mesh.hpp"

#include <gtest/gtest.h>

#include "mop/core/error.hpp"

using namespace mop;
using namespace mop::sim;

namespace {
// Volume by the divergence theorem; positive for closed meshes wound counter-clockwise outside.
double volume(const Mesh& m) {
  double v = 0;
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    const Eigen::Vector3d a = m.positions[m.indices[t]].cast<double>(),
                          b = m.positions[m.indices[t + 1]].cast<double>(),
                          c = m.positions[m.indices[t + 2]].cast<double>();
    v += a.dot(b.cross(c)) / 6;
  }
  return v;
}
// Every triangle's geometric normal agrees with its vertex normals (winding is outside-CCW).
int windingDisagreements(const Mesh& m) {
  int bad = 0;
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    const auto& a = m.positions[m.indices[t]];
    const Eigen::Vector3f n =
        (m.positions[m.indices[t + 1]] - a).cross(m.positions[m.indices[t + 2]] - a);
    if (n.norm() < 1e-12f) continue;
    const Eigen::Vector3f vn =
        m.normals[m.indices[t]] + m.normals[m.indices[t + 1]] + m.normals[m.indices[t + 2]];
    if (n.dot(vn) <= 0) ++bad;
  }
  return bad;
}
}  // namespace

TEST(Mesh, BoxVolumeAndWinding) {
  const Mesh m = makeBox({0.1f, 0.2f, 0.3f});
  m.validate();
  EXPECT_EQ(m.triangleCount(), 12u);
  EXPECT_NEAR(volume(m), 0.006, 1e-9);
  EXPECT_EQ(windingDisagreements(m), 0);
  EXPECT_TRUE(m.bounds().isApprox(Eigen::AlignedBox3f(Eigen::Vector3f(-0.05f, -0.1f, -0.15f),
                                                      Eigen::Vector3f(0.05f, 0.1f, 0.15f))));
}

TEST(Mesh, CylinderVolumeConvergesToAnalytic) {
  const Mesh m = makeCylinder(0.05f, 0.2f, 256);
  m.validate();
  EXPECT_NEAR(volume(m), M_PI * 0.05 * 0.05 * 0.2, 1e-3 * M_PI * 0.05 * 0.05 * 0.2);
  EXPECT_EQ(windingDisagreements(m), 0);
}

TEST(Mesh, RevolvedCupShellHasWallVolume) {
  // Cup: outer radius 0.04, inner 0.037, height 0.1, bottom 0.004 thick.
  const Mesh m = makeRevolution(
      {{0, 0}, {0.04f, 0}, {0.04f, 0.1f}, {0.037f, 0.1f}, {0.037f, 0.004f}, {0, 0.004f}}, 256);
  const double expect = M_PI * 0.04 * 0.04 * 0.1 - M_PI * 0.037 * 0.037 * 0.096;
  EXPECT_NEAR(volume(m), expect, 2e-3 * expect);
  EXPECT_EQ(windingDisagreements(m), 0);
}

TEST(Mesh, EllipsoidVolume) {
  const Mesh m = makeEllipsoid({0.03f, 0.05f, 0.02f}, 128, 64);
  EXPECT_NEAR(volume(m), 4.0 / 3 * M_PI * 0.03 * 0.05 * 0.02,
              2e-3 * 4.0 / 3 * M_PI * 0.03 * 0.05 * 0.02);
  EXPECT_EQ(windingDisagreements(m), 0);
}

TEST(Mesh, ConcaveExtrusionVolumeIsAreaTimesHeight) {
  // An L shape (concave), clockwise on purpose.
  const std::vector<Eigen::Vector2f> L = {{0, 0},         {0, 0.2f},     {0.05f, 0.2f},
                                          {0.05f, 0.05f}, {0.1f, 0.05f}, {0.1f, 0}};
  EXPECT_NEAR(std::abs(polygonArea(L)), 0.0125, 1e-7);
  const Mesh m = makeExtrusion(L, 0.03f);
  m.validate();
  EXPECT_NEAR(volume(m), 0.0125 * 0.03, 1e-8);
  EXPECT_EQ(windingDisagreements(m), 0);
  const Mesh f = makeFlatPart(L, 0.002f);
  EXPECT_NEAR(f.bounds().min().z(), -0.001f, 1e-7f);
  EXPECT_NEAR(volume(f), 0.0125 * 0.002, 1e-9);
}

TEST(Mesh, TubeVolumeAlongABentPath) {
  std::vector<Eigen::Vector3f> path;
  for (int i = 0; i <= 64; ++i) {
    const float a = static_cast<float>(M_PI) * i / 64;  // half circle of radius 0.1
    path.emplace_back(0.1f * std::cos(a), 0.1f * std::sin(a), 0);
  }
  const Mesh m = makeTube(path, 0.01f, 64);
  m.validate();
  // Pappus: volume = pi r^2 * (pi R)
  EXPECT_NEAR(volume(m), M_PI * 0.01 * 0.01 * M_PI * 0.1, 0.01 * M_PI * 0.01 * 0.01 * M_PI * 0.1);
  EXPECT_EQ(windingDisagreements(m), 0);
}

TEST(Mesh, TriangulationCoversThePolygon) {
  const auto outline = roundedRectOutline(0.1f, 0.06f, 0.01f);
  const auto tri = triangulatePolygon(outline);
  double area = 0;
  for (std::size_t t = 0; t < tri.size(); t += 3) {
    const Eigen::Vector2f a = outline[tri[t]], b = outline[tri[t + 1]], c = outline[tri[t + 2]];
    const float cr = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    EXPECT_GT(cr, 0);  // counter-clockwise
    area += cr / 2;
  }
  EXPECT_NEAR(area, polygonArea(outline), 1e-8);
  EXPECT_NEAR(area, 0.1 * 0.06 - (4 - M_PI) * 0.01 * 0.01, 5e-6);
}

TEST(Mesh, BadInput) {
  EXPECT_THROW(triangulatePolygon({{0, 0}, {1, 0}}), DataError);
  EXPECT_THROW(makeRevolution({{-0.1f, 0}, {0.1f, 0.1f}}), DataError);
  EXPECT_THROW(makeTube({{0, 0, 0}}, 0.01f), DataError);
  EXPECT_THROW(makeExtrusion({{0, 0}, {1, 0}, {0, 1}}, -1), InvalidArgument);
  Mesh m = makeBox({1, 1, 1});
  m.indices.push_back(999);
  m.indices.push_back(0);
  m.indices.push_back(1);
  EXPECT_THROW(m.validate(), DataError);
}

TEST(Mesh, ClosestSurfacePoint) {
  const Mesh m = makeBox({0.2f, 0.2f, 0.2f});
  const SurfacePoint s = closestSurfacePoint(m, {0.05f, 0.02f, 0.13f});
  EXPECT_NEAR(s.distance, 0.03f, 1e-6f);
  EXPECT_TRUE(s.normal.isApprox(Eigen::Vector3f::UnitZ()));
  EXPECT_TRUE(s.point.isApprox(Eigen::Vector3f(0.05f, 0.02f, 0.1f)));
}
