#include "mop/sim/icub_kinematics.hpp"

#include <cmath>
#include <sstream>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/core/geometry.hpp"
#include "mop/core/rng.hpp"

namespace mop::sim {

namespace {

DhLink link(const char* name, double a, double d, double alpha, double offset, double min_deg,
            double max_deg) {
  DhLink l;
  l.name = name;
  l.a = a;
  l.d = d;
  l.alpha = alpha;
  l.offset = offset;
  l.min_rad = min_deg * kRadPerDeg;
  l.max_rad = max_deg * kRadPerDeg;
  return l;
}

std::string fmtDeg(double rad) {
  std::ostringstream s;
  s << rad / kRadPerDeg;
  return s.str();
}
}  // namespace

Eigen::Isometry3d DhLink::transform(double q) const {
  // Standard DH: H = Rz(theta) Tz(d) Tx(a) Rx(alpha), theta = q + offset.
  const double th = q + offset;
  const double ct = std::cos(th), st = std::sin(th);
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  Eigen::Isometry3d H = Eigen::Isometry3d::Identity();
  H.matrix() << ct, -st * ca, st * sa, a * ct,  //
      st, ct * ca, -ct * sa, a * st,            //
      0, sa, ca, d,                             //
      0, 0, 0, 1;
  return H;
}

DhChain::DhChain(const Eigen::Isometry3d& T_base_in_root, std::vector<DhLink> links)
    : T_base_in_root_(T_base_in_root), links_(std::move(links)) {
  for (std::size_t i = 0; i < links_.size(); ++i) {
    const DhLink& l = links_[i];
    const std::string f = "DhChain.links[" + std::to_string(i) + "] '" + l.name + "'";
    requireField(std::isfinite(l.a) && std::isfinite(l.d) && std::isfinite(l.alpha) &&
                     std::isfinite(l.offset),
                 f, "a/d/alpha/offset", "must be finite");
    requireField(std::isfinite(l.min_rad) && std::isfinite(l.max_rad) && l.min_rad <= l.max_rad,
                 f + ".limits", "[" + fmtDeg(l.min_rad) + ", " + fmtDeg(l.max_rad) + "] deg",
                 "need min <= max, both finite");
  }
}

DhChain DhChain::fromJsonFile(const std::string& path) {
  return fromJson(readJsonFile(path), path);
}

DhChain DhChain::fromJson(const Json& j, const std::string& where) {
  if (!j.is_object()) throw IoError(where, "expected a JSON object");
  if (!j.contains("torso_base_H0")) throw IoError(where, "missing field 'torso_base_H0'");
  const Eigen::Isometry3d H0 = isometryFromJson(j.at("torso_base_H0"), where + ": torso_base_H0");
  if (!j.contains("links") || !j.at("links").is_array() || j.at("links").empty())
    throw IoError(where, "field 'links': expected a non-empty array");
  std::vector<DhLink> links;
  std::size_t i = 0;
  for (const Json& lj : j.at("links")) {
    const std::string w = where + ": links[" + std::to_string(i++) + "]";
    rejectUnknownFields(lj, {"name", "a", "d", "alpha", "offset", "min_deg", "max_deg"}, w);
    DhLink l;
    l.name = requireJson<std::string>(lj, "name", w);
    l.a = requireJson<double>(lj, "a", w);
    l.d = requireJson<double>(lj, "d", w);
    l.alpha = requireJson<double>(lj, "alpha", w);
    l.offset = requireJson<double>(lj, "offset", w);
    l.min_rad = requireJson<double>(lj, "min_deg", w) * kRadPerDeg;
    l.max_rad = requireJson<double>(lj, "max_deg", w) * kRadPerDeg;
    if (!(l.min_rad <= l.max_rad)) throw IoError(w, "min_deg > max_deg");
    links.push_back(l);
  }
  return DhChain(H0, std::move(links));
}

Json DhChain::toJson() const {
  Json links = Json::array();
  for (const DhLink& l : links_)
    links.push_back({{"name", l.name},
                     {"a", l.a},
                     {"d", l.d},
                     {"alpha", l.alpha},
                     {"offset", l.offset},
                     {"min_deg", l.min_rad / kRadPerDeg},
                     {"max_deg", l.max_rad / kRadPerDeg}});
  return {{"torso_base_H0", mop::toJson(T_base_in_root_)}, {"links", links}};
}

std::vector<std::string> DhChain::jointNames() const {
  std::vector<std::string> n;
  for (const DhLink& l : links_) n.push_back(l.name);
  return n;
}

std::size_t DhChain::jointIndex(const std::string& name) const {
  for (std::size_t i = 0; i < links_.size(); ++i)
    if (links_[i].name == name) return i;
  throw InvalidArgument("no joint named '" + name + "' in the chain");
}

Eigen::VectorXd DhChain::lowerLimits() const {
  Eigen::VectorXd v(links_.size());
  for (std::size_t i = 0; i < links_.size(); ++i) v[i] = links_[i].min_rad;
  return v;
}

Eigen::VectorXd DhChain::upperLimits() const {
  Eigen::VectorXd v(links_.size());
  for (std::size_t i = 0; i < links_.size(); ++i) v[i] = links_[i].max_rad;
  return v;
}

bool DhChain::withinLimits(const Eigen::VectorXd& q, double tolerance) const {
  if (q.size() != static_cast<Eigen::Index>(links_.size())) return false;
  for (std::size_t i = 0; i < links_.size(); ++i)
    if (!std::isfinite(q[i]) || q[i] < links_[i].min_rad - tolerance ||
        q[i] > links_[i].max_rad + tolerance)
      return false;
  return true;
}

void DhChain::checkLimits(const Eigen::VectorXd& q) const {
  requireField(q.size() == static_cast<Eigen::Index>(links_.size()), "joint vector size", q.size(),
               "the chain has " + std::to_string(links_.size()) + " joints");
  for (std::size_t i = 0; i < links_.size(); ++i) {
    const DhLink& l = links_[i];
    if (!std::isfinite(q[i]) || q[i] < l.min_rad - 1e-9 || q[i] > l.max_rad + 1e-9) {
      std::ostringstream s;
      s << "joint '" << l.name << "' (" << i << ") = " << fmtDeg(q[i]) << " deg outside ["
        << fmtDeg(l.min_rad) << ", " << fmtDeg(l.max_rad) << "] deg";
      throw InvalidArgument(s.str());
    }
  }
}

Eigen::VectorXd DhChain::clampToLimits(const Eigen::VectorXd& q) const {
  Eigen::VectorXd c = q;
  for (std::size_t i = 0; i < links_.size() && i < static_cast<std::size_t>(q.size()); ++i)
    c[i] = std::min(std::max(q[i], links_[i].min_rad), links_[i].max_rad);
  return c;
}

Eigen::VectorXd DhChain::sampleUniform(Rng& rng) const {
  Eigen::VectorXd q(links_.size());
  for (std::size_t i = 0; i < links_.size(); ++i)
    q[i] = links_[i].min_rad + rng.uniform() * (links_[i].max_rad - links_[i].min_rad);
  return q;
}

Eigen::VectorXd DhChain::midRange() const { return 0.5 * (lowerLimits() + upperLimits()); }

std::vector<Eigen::Isometry3d> DhChain::linkPoses(const Eigen::VectorXd& q) const {
  checkLimits(q);
  return linkPosesUnchecked(q);
}

std::vector<Eigen::Isometry3d> DhChain::linkPosesUnchecked(const Eigen::VectorXd& q) const {
  requireField(q.size() == static_cast<Eigen::Index>(links_.size()), "joint vector size", q.size(),
               "the chain has " + std::to_string(links_.size()) + " joints");
  std::vector<Eigen::Isometry3d> poses;
  poses.reserve(links_.size() + 1);
  Eigen::Isometry3d T = T_base_in_root_;
  poses.push_back(T);
  for (std::size_t i = 0; i < links_.size(); ++i) {
    T = T * links_[i].transform(q[i]);
    poses.push_back(T);
  }
  return poses;
}

Eigen::Isometry3d DhChain::endPose(const Eigen::VectorXd& q) const { return linkPoses(q).back(); }

Eigen::Isometry3d icubRootToDhBase() {
  Eigen::Isometry3d H0 = Eigen::Isometry3d::Identity();
  H0.matrix() << 0, -1, 0, 0,  //
      0, 0, -1, 0,             //
      1, 0, 0, 0,              //
      0, 0, 0, 1;
  return H0;
}

DhChain icubTorsoRightArm() {
  // iCub v1 torso + right arm, iKin's ICubForwardKinematics_right (a, d [m], alpha, offset [rad],
  // limits [deg]); identical to spec/icub_right_arm_dh.json.
  const double h = kPi / 2;
  return DhChain(icubRootToDhBase(),
                 {link("torso_pitch", 0.032, 0.0, h, 0.0, -22.0, 84.0),
                  link("torso_roll", 0.0, -0.0055, h, -h, -39.0, 39.0),
                  link("torso_yaw", -0.0233647, -0.1433, h, -105.0 * kRadPerDeg, -59.0, 59.0),
                  link("shoulder_pitch", 0.0, -0.10774, h, -h, -95.5, 5.0),
                  link("shoulder_roll", 0.0, 0.0, -h, -h, 0.0, 160.8),
                  link("shoulder_yaw", -0.015, -0.15228, -h, -105.0 * kRadPerDeg, -37.0, 90.0),
                  link("elbow", 0.015, 0.0, h, 0.0, 5.5, 106.0),
                  link("wrist_prosup", 0.0, -0.1373, h, -h, -90.0, 90.0),
                  link("wrist_pitch", 0.0, 0.0, h, h, -90.0, 0.0),
                  link("wrist_yaw", 0.0625, 0.016, 0.0, kPi, -20.0, 40.0)});
}

DhChain icubTorsoEye(Eye eye) {
  // iCub v1 torso + head to one eye, iKin's iCubEye: the torso-yaw link differs from the arm
  // chain's (it ends at the neck base); the eye-tilt link carries the ±34 mm half baseline.
  const double h = kPi / 2;
  const double eye_d = eye == Eye::kLeft ? -0.034 : 0.034;
  return DhChain(icubRootToDhBase(), {link("torso_pitch", 0.032, 0.0, h, 0.0, -22.0, 84.0),
                                      link("torso_roll", 0.0, -0.0055, h, -h, -39.0, 39.0),
                                      link("torso_yaw", 0.00231, -0.1933, -h, -h, -59.0, 59.0),
                                      link("neck_pitch", 0.033, 0.0, h, h, -40.0, 30.0),
                                      link("neck_roll", 0.0, 0.001, -h, -h, -70.0, 60.0),
                                      link("neck_yaw", -0.054, 0.0825, -h, h, -55.0, 55.0),
                                      link("eyes_tilt", 0.0, eye_d, -h, 0.0, -35.0, 15.0),
                                      link("eye_version", 0.0, 0.0, h, -h, -50.0, 50.0)});
}

}  // namespace mop::sim
