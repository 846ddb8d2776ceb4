#include "mop/sim/model.hpp"

#include "mop/core/check.hpp"

namespace mop::sim {

namespace {
bool inUnit(const Rgb& c) { return c.allFinite() && c.minCoeff() >= 0 && c.maxCoeff() <= 1; }
std::string str(const Rgb& c) {
  return "[" + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " + std::to_string(c[2]) +
         "]";
}
}  // namespace

void Material::validate(const std::string& where) const {
  requireField(inUnit(diffuse), where + ".diffuse", str(diffuse), "components must be in [0, 1]");
  requireField(inUnit(specular), where + ".specular", str(specular),
               "components must be in [0, 1]");
  requireField(shininess >= 1 && shininess <= 10000, where + ".shininess", shininess,
               "must be in [1, 10000]");
  requireField(opacity > 0 && opacity <= 1, where + ".opacity", opacity, "must be in (0, 1]");
  requireField(tof_reflectance <= 1 && std::isfinite(tof_reflectance), where + ".tof_reflectance",
               tof_reflectance, "must be <= 1 (negative: from the visible albedo)");
  requireField(tof_specularity >= 0 && tof_specularity <= 1, where + ".tof_specularity",
               tof_specularity, "must be in [0, 1]");
  if (texture)
    requireField(!texture->image.empty() && texture->image.type() == CV_8UC3, where + ".texture",
                 texture->image.empty() ? "empty" : "wrong type", "must be a CV_8UC3 image");
}

void Marker::validate(const std::string& where) const {
  requireField(position.allFinite(), where + ".position", "not finite", "must be finite");
  requireField(std::abs(normal.norm() - 1) < 1e-3f, where + ".normal", normal.norm(),
               "must be a unit vector");
  requireField(inUnit(color), where + ".color", str(color), "components must be in [0, 1]");
  if (shape == Shape::Dot) {
    requireField(radius > 0 && radius < 1, where + ".radius", radius, "must be in (0, 1) m");
  } else {
    requireField(std::abs(direction.norm() - 1) < 1e-3f, where + ".direction", direction.norm(),
                 "must be a unit vector");
    requireField(std::abs(direction.dot(normal)) < 1e-2f, where + ".direction",
                 direction.dot(normal), "must be perpendicular to the normal (dot product shown)");
    requireField(length > 0 && length < 1, where + ".length", length, "must be in (0, 1) m");
    requireField(width > 0 && width < 1, where + ".width", width, "must be in (0, 1) m");
  }
}

std::size_t Model::triangleCount() const {
  std::size_t n = 0;
  for (const auto& p : parts)
    if (p.mesh) n += p.mesh->triangleCount();
  return n;
}

Eigen::AlignedBox3d Model::bounds() const {
  Eigen::AlignedBox3d b;
  for (const auto& p : parts) {
    if (!p.mesh) continue;
    for (const auto& v : p.mesh->positions) b.extend(p.T_part_in_model * v.cast<double>());
  }
  return b;
}

}  // namespace mop::sim
