#include "mop/active/box_world.hpp"

#include <algorithm>

#include "mop/core/error.hpp"

namespace mop::active {

BoxWorld::BoxWorld(int objects, int palette, std::uint64_t seed) : palette_(palette) {
  if (objects < 1 || palette < 2)
    throw InvalidArgument("BoxWorld: need >= 1 object and >= 2 colours");
  Rng rng(seed);
  for (int o = 0; o < objects; ++o) {
    BoxWorldObject b;
    for (auto& c : b.side_colors) c = static_cast<int>(rng.uniformInt(0, palette - 1));
    objects_.push_back(b);
  }
}

BoxWorld::BoxWorld(std::vector<BoxWorldObject> objects, int palette)
    : objects_(std::move(objects)), palette_(palette) {
  if (objects_.empty() || palette < 2)
    throw InvalidArgument("BoxWorld: need >= 1 object and >= 2 colours");
  for (const auto& b : objects_)
    for (int c : b.side_colors)
      if (c < 0 || c >= palette) throw InvalidArgument("BoxWorld: colour index out of the palette");
}

Eigen::VectorXf BoxWorld::observe(int o, const Viewpoint& v, double noise, Rng* rng) const {
  static const Eigen::Vector3d normals[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                             {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  const Eigen::Vector3d d = v.direction();
  Eigen::VectorXf h = Eigen::VectorXf::Zero(palette_);
  for (int s = 0; s < 6; ++s) {
    const double w = std::max(0.0, normals[s].dot(d));
    h[objects_.at(o).side_colors[s]] += static_cast<float>(w);
  }
  if (noise > 0 && rng)
    for (int i = 0; i < palette_; ++i)
      h[i] = std::max(0.0f, h[i] + static_cast<float>(rng->normal(0, noise)));
  const float s = h.sum();
  if (s > 0) h /= s;
  return h;
}

ObjectMemory BoxWorld::learn(int keyframes, const ViewRegion& region, std::uint64_t seed,
                             double noise) const {
  ObjectMemory m;
  for (int o = 0; o < objectCount(); ++o) {
    Rng rng(deriveSeed(seed, o));
    ObjectModel model;
    model.name = "box" + std::to_string(o);
    for (int k = 0; k < keyframes; ++k) {
      Keyframe kf;
      kf.viewpoint = region.sample(rng);
      kf.feature = observe(o, kf.viewpoint, noise, &rng);
      kf.joints = Eigen::Vector2d(kf.viewpoint.theta, kf.viewpoint.phi);
      model.keyframes.push_back(kf);
    }
    m.add(std::move(model));
  }
  return m;
}

}  // namespace mop::active

namespace mop::active {

BoxWorldEnvironment::BoxWorldEnvironment(const BoxWorld& world, const ViewRegion& reachable,
                                         double noise, double grasp_offset)
    : world_(world), reachable_(reachable), noise_(noise), grasp_offset_(grasp_offset) {
  reachable_.validate();
}

void BoxWorldEnvironment::reset(int object, std::uint64_t seed) {
  if (object < 0 || object >= world_.objectCount())
    throw InvalidArgument("BoxWorldEnvironment::reset: no object " + std::to_string(object));
  object_ = object;
  rng_ = Rng(seed);
  measured_ = reachable_.sample(rng_);
}

Eigen::VectorXf BoxWorldEnvironment::observe() {
  // The object is rotated in the hand: the true viewpoint on it differs in azimuth.
  const Viewpoint truth{measured_.theta, measured_.phi - grasp_offset_};
  return world_.observe(object_, truth, noise_, &rng_);
}

}  // namespace mop::active
