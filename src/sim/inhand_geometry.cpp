#include "mop/sim/inhand_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <nanoflann.hpp>
#include <numeric>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/core/geometry.hpp"
#include "mop/core/rng.hpp"

namespace mop::sim {

namespace {

Eigen::Matrix3d graspRotation(const Eigen::Vector3d& deg) {
  // Rotations about the hand's x, then y, then z axis (fixed axes of N).
  return (Eigen::AngleAxisd(deg.z() * kRadPerDeg, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(deg.y() * kRadPerDeg, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(deg.x() * kRadPerDeg, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

constexpr int kHeadFrame = 3;  // head chain: H0, torso pitch, roll, yaw → neck base
}  // namespace

Intrinsics InHandGeometryOptions::defaultEyeIntrinsics() {
  Intrinsics k;
  k.width = 320;
  k.height = 240;
  k.fx = k.fy = 257.3;  // iCub eye cameras at 320×240, ≈ 64° horizontal field of view
  k.cx = 159.5;
  k.cy = 119.5;
  return k;
}

void InHandGeometryOptions::validate() const {
  requireField(std::isfinite(object_offset_m) && object_offset_m >= 0 && object_offset_m < 0.5,
               "InHandGeometryOptions.object_offset_m", object_offset_m, "must be in [0, 0.5) m");
  requireField(grasp_rotation_deg.allFinite() && grasp_rotation_deg.cwiseAbs().maxCoeff() <= 180,
               "InHandGeometryOptions.grasp_rotation_deg", grasp_rotation_deg.transpose(),
               "must be finite, |angle| <= 180 deg");
  requireField(std::isfinite(baseline_m) && baseline_m > 0 && baseline_m < 1,
               "InHandGeometryOptions.baseline_m", baseline_m, "must be in (0, 1) m");
  intrinsics.validate();
  requireField(min_view_distance_m > 0 && max_view_distance_m > min_view_distance_m,
               "InHandGeometryOptions.max_view_distance_m", max_view_distance_m,
               "need 0 < min_view_distance_m < max_view_distance_m");
  requireField(max_gaze_offset_deg > 0 && max_gaze_offset_deg <= 180,
               "InHandGeometryOptions.max_gaze_offset_deg", max_gaze_offset_deg,
               "must be in (0, 180] deg");
  requireField(std::isfinite(min_front_clearance_m), "InHandGeometryOptions.min_front_clearance_m",
               min_front_clearance_m, "must be finite");
}

InHandGeometry::InHandGeometry(const InHandGeometryOptions& options)
    : options_(options), arm_(icubTorsoRightArm()), eye_chain_(icubTorsoEye(options.main_eye)) {
  options_.validate();
  // Default mount: the object's own up axis (z, as it stands on a table) points along -N_y
  // (out of the thumb–index ring of a power grasp), its x along the fingers (N_x), its y out of
  // the palm (N_z) — a cup held this way opens towards the thumb side, so its inside is seen
  // from large θ (sec. 3.6.2.5).
  Eigen::Matrix3d mount;
  mount.col(0) = Eigen::Vector3d::UnitX();
  mount.col(1) = Eigen::Vector3d::UnitZ();
  mount.col(2) = -Eigen::Vector3d::UnitY();
  R_object_in_N_ = graspRotation(options_.grasp_rotation_deg) * mount;
  // Head axes at zero torso: forward is -x_root (x points behind the robot), up is z_root.
  const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(eye_chain_.size()));
  const Eigen::Matrix3d R_head0 = eye_chain_.linkPosesUnchecked(q0)[kHeadFrame].linear();
  head_forward_local_ = R_head0.transpose() * Eigen::Vector3d(-1, 0, 0);
  head_up_local_ = R_head0.transpose() * Eigen::Vector3d(0, 0, 1);
}

Eigen::Vector3d InHandGeometry::gazeInHand(const Eigen::VectorXd& q) const {
  const auto poses = arm_.linkPosesUnchecked(q);
  const Eigen::Isometry3d& T_palm = poses.back();
  const Eigen::Vector3d obj = T_palm * Eigen::Vector3d(0, 0, options_.object_offset_m);
  Eigen::VectorXd qe = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(eye_chain_.size()));
  qe.head(kIcubTorsoJoints) = q.head(kIcubTorsoJoints);
  const Eigen::Vector3d eye = eye_chain_.linkPosesUnchecked(qe).back().translation();
  return (T_palm.linear().transpose() * (eye - obj)).normalized();
}

InHandState InHandGeometry::evaluate(const Eigen::VectorXd& q) const {
  InHandState s;
  s.q = q;
  s.link_poses = arm_.linkPoses(q);  // checks the limits
  s.T_palm_in_root = s.link_poses.back();
  s.T_N_in_root = s.T_palm_in_root;
  s.T_N_in_root.translation() = s.T_palm_in_root * Eigen::Vector3d(0, 0, options_.object_offset_m);
  s.T_object_in_root = s.T_N_in_root;
  s.T_object_in_root.linear() = s.T_N_in_root.linear() * R_object_in_N_;

  Eigen::VectorXd qe = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(eye_chain_.size()));
  qe.head(kIcubTorsoJoints) = q.head(kIcubTorsoJoints);
  const auto eye_poses = eye_chain_.linkPosesUnchecked(qe);  // neck and eyes at zero
  s.T_head_in_root = eye_poses[kHeadFrame];
  s.eye_in_root = eye_poses.back().translation();

  const Eigen::Vector3d obj = s.T_N_in_root.translation();
  const Eigen::Vector3d up = s.T_head_in_root.linear() * head_up_local_;
  const Eigen::Vector3d fwd = s.T_head_in_root.linear() * head_forward_local_;
  const Eigen::Isometry3d T_main = lookAt(s.eye_in_root, obj, up);
  s.main_camera = PinholeCamera(options_.intrinsics, {}, T_main);
  Eigen::Isometry3d T_second = T_main;
  const double side = options_.main_eye == Eye::kLeft ? 1.0 : -1.0;
  T_second.translation() += side * options_.baseline_m * T_main.linear().col(0);
  s.second_camera = PinholeCamera(options_.intrinsics, {}, T_second);

  s.viewpoint = viewpointOf(s.T_N_in_root, s.eye_in_root);  // Eq. (11)-(12)
  s.object_viewpoint = viewpointOf(s.T_object_in_root, s.eye_in_root);
  const Eigen::Vector3d to_obj = obj - s.eye_in_root;
  s.view_distance_m = to_obj.norm();
  s.gaze_offset_deg =
      std::acos(std::min(1.0, std::max(-1.0, to_obj.normalized().dot(fwd)))) / kRadPerDeg;
  s.front_clearance_m = (obj - s.T_head_in_root.translation()).dot(fwd);
  s.visible = s.view_distance_m >= options_.min_view_distance_m &&
              s.view_distance_m <= options_.max_view_distance_m &&
              s.gaze_offset_deg <= options_.max_gaze_offset_deg &&
              s.front_clearance_m >= options_.min_front_clearance_m;
  return s;
}

Eigen::VectorXd InHandGeometry::homePose() const {
  // Torso upright, upper arm lowered and turned in, elbow bent ~80°, forearm turned so that the
  // palm faces the eyes (checked by the tests: visible, θ < 45°).
  Eigen::VectorXd q(kIcubArmJoints);
  q << 0, 0, 0, -30, 28, -3, 83, -65, -2, 0;
  return q * kRadPerDeg;
}

// ---------------------------------------------------------------------------------------------

void ViewpointTableOptions::validate() const {
  requireField(samples >= 10, "ViewpointTableOptions.samples", samples, "must be >= 10");
  requireField(neighbours >= 1, "ViewpointTableOptions.neighbours", neighbours, "must be >= 1");
  requireField(w_phi > 0 && std::isfinite(w_phi), "ViewpointTableOptions.w_phi", w_phi,
               "must be > 0");
  requireField(w_q >= 0 && std::isfinite(w_q), "ViewpointTableOptions.w_q", w_q, "must be >= 0");
  requireField(refine_iterations >= 0, "ViewpointTableOptions.refine_iterations", refine_iterations,
               "must be >= 0");
  requireField(tolerance_deg > 0, "ViewpointTableOptions.tolerance_deg", tolerance_deg,
               "must be > 0");
}

struct ViewpointJointTable::Impl {
  std::vector<Eigen::VectorXd> q;
  std::vector<Viewpoint> vp;
  std::vector<Eigen::Vector3d> gaze;  // unit G in N

  // nanoflann dataset adaptor over the gaze vectors (chord distance is monotonic in Φ).
  std::size_t kdtree_get_point_count() const { return gaze.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return gaze[i][static_cast<int>(d)]; }
  template <class B>
  bool kdtree_get_bbox(B&) const {
    return false;
  }
  using Tree =
      nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Impl>, Impl, 3>;
  std::unique_ptr<Tree> tree;
};

ViewpointJointTable::ViewpointJointTable(const InHandGeometry& geometry,
                                         const ViewpointTableOptions& options)
    : geometry_(geometry), options_(options), impl_(std::make_unique<Impl>()) {
  options_.validate();
  Rng rng(deriveSeed(options_.seed, 0x7ab1e));
  const DhChain& arm = geometry.arm();
  for (std::size_t i = 0; i < options_.samples; ++i) {
    const Eigen::VectorXd q = arm.sampleUniform(rng);
    const InHandState s = geometry.evaluate(q);
    if (!s.visible) continue;
    impl_->q.push_back(q);
    impl_->vp.push_back(s.viewpoint);
    impl_->gaze.push_back(gazeFromViewpoint(s.viewpoint));
  }
  if (impl_->q.empty())
    throw DataError("viewpoint table: none of " + std::to_string(options_.samples) +
                    " sampled joint configurations shows the object");
  impl_->tree =
      std::make_unique<Impl::Tree>(3, *impl_, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  impl_->tree->buildIndex();
}

ViewpointJointTable::~ViewpointJointTable() = default;
ViewpointJointTable::ViewpointJointTable(ViewpointJointTable&&) noexcept = default;
ViewpointJointTable& ViewpointJointTable::operator=(ViewpointJointTable&&) noexcept = default;

std::size_t ViewpointJointTable::size() const { return impl_->q.size(); }
const Eigen::VectorXd& ViewpointJointTable::sampleJoints(std::size_t i) const {
  return impl_->q.at(i);
}
const Viewpoint& ViewpointJointTable::sampleViewpoint(std::size_t i) const {
  return impl_->vp.at(i);
}

JointSolution ViewpointJointTable::solve(const Viewpoint& target,
                                         const Eigen::VectorXd& q_current) const {
  const Eigen::Vector3d g = gazeFromViewpoint(target);
  const std::size_t k = std::min(options_.neighbours, impl_->q.size());
  std::vector<std::uint32_t> idx(k);
  std::vector<double> d2(k);
  const double query[3] = {g.x(), g.y(), g.z()};
  const std::size_t found = impl_->tree->knnSearch(query, k, idx.data(), d2.data());
  const DhChain& arm = geometry_.arm();

  // Eq. (14) is a cost (angle, joint change); Eq. (13) averages with normalised inverse costs.
  std::vector<double> w(found);
  double wsum = 0;
  for (std::size_t i = 0; i < found; ++i) {
    const double ang = viewpointAngleDeg(impl_->vp[idx[i]], target);
    double cost = options_.w_phi * ang;
    if (options_.w_q > 0 && q_current.size() == impl_->q[idx[i]].size())
      cost += options_.w_q * (impl_->q[idx[i]] - q_current).norm();
    w[i] = 1.0 / (cost + 1e-3);
    wsum += w[i];
  }
  Eigen::VectorXd q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(arm.size()));
  for (std::size_t i = 0; i < found; ++i) q += (w[i] / wsum) * impl_->q[idx[i]];
  q = arm.clampToLimits(q);

  auto errorDeg = [&](const Eigen::VectorXd& qq) {
    return std::acos(std::min(1.0, std::max(-1.0, geometry_.gazeInHand(qq).dot(g)))) / kRadPerDeg;
  };
  // The average of neighbours may be worse than the best neighbour; start from the better one.
  const Eigen::VectorXd& best = impl_->q[idx[0]];
  if (errorDeg(best) < errorDeg(q) || !geometry_.evaluate(q).visible) q = best;

  // Damped least squares on G(q) - g with a numerical Jacobian, clamped to the joint limits,
  // accepting only steps that reduce the error and keep the object visible.
  double err = errorDeg(q);
  double lambda = 0.05;
  for (int it = 0; it < options_.refine_iterations && err > options_.tolerance_deg; ++it) {
    const Eigen::Vector3d G0 = geometry_.gazeInHand(q);
    Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, q.size());
    const double h = 1e-5;
    for (Eigen::Index j = 0; j < q.size(); ++j) {
      Eigen::VectorXd qh = q;
      qh[j] += h;
      J.col(j) = (geometry_.gazeInHand(qh) - G0) / h;
    }
    const Eigen::Vector3d r = g - G0;
    const Eigen::MatrixXd JJt = J * J.transpose() + lambda * lambda * Eigen::Matrix3d::Identity();
    const Eigen::VectorXd dq = J.transpose() * JJt.ldlt().solve(r);
    const Eigen::VectorXd qn = arm.clampToLimits(q + dq);
    const double en = errorDeg(qn);
    if (en < err && geometry_.evaluate(qn).visible) {
      q = qn;
      err = en;
      lambda = std::max(1e-3, lambda * 0.5);
    } else {
      lambda *= 4.0;
      if (lambda > 10) break;
    }
  }
  JointSolution sol;
  sol.q = q;
  const InHandState s = geometry_.evaluate(q);
  sol.achieved = s.viewpoint;
  sol.error_deg = viewpointAngleDeg(s.viewpoint, target);
  sol.visible = s.visible;
  return sol;
}

// ---------------------------------------------------------------------------------------------

Json ReachabilityReport::toJson() const {
  return {{"samples", samples},
          {"visible", visible},
          {"bin_deg", bin_deg},
          {"theta_min_deg", theta_min_deg},
          {"theta_max_deg", theta_max_deg},
          {"phi_lo_deg", phi_lo_deg},
          {"phi_hi_deg", phi_hi_deg},
          {"upper_hemisphere_fraction", upper_hemisphere_fraction},
          {"thesis_band_coverage", thesis_band_coverage},
          {"counts", counts}};
}

ReachabilityReport measureReachability(const InHandGeometry& geometry, std::size_t samples,
                                       std::uint64_t seed, double bin_deg) {
  requireField(samples > 0, "measureReachability.samples", samples, "must be > 0");
  requireField(bin_deg > 0 && bin_deg <= 90, "measureReachability.bin_deg", bin_deg,
               "must be in (0, 90]");
  ReachabilityReport r;
  r.samples = samples;
  r.bin_deg = bin_deg;
  const int nt = static_cast<int>(std::ceil(180.0 / bin_deg));
  const int np = static_cast<int>(std::ceil(360.0 / bin_deg));
  r.counts.assign(static_cast<std::size_t>(nt),
                  std::vector<std::size_t>(static_cast<std::size_t>(np), 0));
  Rng rng(deriveSeed(seed, 0x4eac4));
  std::vector<double> upper_phis;
  r.theta_min_deg = 180;
  r.theta_max_deg = 0;
  for (std::size_t i = 0; i < samples; ++i) {
    const InHandState s = geometry.evaluate(geometry.arm().sampleUniform(rng));
    if (!s.visible) continue;
    ++r.visible;
    const Viewpoint& v = s.viewpoint;
    const int ti = std::min(nt - 1, static_cast<int>(v.thetaDeg() / bin_deg));
    const int pi = std::min(np - 1, static_cast<int>(v.phiDeg() / bin_deg));
    ++r.counts[static_cast<std::size_t>(ti)][static_cast<std::size_t>(pi)];
    r.theta_min_deg = std::min(r.theta_min_deg, v.thetaDeg());
    r.theta_max_deg = std::max(r.theta_max_deg, v.thetaDeg());
    if (v.thetaDeg() <= 90.0) upper_phis.push_back(v.phiDeg());
  }
  if (r.visible == 0) r.theta_min_deg = r.theta_max_deg = 0;
  r.upper_hemisphere_fraction =
      r.visible ? static_cast<double>(upper_phis.size()) / static_cast<double>(r.visible) : 0.0;
  // Smallest circular interval holding 98% of the upper-hemisphere azimuths.
  if (!upper_phis.empty()) {
    std::sort(upper_phis.begin(), upper_phis.end());
    const std::size_t n = upper_phis.size();
    const std::size_t m = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(0.98 * n)));
    double best = 1e9;
    for (std::size_t a = 0; a < n; ++a) {
      const std::size_t b = a + m - 1;
      const double lo = upper_phis[a];
      const double hi = b < n ? upper_phis[b] : upper_phis[b - n] + 360.0;
      if (hi - lo < best) {
        best = hi - lo;
        r.phi_lo_deg = lo;
        r.phi_hi_deg = hi >= 360.0 ? hi - 360.0 : hi;
      }
    }
  }
  // Coverage of the dissertation's band in cells.
  std::size_t cells = 0, hit = 0;
  for (int ti = 0; ti < nt; ++ti)
    for (int pi = 0; pi < np; ++pi) {
      const double tc = (ti + 0.5) * bin_deg, pc = (pi + 0.5) * bin_deg;
      if (tc > 90.0 || pc < 160.0 || pc > 270.0) continue;
      ++cells;
      if (r.counts[static_cast<std::size_t>(ti)][static_cast<std::size_t>(pi)] > 0) ++hit;
    }
  r.thesis_band_coverage = cells ? static_cast<double>(hit) / static_cast<double>(cells) : 0.0;
  return r;
}

}  // namespace mop::sim
