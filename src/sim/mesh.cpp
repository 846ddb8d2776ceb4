#include "mop/sim/mesh.hpp"

#include <algorithm>
#include <cmath>

#include "mop/core/error.hpp"

namespace mop::sim {

namespace {
constexpr float kPi = 3.14159265358979323846f;

float cross2(const Eigen::Vector2f& a, const Eigen::Vector2f& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, sec. 5.1.5).
Eigen::Vector3f closestOnTriangle(const Eigen::Vector3f& p, const Eigen::Vector3f& a,
                                  const Eigen::Vector3f& b, const Eigen::Vector3f& c) {
  const Eigen::Vector3f ab = b - a, ac = c - a, ap = p - a;
  const float d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3f bp = p - b;
  const float d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Eigen::Vector3f cp = p - c;
  const float d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const float denom = 1.0f / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// Per-vertex normals of a polyline with split normals at creases. seg_normals[i] is the normal of
// segment i (from point i to i+1). For point i, returns (incoming, outgoing) normals and whether
// they are the same (smooth).
struct VertexNormals {
  Eigen::Vector2f in, out;
  bool smooth;
};
std::vector<VertexNormals> polylineNormals(const std::vector<Eigen::Vector2f>& seg_normals,
                                           std::size_t n_points, bool closed, float crease_deg) {
  const float cos_crease = std::cos(crease_deg * kPi / 180.0f);
  const std::size_t n_seg = seg_normals.size();
  std::vector<VertexNormals> v(n_points);
  for (std::size_t i = 0; i < n_points; ++i) {
    const bool has_prev = closed || i > 0;
    const bool has_next = closed || i + 1 < n_points;
    const Eigen::Vector2f prev =
        has_prev ? seg_normals[(i + n_seg - 1) % n_seg] : Eigen::Vector2f::Zero();
    const Eigen::Vector2f next = has_next ? seg_normals[i % n_seg] : Eigen::Vector2f::Zero();
    if (!has_prev) {
      v[i] = {next, next, true};
    } else if (!has_next) {
      v[i] = {prev, prev, true};
    } else if (prev.dot(next) >= cos_crease) {
      Eigen::Vector2f m = prev + next;
      m = m.norm() > 1e-12f ? m.normalized() : next;
      v[i] = {m, m, true};
    } else {
      v[i] = {prev, next, false};
    }
  }
  return v;
}

std::vector<Eigen::Vector2f> dedupe(const std::vector<Eigen::Vector2f>& pts, bool closed) {
  std::vector<Eigen::Vector2f> out;
  for (const auto& p : pts)
    if (out.empty() || (p - out.back()).norm() > 1e-7f) out.push_back(p);
  if (closed && out.size() > 1 && (out.front() - out.back()).norm() <= 1e-7f) out.pop_back();
  return out;
}
}  // namespace

Eigen::AlignedBox3f Mesh::bounds() const {
  Eigen::AlignedBox3f b;
  for (const auto& p : positions) b.extend(p);
  return b;
}

void Mesh::append(const Mesh& other, const Eigen::Affine3f& T) {
  const auto base = static_cast<std::uint32_t>(positions.size());
  const Eigen::Matrix3f N = T.linear().inverse().transpose();
  for (std::size_t i = 0; i < other.positions.size(); ++i) {
    positions.push_back(T * other.positions[i]);
    normals.push_back((N * other.normals[i]).normalized());
    uvs.push_back(other.uvs[i]);
  }
  for (auto idx : other.indices) indices.push_back(base + idx);
}

void Mesh::transform(const Eigen::Affine3f& T) {
  const Eigen::Matrix3f N = T.linear().inverse().transpose();
  for (auto& p : positions) p = T * p;
  for (auto& n : normals) n = (N * n).normalized();
  if (T.linear().determinant() < 0)  // mirrored: keep triangles counter-clockwise outside
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3)
      std::swap(indices[t + 1], indices[t + 2]);
}

void Mesh::validate(const std::string& what) const {
  if (normals.size() != positions.size() || uvs.size() != positions.size())
    throw DataError(what + ": " + std::to_string(positions.size()) + " positions but " +
                    std::to_string(normals.size()) + " normals and " + std::to_string(uvs.size()) +
                    " texture coordinates");
  if (indices.size() % 3 != 0)
    throw DataError(what + ": index count " + std::to_string(indices.size()) +
                    " is not a multiple of 3");
  for (auto i : indices)
    if (i >= positions.size())
      throw DataError(what + ": index " + std::to_string(i) + " out of range (" +
                      std::to_string(positions.size()) + " vertices)");
  for (std::size_t i = 0; i < positions.size(); ++i)
    if (!positions[i].allFinite() || !normals[i].allFinite() || !uvs[i].allFinite())
      throw DataError(what + ": vertex " + std::to_string(i) + " is not finite");
}

SurfacePoint closestSurfacePoint(const Mesh& mesh, const Eigen::Vector3f& p) {
  if (mesh.empty()) throw DataError("closestSurfacePoint: empty mesh");
  SurfacePoint best;
  best.distance = std::numeric_limits<float>::infinity();
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
    const auto& a = mesh.positions[mesh.indices[3 * t]];
    const auto& b = mesh.positions[mesh.indices[3 * t + 1]];
    const auto& c = mesh.positions[mesh.indices[3 * t + 2]];
    const Eigen::Vector3f n = (b - a).cross(c - a);
    if (n.norm() < 1e-14f) continue;  // degenerate
    const Eigen::Vector3f q = closestOnTriangle(p, a, b, c);
    const float d = (q - p).norm();
    if (d < best.distance) best = {q, n.normalized(), d};
  }
  if (!std::isfinite(best.distance)) throw DataError("closestSurfacePoint: mesh has no area");
  return best;
}

Mesh makeBoxFace(const Eigen::Vector3f& size, int face) {
  if (face < 0 || face > 5)
    throw InvalidArgument("makeBoxFace: face = " + std::to_string(face) + ": must be 0..5");
  static const int kNormalAxis[6] = {0, 0, 1, 1, 2, 2};
  // In-plane axes (t1, t2) with t1 × t2 = n; side faces have t2 = +z so textures stand upright.
  const Eigen::Vector3f X = Eigen::Vector3f::UnitX(), Y = Eigen::Vector3f::UnitY(),
                        Z = Eigen::Vector3f::UnitZ();
  const Eigen::Vector3f t1s[6] = {Y, -Y, -X, X, X, X};
  const Eigen::Vector3f t2s[6] = {Z, Z, Z, Z, Y, -Y};
  const Eigen::Vector3f n = t1s[face].cross(t2s[face]);
  const Eigen::Vector3f h = size / 2;
  const float h1 = std::abs(t1s[face].dot(h)), h2 = std::abs(t2s[face].dot(h));
  const Eigen::Vector3f c = n * h[kNormalAxis[face]];
  Mesh m;
  const float ab[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  for (auto& q : ab) {
    m.positions.push_back(c + t1s[face] * (q[0] * h1) + t2s[face] * (q[1] * h2));
    m.normals.push_back(n);
    m.uvs.emplace_back((q[0] + 1) / 2, (1 - q[1]) / 2);
  }
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

Mesh makeBox(const Eigen::Vector3f& size) {
  Mesh m;
  for (int f = 0; f < 6; ++f) m.append(makeBoxFace(size, f));
  return m;
}

Mesh makeRect(float width, float height) {
  Mesh m;
  const float ab[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  for (auto& q : ab) {
    m.positions.emplace_back(q[0] * width / 2, q[1] * height / 2, 0);
    m.normals.emplace_back(0, 0, 1);
    m.uvs.emplace_back((q[0] + 1) / 2, (1 - q[1]) / 2);
  }
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

Mesh makeRevolution(const std::vector<Eigen::Vector2f>& profile_in, int segments,
                    float crease_deg) {
  if (segments < 3)
    throw InvalidArgument("makeRevolution: segments = " + std::to_string(segments) +
                          ": must be >= 3");
  const auto profile = dedupe(profile_in, false);
  if (profile.size() < 2)
    throw DataError("makeRevolution: profile needs at least 2 distinct points");
  for (const auto& p : profile)
    if (p.x() < 0 || !p.allFinite())
      throw DataError("makeRevolution: profile radius must be >= 0 and finite");
  std::vector<Eigen::Vector2f> seg_n;
  std::vector<float> arc{0};
  for (std::size_t i = 0; i + 1 < profile.size(); ++i) {
    const Eigen::Vector2f d = profile[i + 1] - profile[i];
    seg_n.push_back(Eigen::Vector2f(d.y(), -d.x()).normalized());  // right-hand side = outside
    arc.push_back(arc.back() + d.norm());
  }
  const float total = arc.back();
  const auto vn = polylineNormals(seg_n, profile.size(), false, crease_deg);
  Mesh m;
  auto ring = [&](std::size_t i, const Eigen::Vector2f& n2) {
    const auto start = static_cast<std::uint32_t>(m.positions.size());
    for (int j = 0; j <= segments; ++j) {
      const float phi = 2 * kPi * static_cast<float>(j) / static_cast<float>(segments);
      const float c = std::cos(phi), s = std::sin(phi);
      m.positions.emplace_back(profile[i].x() * c, profile[i].x() * s, profile[i].y());
      m.normals.emplace_back(n2.x() * c, n2.x() * s, n2.y());
      m.uvs.emplace_back(static_cast<float>(j) / static_cast<float>(segments), arc[i] / total);
    }
    return start;
  };
  std::uint32_t prev_out = ring(0, vn[0].out);
  for (std::size_t i = 1; i < profile.size(); ++i) {
    const std::uint32_t in = ring(i, vn[i].in);
    for (int j = 0; j < segments; ++j) {
      const std::uint32_t a0 = prev_out + j, a1 = prev_out + j + 1, b0 = in + j, b1 = in + j + 1;
      m.indices.insert(m.indices.end(), {a0, a1, b1, a0, b1, b0});
    }
    prev_out = vn[i].smooth ? in : ring(i, vn[i].out);
  }
  return m;
}

Mesh makeCylinder(float radius, float height, int segments) {
  return makeRevolution({{0, 0}, {radius, 0}, {radius, height}, {0, height}}, segments);
}

Mesh makeEllipsoid(const Eigen::Vector3f& radii, int segments, int rings) {
  std::vector<Eigen::Vector2f> prof;
  for (int i = 0; i <= rings; ++i) {
    const float t = kPi * static_cast<float>(i) / static_cast<float>(rings);
    prof.emplace_back(std::sin(t), -std::cos(t));
  }
  prof.front().x() = 0;
  prof.back().x() = 0;
  Mesh m = makeRevolution(prof, segments, 90.0f);
  m.transform(Eigen::Affine3f(Eigen::Scaling(radii)));
  return m;
}

float polygonArea(const std::vector<Eigen::Vector2f>& poly) {
  float a = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) a += cross2(poly[i], poly[(i + 1) % poly.size()]);
  return a / 2;
}

std::vector<std::uint32_t> triangulatePolygon(const std::vector<Eigen::Vector2f>& poly) {
  if (poly.size() < 3)
    throw DataError("triangulatePolygon: need at least 3 points, got " +
                    std::to_string(poly.size()));
  std::vector<std::uint32_t> idx(poly.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<std::uint32_t>(i);
  if (polygonArea(poly) < 0) std::reverse(idx.begin(), idx.end());
  std::vector<std::uint32_t> tris;
  auto inside = [&](const Eigen::Vector2f& p, const Eigen::Vector2f& a, const Eigen::Vector2f& b,
                    const Eigen::Vector2f& c) {
    return cross2(b - a, p - a) > 0 && cross2(c - b, p - b) > 0 && cross2(a - c, p - c) > 0;
  };
  std::size_t guard = 0;
  while (idx.size() > 3) {
    bool clipped = false;
    const std::size_t n = idx.size();
    for (std::size_t i = 0; i < n; ++i) {
      const auto ia = idx[(i + n - 1) % n], ib = idx[i], ic = idx[(i + 1) % n];
      const float cr = cross2(poly[ib] - poly[ia], poly[ic] - poly[ib]);
      if (std::abs(cr) <= 1e-12f) {  // collinear: drop the vertex, no triangle
        idx.erase(idx.begin() + static_cast<std::ptrdiff_t>(i));
        clipped = true;
        break;
      }
      if (cr < 0) continue;  // reflex
      bool ear = true;
      for (std::size_t k = 0; k < n && ear; ++k) {
        const auto ik = idx[k];
        if (ik == ia || ik == ib || ik == ic) continue;
        if (inside(poly[ik], poly[ia], poly[ib], poly[ic])) ear = false;
      }
      if (!ear) continue;
      tris.insert(tris.end(), {ia, ib, ic});
      idx.erase(idx.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
      break;
    }
    if (!clipped || ++guard > 100000)
      throw DataError("triangulatePolygon: outline is self-intersecting (no ear found with " +
                      std::to_string(idx.size()) + " vertices left)");
  }
  if (idx.size() == 3 &&
      std::abs(cross2(poly[idx[1]] - poly[idx[0]], poly[idx[2]] - poly[idx[1]])) > 1e-12f)
    tris.insert(tris.end(), {idx[0], idx[1], idx[2]});
  return tris;
}

Mesh makeExtrusion(const std::vector<Eigen::Vector2f>& outline_in, float height) {
  auto outline = dedupe(outline_in, true);
  if (outline.size() < 3)
    throw DataError("makeExtrusion: outline needs at least 3 distinct points");
  if (!(height > 0))
    throw InvalidArgument("makeExtrusion: height = " + std::to_string(height) + ": must be > 0");
  if (polygonArea(outline) < 0) std::reverse(outline.begin(), outline.end());
  const std::size_t n = outline.size();
  std::vector<Eigen::Vector2f> seg_n;
  std::vector<float> arc{0};
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2f d = outline[(i + 1) % n] - outline[i];
    seg_n.push_back(Eigen::Vector2f(d.y(), -d.x()).normalized());
    arc.push_back(arc.back() + d.norm());
  }
  const float perim = arc.back();
  const auto vn = polylineNormals(seg_n, n, true, 35.0f);
  Mesh m;
  auto column = [&](std::size_t i, const Eigen::Vector2f& n2, float arc_len) {
    const auto start = static_cast<std::uint32_t>(m.positions.size());
    const Eigen::Vector2f& p = outline[i % n];
    m.positions.emplace_back(p.x(), p.y(), 0);
    m.positions.emplace_back(p.x(), p.y(), height);
    for (int k = 0; k < 2; ++k) m.normals.emplace_back(n2.x(), n2.y(), 0);
    m.uvs.emplace_back(arc_len / perim, 1);
    m.uvs.emplace_back(arc_len / perim, 0);
    return start;
  };
  std::uint32_t prev = column(0, vn[0].out, 0);
  for (std::size_t i = 1; i <= n; ++i) {
    const auto& v = vn[i % n];
    const std::uint32_t cur = column(i, i == n ? vn[0].in : v.in, arc[i]);
    m.indices.insert(m.indices.end(), {prev, cur, cur + 1, prev, cur + 1, prev + 1});
    if (i < n) prev = v.smooth ? cur : column(i, v.out, arc[i]);
  }
  // caps
  const auto tri = triangulatePolygon(outline);
  Eigen::AlignedBox2f bb;
  for (const auto& p : outline) bb.extend(p);
  const Eigen::Vector2f ext = (bb.max() - bb.min()).cwiseMax(1e-9f);
  for (int cap = 0; cap < 2; ++cap) {
    const float z = cap ? height : 0.0f;
    const auto start = static_cast<std::uint32_t>(m.positions.size());
    for (const auto& p : outline) {
      m.positions.emplace_back(p.x(), p.y(), z);
      m.normals.emplace_back(0, 0, cap ? 1.0f : -1.0f);
      const Eigen::Vector2f t = (p - bb.min()).cwiseQuotient(ext);
      m.uvs.emplace_back(t.x(), 1 - t.y());
    }
    for (std::size_t t = 0; t < tri.size(); t += 3) {
      if (cap)
        m.indices.insert(m.indices.end(), {start + tri[t], start + tri[t + 1], start + tri[t + 2]});
      else
        m.indices.insert(m.indices.end(), {start + tri[t], start + tri[t + 2], start + tri[t + 1]});
    }
  }
  return m;
}

Mesh makeFlatPart(const std::vector<Eigen::Vector2f>& outline, float thickness) {
  Mesh m = makeExtrusion(outline, thickness);
  for (auto& p : m.positions) p.z() -= thickness / 2;
  return m;
}

Mesh makeTube(const std::vector<Eigen::Vector3f>& path_in, float radius, int segments, bool caps) {
  std::vector<Eigen::Vector3f> path;
  for (const auto& p : path_in)
    if (path.empty() || (p - path.back()).norm() > 1e-7f) path.push_back(p);
  if (path.size() < 2) throw DataError("makeTube: path needs at least 2 distinct points");
  if (!(radius > 0))
    throw InvalidArgument("makeTube: radius = " + std::to_string(radius) + ": must be > 0");
  const std::size_t n = path.size();
  std::vector<Eigen::Vector3f> tang(n);
  std::vector<float> arc{0};
  for (std::size_t i = 0; i + 1 < n; ++i)
    arc.push_back(arc.back() + (path[i + 1] - path[i]).norm());
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3f t = Eigen::Vector3f::Zero();
    if (i > 0) t += (path[i] - path[i - 1]).normalized();
    if (i + 1 < n) t += (path[i + 1] - path[i]).normalized();
    tang[i] = t.norm() > 1e-9f ? t.normalized() : (path[i] - path[i - 1]).normalized();
  }
  // Parallel transport of the first normal.
  Eigen::Vector3f nrm = tang[0].unitOrthogonal();
  Mesh m;
  std::vector<std::uint32_t> starts;
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) {
      const Eigen::Quaternionf q = Eigen::Quaternionf::FromTwoVectors(tang[i - 1], tang[i]);
      nrm = (q * nrm).normalized();
      nrm = (nrm - tang[i] * tang[i].dot(nrm)).normalized();
    }
    const Eigen::Vector3f bin = tang[i].cross(nrm);
    starts.push_back(static_cast<std::uint32_t>(m.positions.size()));
    for (int j = 0; j <= segments; ++j) {
      const float phi = 2 * kPi * static_cast<float>(j) / static_cast<float>(segments);
      const Eigen::Vector3f dir = std::cos(phi) * nrm + std::sin(phi) * bin;
      m.positions.push_back(path[i] + radius * dir);
      m.normals.push_back(dir);
      m.uvs.emplace_back(static_cast<float>(j) / static_cast<float>(segments), arc[i] / arc.back());
    }
  }
  for (std::size_t i = 0; i + 1 < n; ++i)
    for (int j = 0; j < segments; ++j) {
      const std::uint32_t a0 = starts[i] + j, a1 = a0 + 1, b0 = starts[i + 1] + j, b1 = b0 + 1;
      m.indices.insert(m.indices.end(), {a0, a1, b1, a0, b1, b0});
    }
  if (caps) {
    for (int end = 0; end < 2; ++end) {
      const std::size_t i = end ? n - 1 : 0;
      const Eigen::Vector3f cn = end ? tang[i] : Eigen::Vector3f(-tang[i]);
      const auto c = static_cast<std::uint32_t>(m.positions.size());
      m.positions.push_back(path[i]);
      m.normals.push_back(cn);
      m.uvs.emplace_back(0.5f, end ? 1.0f : 0.0f);
      const auto r0 = static_cast<std::uint32_t>(m.positions.size());
      for (int j = 0; j <= segments; ++j) {
        m.positions.push_back(m.positions[starts[i] + j]);
        m.normals.push_back(cn);
        m.uvs.push_back(m.uvs[starts[i] + j]);
      }
      for (int j = 0; j < segments; ++j) {
        if (end)
          m.indices.insert(m.indices.end(), {c, r0 + j, r0 + j + 1});
        else
          m.indices.insert(m.indices.end(), {c, r0 + j + 1, r0 + j});
      }
    }
  }
  return m;
}

std::vector<Eigen::Vector2f> roundedRectOutline(float width, float height, float radius,
                                                int corner_segments) {
  radius = std::clamp(radius, 0.0f, std::min(width, height) / 2 * 0.999f);
  std::vector<Eigen::Vector2f> out;
  const float hx = width / 2 - radius, hy = height / 2 - radius;
  const Eigen::Vector2f centres[4] = {{hx, -hy}, {hx, hy}, {-hx, hy}, {-hx, -hy}};
  for (int c = 0; c < 4; ++c) {
    const float a0 = -kPi / 2 + c * kPi / 2;
    if (radius <= 0) {
      const float sx = (c == 0 || c == 1) ? 1.f : -1.f, sy = (c == 1 || c == 2) ? 1.f : -1.f;
      out.emplace_back(sx * width / 2, sy * height / 2);
      continue;
    }
    for (int k = 0; k <= corner_segments; ++k) {
      const float a = a0 + (kPi / 2) * static_cast<float>(k) / static_cast<float>(corner_segments);
      out.push_back(centres[c] + radius * Eigen::Vector2f(std::cos(a), std::sin(a)));
    }
  }
  return out;
}

}  // namespace mop::sim
