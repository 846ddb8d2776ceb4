#include "mop/sim/inhand_rig.hpp"

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/core/geometry.hpp"
#include "mop/core/rng.hpp"
#include "mop/sim/mesh.hpp"
#include "mop/sim/renderer.hpp"
#include "mop/sim/texture.hpp"

namespace mop::sim {

namespace {
constexpr std::int32_t kObjectId = 1, kRobotId = 2, kEnvironmentId = 3;

Material plastic(const Rgb& c, float spec = 0.15f, float shin = 25.0f) {
  Material m;
  m.diffuse = c;
  m.specular = Rgb::Constant(spec);
  m.shininess = shin;
  return m;
}

Part part(const std::string& name, Mesh mesh, const Material& mat,
          const Eigen::Isometry3d& T = Eigen::Isometry3d::Identity()) {
  Part p;
  p.name = name;
  p.mesh = std::make_shared<Mesh>(std::move(mesh));
  p.material = mat;
  p.T_part_in_model = T;
  return p;
}

std::shared_ptr<Model> single(const std::string& name, Part p) {
  auto m = std::make_shared<Model>();
  m->name = name;
  m->parts.push_back(std::move(p));
  return m;
}

Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

//! Frame at `a` with z along b - a (for a cylinder of base a reaching b).
Eigen::Isometry3d along(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d z = (b - a).normalized();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), z).toRotationMatrix();
  T.translation() = a;
  return T;
}

std::shared_ptr<const Texture> woodTexture() {
  auto t = std::make_shared<Texture>();
  t->image = cv::Mat(256, 256, CV_8UC3, cv::Scalar(60, 110, 160));
  drawStripes(t->image,
              {Rgb(0.62f, 0.43f, 0.25f), Rgb(0.55f, 0.37f, 0.21f), Rgb(0.66f, 0.47f, 0.28f)}, 23,
              3.0f);
  drawNoise(t->image, 0.12f, 0.03f, 11);
  return t;
}

std::shared_ptr<const Texture> wallTexture() {
  auto t = std::make_shared<Texture>();
  t->image = cv::Mat(512, 512, CV_8UC3);
  drawRect(t->image, {0, 0, 1, 1}, Rgb(0.82f, 0.80f, 0.74f));
  drawNoise(t->image, 0.06f, 0.02f, 21);
  // Posters and a notice board: coloured clutter for the figure/ground models of sec. 3.1.2.
  drawRect(t->image, {0.08f, 0.18f, 0.30f, 0.52f}, Rgb(0.20f, 0.35f, 0.60f));
  drawTextBlocks(t->image, {0.10f, 0.22f, 0.28f, 0.48f}, Rgb(0.9f, 0.9f, 0.85f), 6, 5);
  drawRect(t->image, {0.42f, 0.25f, 0.58f, 0.45f}, Rgb(0.75f, 0.55f, 0.20f));
  drawEllipse(t->image, 0.5f, 0.35f, 0.05f, 0.06f, Rgb(0.55f, 0.15f, 0.12f));
  drawRect(t->image, {0.66f, 0.12f, 0.92f, 0.40f}, Rgb(0.55f, 0.42f, 0.30f));
  drawTextBlocks(t->image, {0.68f, 0.15f, 0.90f, 0.37f}, Rgb(0.95f, 0.95f, 0.95f), 5, 9);
  drawStripes(t->image, {Rgb(0.72f, 0.70f, 0.64f), Rgb(0.78f, 0.76f, 0.70f)}, 4, 90.0f,
              {0, 0.62f, 1, 1});
  return t;
}

//! Half extents of an axis-aligned box of half sizes h rotated by R, along the target axes.
Eigen::Vector3d rotatedHalfExtent(const Eigen::Matrix3d& R, const Eigen::Vector3d& h) {
  return R.cwiseAbs() * h;
}
}  // namespace

void InHandRigOptions::validate() const {
  geometry.validate();
  requireField(palm_gap_m >= 0 && palm_gap_m < 0.1, "InHandRigOptions.palm_gap_m", palm_gap_m,
               "must be in [0, 0.1) m");
  requireField(pixel_noise_sigma >= 0 && pixel_noise_sigma < 100,
               "InHandRigOptions.pixel_noise_sigma", pixel_noise_sigma,
               "must be in [0, 100) levels");
  requireField(blur_sigma_px >= 0 && blur_sigma_px < 10, "InHandRigOptions.blur_sigma_px",
               blur_sigma_px, "must be in [0, 10) px");
  requireField(encoder_noise_deg >= 0 && encoder_noise_deg < 20,
               "InHandRigOptions.encoder_noise_deg", encoder_noise_deg, "must be in [0, 20) deg");
}

struct InHandRig::Impl {
  std::unique_ptr<Renderer> renderer;
  std::shared_ptr<const Model> object;
  Eigen::Vector3d object_center = Eigen::Vector3d::Zero();  // bbox centre in the model frame
  std::shared_ptr<Model> hand;
  std::shared_ptr<Model> upper_arm, forearm, shoulder, elbow, torso;
  std::shared_ptr<Model> environment;
  Eigen::Isometry3d T_head0_in_root = Eigen::Isometry3d::Identity();
};

InHandRig::InHandRig(const InHandRigOptions& options)
    : options_(options), impl_(std::make_unique<Impl>()) {
  options_.validate();
  geometry_ = std::make_unique<InHandGeometry>(options_.geometry);
  impl_->renderer = std::make_unique<Renderer>();

  // Robot: iCub covers are light grey plastic, the hands dark grey.
  const Material cover = plastic(Rgb(0.82f, 0.82f, 0.80f), 0.25f, 30.0f);
  const Material skin = plastic(Rgb(0.22f, 0.22f, 0.24f), 0.1f, 12.0f);
  const DhChain& arm = geometry_->arm();
  const auto P0 = arm.linkPoses(arm.midRange());
  const double upper = (P0[6].translation() - P0[5].translation()).norm();
  const double fore = (P0[9].translation() - P0[7].translation()).norm();
  impl_->upper_arm = single(
      "upper_arm", part("upper_arm", makeCylinder(0.028f, static_cast<float>(upper), 24), cover));
  impl_->forearm =
      single("forearm", part("forearm", makeCylinder(0.024f, static_cast<float>(fore), 24), cover));
  impl_->shoulder =
      single("shoulder",
             part("shoulder", makeEllipsoid(Eigen::Vector3f::Constant(0.034f), 20, 10), cover));
  impl_->elbow = single(
      "elbow", part("elbow", makeEllipsoid(Eigen::Vector3f::Constant(0.029f), 20, 10), cover));
  // Torso at zero torso joints, in the root frame (x behind, y right, z up).
  auto torso = std::make_shared<Model>();
  torso->name = "torso";
  torso->parts.push_back(
      part("chest", makeBox(Eigen::Vector3f(0.10f, 0.17f, 0.20f)), cover, at(0.0, 0.0, 0.14)));
  torso->parts.push_back(
      part("waist", makeBox(Eigen::Vector3f(0.09f, 0.13f, 0.08f)), skin, at(0.0, 0.0, 0.01)));
  torso->parts.push_back(part("neck", makeCylinder(0.025f, 0.07f, 20), skin, at(0.0, 0.0, 0.24)));
  impl_->torso = torso;
  {
    Eigen::VectorXd qe = Eigen::VectorXd::Zero(8);
    impl_->T_head0_in_root = icubTorsoEye(options_.geometry.main_eye).linkPosesUnchecked(qe)[3];
  }
  // Environment: a wooden table in front of the robot and walls with posters.
  if (options_.draw_environment) {
    auto env = std::make_shared<Model>();
    env->name = "environment";
    Material wood = plastic(Rgb(1, 1, 1), 0.12f, 20.0f);
    wood.texture = woodTexture();
    env->parts.push_back(
        part("table", makeBox(Eigen::Vector3f(0.8f, 1.4f, 0.03f)), wood, at(-0.58, 0.0, -0.145)));
    Material wall = plastic(Rgb(1, 1, 1), 0.02f, 5.0f);
    wall.texture = wallTexture();
    env->parts.push_back(
        part("front_wall", makeBox(Eigen::Vector3f(0.02f, 4.0f, 2.6f)), wall, at(-1.6, 0.0, 0.4)));
    Material side = plastic(Rgb(0.70f, 0.74f, 0.78f), 0.02f, 5.0f);
    env->parts.push_back(
        part("side_wall", makeBox(Eigen::Vector3f(3.2f, 0.02f, 2.6f)), side, at(-0.4, 1.6, 0.4)));
    env->parts.push_back(part("floor", makeBox(Eigen::Vector3f(3.2f, 4.0f, 0.02f)),
                              plastic(Rgb(0.35f, 0.33f, 0.30f)), at(-0.4, 0.0, -0.75)));
    impl_->environment = env;
  }
}

InHandRig::~InHandRig() = default;

void InHandRig::setObject(std::shared_ptr<const Model> model) {
  if (!model || model->parts.empty()) throw DataError("in-hand rig: the object model has no parts");
  const Eigen::AlignedBox3d b = model->bounds();
  if (b.isEmpty()) throw DataError("in-hand rig: object '" + model->name + "' has empty bounds");
  impl_->object = model;
  impl_->object_center = b.center();
  const Eigen::Vector3d h = 0.5 * b.sizes();
  // Offset of the object centre from the palm: its half extent along N_z plus a gap.
  InHandGeometryOptions go = options_.geometry;
  go.object_offset_m = 0.0;
  const InHandGeometry probe(go);
  const Eigen::Vector3d hN = rotatedHalfExtent(probe.R_object_in_N(), h);
  go.object_offset_m = options_.palm_gap_m + hN.z();
  geometry_ = std::make_unique<InHandGeometry>(go);

  // Hand in the palm frame (x to the fingers, z out of the palm, y to the little finger):
  // palm, four fingers curled up around the object's far end, a short thumb on the -y side.
  const Material skin = plastic(Rgb(0.22f, 0.22f, 0.24f), 0.1f, 12.0f);
  auto hand = std::make_shared<Model>();
  hand->name = "hand";
  hand->parts.push_back(part("palm", makeBox(Eigen::Vector3f(0.09f, 0.055f, 0.022f)), skin,
                             at(-0.0175, 0.0, -0.011)));
  hand->parts.push_back(
      part("wrist", makeCylinder(0.022f, 0.03f, 20), skin,
           along(Eigen::Vector3d(-0.0625, 0, -0.016), Eigen::Vector3d(-0.0925, 0, -0.016))));
  const double x_edge = std::max(0.0275, hN.x() + 0.002);
  const double reach = std::min(0.045, std::max(0.015, 0.7 * 2.0 * hN.z()));
  const double ys[4] = {0.0195, 0.0065, -0.0065, -0.0195};
  for (int f = 0; f < 4; ++f) {
    const double len = x_edge + 0.006 - 0.0275;
    hand->parts.push_back(
        part("finger" + std::to_string(f) + "_base",
             makeBox(Eigen::Vector3f(static_cast<float>(len + 0.006), 0.0115f, 0.012f)), skin,
             at(0.0275 + len / 2, ys[f], -0.006)));
    hand->parts.push_back(part("finger" + std::to_string(f) + "_tip",
                               makeBox(Eigen::Vector3f(0.011f, 0.0115f, static_cast<float>(reach))),
                               skin, at(x_edge + 0.0115, ys[f], reach / 2 - 0.006)));
  }
  const double y_thumb = -std::max(0.0335, hN.y() + 0.008);
  hand->parts.push_back(part("thumb", makeBox(Eigen::Vector3f(0.014f, 0.013f, 0.024f)), skin,
                             at(-0.02, y_thumb, 0.008)));
  impl_->hand = hand;
}

std::size_t InHandRig::triangleCount() const {
  std::size_t n = 0;
  for (const auto& m :
       {std::shared_ptr<const Model>(impl_->object), std::shared_ptr<const Model>(impl_->hand),
        std::shared_ptr<const Model>(impl_->upper_arm),
        std::shared_ptr<const Model>(impl_->forearm), std::shared_ptr<const Model>(impl_->shoulder),
        std::shared_ptr<const Model>(impl_->elbow), std::shared_ptr<const Model>(impl_->torso),
        std::shared_ptr<const Model>(impl_->environment)})
    if (m) n += m->triangleCount();
  return n;
}

void InHandRig::addRobot(Scene& scene, const InHandState& s) const {
  const auto& P = s.link_poses;
  scene.objects.push_back({impl_->hand, s.T_palm_in_root, kRobotId});
  scene.objects.push_back(
      {impl_->upper_arm, along(P[5].translation(), P[6].translation()), kRobotId});
  scene.objects.push_back(
      {impl_->forearm, along(P[7].translation(), P[9].translation()), kRobotId});
  scene.objects.push_back(
      {impl_->shoulder, at(P[4].translation().x(), P[4].translation().y(), P[4].translation().z()),
       kRobotId});
  scene.objects.push_back(
      {impl_->elbow, at(P[6].translation().x(), P[6].translation().y(), P[6].translation().z()),
       kRobotId});
  scene.objects.push_back(
      {impl_->torso, s.T_head_in_root * impl_->T_head0_in_root.inverse(), kRobotId});
}

cv::Mat InHandRig::selfMask(const Eigen::VectorXd& q) {
  if (!impl_->object) throw DataError("in-hand rig: no object in the hand (call setObject first)");
  const InHandState s = geometry_->evaluate(q);  // checks the joint limits
  Scene scene;
  addRobot(scene, s);
  RenderOutputs ids;
  ids.color = false;
  ids.depth = false;
  const RenderResult r = impl_->renderer->render(scene, s.main_camera, ids);
  cv::Mat mask(r.object_id.size(), CV_8UC1);
  for (int y = 0; y < r.object_id.rows; ++y) {
    const std::int32_t* id = r.object_id.ptr<std::int32_t>(y);
    std::uint8_t* m = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < r.object_id.cols; ++x) m[x] = id[x] == kRobotId ? 255 : 0;
  }
  return mask;
}

InHandView InHandRig::render(const Eigen::VectorXd& q, std::uint64_t seed) {
  if (!impl_->object) throw DataError("in-hand rig: no object in the hand (call setObject first)");
  InHandView v;
  v.q = q;
  v.state = geometry_->evaluate(q);  // checks the joint limits
  const InHandState& s = v.state;
  v.T_model_in_root = s.T_object_in_root * Eigen::Translation3d(-impl_->object_center);

  Scene scene;
  scene.objects.push_back({impl_->object, v.T_model_in_root, kObjectId});
  if (options_.draw_robot) addRobot(scene, s);
  if (impl_->environment)
    scene.objects.push_back({impl_->environment, Eigen::Isometry3d::Identity(), kEnvironmentId});
  // Ceiling light from above and behind the robot plus a weaker fill from its left.
  scene.lights.clear();
  Light key;
  key.vector =
      Eigen::Vector3d(-0.6, 0.25, -1.0);  // travels forward and down: lit from behind the robot
  key.intensity = 0.75f;
  Light fill;
  fill.vector = Eigen::Vector3d(0.3, 1.0, -0.3);
  fill.intensity = 0.3f;
  scene.lights = {key, fill};
  scene.ambient = Rgb(0.32f, 0.32f, 0.32f);
  scene.background.color = Rgb(0.25f, 0.25f, 0.27f);

  RenderOutputs main_out;
  const RenderResult r = impl_->renderer->render(scene, s.main_camera, main_out);
  v.depth = r.depth;
  v.mask = cv::Mat(r.object_id.size(), CV_8UC1);
  v.robot_mask = cv::Mat(r.object_id.size(), CV_8UC1);
  for (int y = 0; y < r.object_id.rows; ++y) {
    const std::int32_t* id = r.object_id.ptr<std::int32_t>(y);
    std::uint8_t* m = v.mask.ptr<std::uint8_t>(y);
    std::uint8_t* b = v.robot_mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < r.object_id.cols; ++x) {
      m[x] = id[x] == kObjectId ? 255 : 0;
      b[x] = id[x] == kRobotId ? 255 : 0;
    }
  }
  v.object_pixels = static_cast<std::size_t>(cv::countNonZero(v.mask));

  // Sensor model: optics blur, then Gaussian noise per channel (seeded).
  cv::RNG noise(deriveSeed(seed, 0xc0105));
  auto sensor = [&](const cv::Mat& clean) {
    cv::Mat img;
    if (options_.blur_sigma_px > 0)
      cv::GaussianBlur(clean, img, cv::Size(0, 0), options_.blur_sigma_px);
    else
      img = clean.clone();
    if (options_.pixel_noise_sigma > 0) {
      cv::Mat n(img.size(), CV_16SC3);
      noise.fill(n, cv::RNG::NORMAL, cv::Scalar::all(0),
                 cv::Scalar::all(options_.pixel_noise_sigma));
      cv::Mat sum;
      img.convertTo(sum, CV_16SC3);
      sum += n;
      sum.convertTo(img, CV_8UC3);  // saturates to [0, 255]
    }
    return img;
  };
  v.color = sensor(r.color);
  if (options_.render_second_eye) {
    RenderOutputs color_only;
    color_only.depth = false;
    color_only.object_id = false;
    v.second_color = sensor(impl_->renderer->render(scene, s.second_camera, color_only).color);
  }

  // Encoder readings.
  Rng enc(deriveSeed(seed, 0xe4c0d));
  v.q_reported = q;
  if (options_.encoder_noise_deg > 0)
    for (Eigen::Index i = 0; i < q.size(); ++i)
      v.q_reported[i] += enc.normal(0.0, options_.encoder_noise_deg * kRadPerDeg);
  v.reported_viewpoint = viewpointFromGaze(geometry_->gazeInHand(v.q_reported));
  return v;
}

Json InHandView::extraJson(const DhChain& arm) const {
  auto degs = [](const Eigen::VectorXd& x) {
    Json a = Json::array();
    for (Eigen::Index i = 0; i < x.size(); ++i) a.push_back(x[i] / kRadPerDeg);
    return a;
  };
  auto vp = [](const Viewpoint& p) {
    return Json{{"theta_deg", p.thetaDeg()}, {"phi_deg", p.phiDeg()}};
  };
  return {{"joint_names", arm.jointNames()},
          {"joints_deg", degs(q)},
          {"joints_reported_deg", degs(q_reported)},
          {"viewpoint", vp(state.viewpoint)},
          {"viewpoint_reported", vp(reported_viewpoint)},
          {"object_viewpoint", vp(state.object_viewpoint)},
          {"T_palm_in_world", mop::toJson(state.T_palm_in_root)},
          {"T_hand_N_in_world", mop::toJson(state.T_N_in_root)},
          {"eye_in_world",
           Json::array({state.eye_in_root.x(), state.eye_in_root.y(), state.eye_in_root.z()})},
          {"view_distance_m", state.view_distance_m},
          {"object_pixels", object_pixels}};
}

}  // namespace mop::sim
