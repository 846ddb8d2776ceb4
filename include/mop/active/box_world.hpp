#pragma once
//! \file box_world.hpp
//! An analytic appearance model of boxes with coloured sides: the feature seen from viewpoint ϕ
//! is the area-weighted mix of the colours of the visible sides (weights max(0, n_s · d(ϕ))),
//! as a normalised histogram over a colour palette. It reproduces the structure of the
//! dissertation's boxes24 experiment (sec. 3.2.5: every side colour appears on other boxes, so
//! single views are ambiguous) without rendering, for tests, benchmarks and scale studies with
//! hundreds of objects. The rendered simulator (mop::sim) is the realistic counterpart.

#include <Eigen/Core>
#include <array>
#include <vector>

#include "mop/active/object_memory.hpp"
#include "mop/core/rng.hpp"

namespace mop::active {

struct BoxWorldObject {
  //! palette index of the sides facing +x, −x, +y, −y, +z, −z of the hand frame
  std::array<int, 6> side_colors{};
};

class BoxWorld {
 public:
  //! `objects` boxes with random side colours from a palette of `palette` colours (seeded).
  BoxWorld(int objects, int palette, std::uint64_t seed);
  explicit BoxWorld(std::vector<BoxWorldObject> objects, int palette);

  int objectCount() const { return static_cast<int>(objects_.size()); }
  int dim() const { return palette_; }
  //! Feature of object o seen from viewpoint v, optionally with Gaussian pixel noise.
  Eigen::VectorXf observe(int o, const Viewpoint& v, double noise = 0.0, Rng* rng = nullptr) const;
  //! An object memory from `keyframes` random viewpoints per object in `region`, observed with
  //! `noise` (0: the exact features).
  ObjectMemory learn(int keyframes, const ViewRegion& region, std::uint64_t seed,
                     double noise = 0.0) const;
  const std::vector<BoxWorldObject>& objects() const { return objects_; }

 private:
  std::vector<BoxWorldObject> objects_;
  int palette_;
};

}  // namespace mop::active

#include "mop/active/recognition_trial.hpp"

namespace mop::active {

//! BoxWorld as an in-hand environment: the object sits in the hand rotated by `grasp_offset`
//! about the hand's z axis (the grasp-change experiments of sec. 3.6.1.2), the arm reaches the
//! target viewpoint exactly, and every observation carries Gaussian noise.
class BoxWorldEnvironment : public InHandEnvironment {
 public:
  BoxWorldEnvironment(const BoxWorld& world, const ViewRegion& reachable, double noise,
                      double grasp_offset = 0.0);
  int objectCount() const override { return world_.objectCount(); }
  void reset(int object, std::uint64_t seed) override;
  Viewpoint measuredViewpoint() const override { return measured_; }
  Eigen::VectorXf observe() override;
  void moveTo(const Viewpoint& target) override { measured_ = reachable_.clamp(target); }
  ViewRegion reachable() const override { return reachable_; }
  //! The box world's "arm" has two joints that set the measured viewpoint directly: (θ, φ).
  Eigen::VectorXd joints() const override {
    return Eigen::Vector2d(measured_.theta, measured_.phi);
  }
  void moveJoints(const Eigen::VectorXd& q) override { moveTo({q[0], q[1]}); }
  Eigen::VectorXd jointMin() const override {
    return Eigen::Vector2d(reachable_.theta_min, reachable_.phi_min);
  }
  Eigen::VectorXd jointMax() const override {
    return Eigen::Vector2d(reachable_.theta_max, reachable_.phi_max);
  }

 private:
  const BoxWorld& world_;
  ViewRegion reachable_;
  double noise_, grasp_offset_;
  int object_ = 0;
  Viewpoint measured_;
  Rng rng_{0};
};

}  // namespace mop::active
