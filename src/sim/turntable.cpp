#include "mop/sim/turntable.hpp"

#include <chrono>
#include <cmath>
#include <future>
#include <opencv2/core.hpp>
#include <random>
#include <sstream>

#include "mop/core/check.hpp"
#include "mop/core/geometry.hpp"
#include "mop/core/rng.hpp"
#include "mop/sim/texture.hpp"
#include "sensor_noise.hpp"

namespace mop::sim {

namespace {

constexpr std::int32_t kObjectId = 1, kTurntableId = 2, kStandId = 3, kTableId = 4, kBackdropId = 5;
constexpr double kStandBaseHeight = 0.02;  // [m]

Eigen::Isometry3d rotationDeg(const Eigen::Vector3d& r) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(r.z() * kPi / 180, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(r.y() * kPi / 180, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(r.x() * kPi / 180, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return T;
}

Eigen::Isometry3d rotZ(double deg) { return rotationDeg({0, 0, deg}); }

std::shared_ptr<Model> singlePart(const std::string& name, Mesh mesh, const Material& m,
                                  const Eigen::Isometry3d& T = Eigen::Isometry3d::Identity()) {
  auto model = std::make_shared<Model>();
  model->name = name;
  Part p;
  p.name = name;
  p.mesh = std::make_shared<Mesh>(std::move(mesh));
  p.material = m;
  p.T_part_in_model = T;
  model->parts.push_back(std::move(p));
  return model;
}

std::shared_ptr<Texture> noiseTexture(const Rgb& c, float amplitude, float scale,
                                      std::uint64_t seed, int size = 256) {
  auto t = std::make_shared<Texture>();
  t->image = cv::Mat(size, size, CV_8UC3, cv::Scalar(c[2] * 255, c[1] * 255, c[0] * 255));
  drawNoise(t->image, amplitude, scale, seed);
  return t;
}

cv::Mat maskOf(const cv::Mat& ids, std::int32_t id) {
  cv::Mat m;
  cv::compare(ids, cv::Scalar(id), m, cv::CMP_EQ);
  return m;
}

std::uint64_t nameHash(const std::string& s) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
  return h;
}

}  // namespace

void addColorNoise(cv::Mat& img, double sigma, std::uint64_t seed) {
  if (sigma <= 0) return;
  cv::Mat noise(img.size(), CV_16SC3);
  cv::RNG rng(seed | 1);
  rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(sigma));
  cv::Mat wide;
  img.convertTo(wide, CV_16SC3);
  wide += noise;
  wide.convertTo(img, CV_8UC3);
}

TurntableSensor parseTurntableSensor(const std::string& name) {
  if (name == "tof") return TurntableSensor::kTof;
  if (name == "kinect") return TurntableSensor::kKinect;
  throw InvalidArgument("sensor '" + name + "': unknown (known: tof, kinect)");
}

const char* turntableSensorName(TurntableSensor s) {
  return s == TurntableSensor::kKinect ? "kinect" : "tof";
}

std::string TurntableRandomization::list() const {
  std::string out;
  const auto add = [&](bool on, const char* name) {
    if (!on) return;
    if (!out.empty()) out += ",";
    out += name;
  };
  add(lighting, "lighting");
  add(distance, "distance");
  add(elevation, "elevation");
  add(background, "background");
  add(object_color, "object-color");
  add(noise, "noise");
  return out;
}

TurntableRandomization parseTurntableRandomization(const std::string& list) {
  TurntableRandomization r;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty() || item == "none") continue;
    if (item == "all") {
      r.lighting = r.distance = r.elevation = r.background = r.object_color = r.noise = true;
    } else if (item == "lighting") {
      r.lighting = true;
    } else if (item == "distance") {
      r.distance = true;
    } else if (item == "elevation") {
      r.elevation = true;
    } else if (item == "background") {
      r.background = true;
    } else if (item == "object-color") {
      r.object_color = true;
    } else if (item == "noise") {
      r.noise = true;
    } else {
      throw InvalidArgument("randomize '" + item +
                            "': unknown (known: lighting, distance, elevation, background, "
                            "object-color, noise, all, none)");
    }
  }
  return r;
}

void TurntableRigOptions::validate() const {
  auto check = [](const Intrinsics& k, const std::string& name) {
    try {
      k.validate();
    } catch (const InvalidArgument& e) {
      throw InvalidArgument("TurntableRigOptions." + name + ": " + e.what());
    }
  };
  check(color_intrinsics, "color_intrinsics");
  check(tof_intrinsics, "tof_intrinsics");
  requireField(stereo_baseline_m > 0 && stereo_baseline_m < 2,
               "TurntableRigOptions.stereo_baseline_m", stereo_baseline_m, "must be in (0, 2) m");
  requireField(tof_translation_in_left.allFinite() && tof_translation_in_left.norm() < 1,
               "TurntableRigOptions.tof_translation_in_left", tof_translation_in_left.norm(),
               "must be finite, < 1 m");
  requireField(
      tof_rotation_deg_in_left.allFinite() && tof_rotation_deg_in_left.cwiseAbs().maxCoeff() < 30,
      "TurntableRigOptions.tof_rotation_deg_in_left",
      tof_rotation_deg_in_left.cwiseAbs().maxCoeff(), "must be finite, |angle| < 30 deg");
  requireField(camera_distance_m > 0.2 && camera_distance_m < 5,
               "TurntableRigOptions.camera_distance_m", camera_distance_m, "must be in (0.2, 5) m");
  requireField(camera_height_m > -1 && camera_height_m < 3, "TurntableRigOptions.camera_height_m",
               camera_height_m, "must be in (-1, 3) m");
  requireField(std::isfinite(target_height_m), "TurntableRigOptions.target_height_m",
               target_height_m, "must be finite");
  requireField(views >= 1 && views <= 3600, "TurntableRigOptions.views", views,
               "must be in 1..3600");
  requireField(scale > 0.01 && scale <= 4, "TurntableRigOptions.scale", scale,
               "must be in (0.01, 4]");
  requireField(std::lround(tof_intrinsics.width * scale) >= 8 &&
                   std::lround(color_intrinsics.height * scale) >= 8,
               "TurntableRigOptions.scale", scale, "gives images smaller than 8 pixels");
  const auto& rd = randomize.distance_range_m;
  requireField(rd[0] > 0.2 && rd[1] >= rd[0] && rd[1] < 5,
               "TurntableRigOptions.randomize.distance_range_m", rd[0],
               "must be 0.2 < lo <= hi < 5");
  const auto& re = randomize.elevation_range_deg;
  requireField(re[0] > -30 && re[1] >= re[0] && re[1] < 85,
               "TurntableRigOptions.randomize.elevation_range_deg", re[0],
               "must be -30 < lo <= hi < 85");
  const auto& rt = randomize.color_temperature_k;
  requireField(rt[0] >= 1000 && rt[1] >= rt[0] && rt[1] <= 40000,
               "TurntableRigOptions.randomize.color_temperature_k", rt[0],
               "must be 1000 <= lo <= hi <= 40000");
  if (sensor == TurntableSensor::kKinect) kinect.validate();
  requireField(color_noise >= 0 && color_noise < 64, "TurntableRigOptions.color_noise", color_noise,
               "must be in [0, 64)");
  tof.validate();
}

struct TurntableRig::Props {
  std::shared_ptr<Model> turntable, table, backdrop, stand_base, stand_post;
  Eigen::Isometry3d T_left_in_world, T_right_in_world, T_tof_in_world;
  Eigen::Isometry3d T_right_in_left, T_tof_in_left;
  std::vector<Light> lights;
  std::unique_ptr<TofSensor> tof;
  //! Pools for background randomisation (white noise textures, tinted per view through the
  //! material's diffuse colour; a pool, so the renderer uploads each texture once).
  std::vector<std::shared_ptr<Texture>> table_textures, wall_textures;
};

TurntableRig::TurntableRig(const TurntableRigOptions& options, const RendererOptions& renderer)
    : options_(options), props_(std::make_unique<Props>()) {
  options_.validate();
  renderer_ = std::make_unique<Renderer>(renderer);
  Props& p = *props_;
  Material disc;
  disc.diffuse = Rgb(0.22f, 0.22f, 0.24f);
  disc.specular = Rgb(0.05f, 0.05f, 0.05f);
  disc.texture = noiseTexture(Rgb(1, 1, 1), 0.25f, 0.04f, 11);
  p.turntable = singlePart("turntable", makeCylinder(0.2f, 0.03f, 64), disc,
                           Eigen::Isometry3d(Eigen::Translation3d(0, 0, -0.03)));
  Material wood;
  wood.diffuse = Rgb(0.75f, 0.62f, 0.45f);
  wood.texture = noiseTexture(Rgb(1, 1, 1), 0.15f, 0.1f, 12);
  p.table = singlePart("table", makeBox({1.6f, 1.6f, 0.04f}), wood,
                       Eigen::Isometry3d(Eigen::Translation3d(0, 0.1, -0.05)));
  Material wall;
  wall.diffuse = Rgb(0.72f, 0.74f, 0.78f);
  wall.specular = Rgb(0, 0, 0);
  wall.texture = noiseTexture(Rgb(1, 1, 1), 0.06f, 0.2f, 13);
  Eigen::Isometry3d T_wall = rotationDeg({90, 0, 0});
  T_wall.translation() = Eigen::Vector3d(0, 0.75, 0.5);
  p.backdrop = singlePart("backdrop", makeRect(2.4f, 1.8f), wall, T_wall);
  Material stand;
  stand.diffuse = Rgb(0.12f, 0.12f, 0.13f);
  p.stand_base =
      singlePart("stand_base", makeBox({0.06f, 0.05f, static_cast<float>(kStandBaseHeight)}), stand,
                 Eigen::Isometry3d(Eigen::Translation3d(0, 0, kStandBaseHeight / 2)));
  p.stand_post = singlePart("stand_post", makeCylinder(0.004f, 1.0f, 16), stand);
  // Sensor head: left camera looks from (0, -d, h) at the target on the axis.
  p.T_left_in_world =
      lookAt(Eigen::Vector3d(0, -options_.camera_distance_m, options_.camera_height_m),
             Eigen::Vector3d(0, 0, options_.target_height_m));
  Eigen::Isometry3d T_right_in_left =
      rotationDeg({0.0, -0.3, 0.1});  // a real pair is never exactly parallel
  T_right_in_left.translation() = Eigen::Vector3d(options_.stereo_baseline_m, 0, 0);
  p.T_right_in_world = p.T_left_in_world * T_right_in_left;
  Eigen::Isometry3d T_tof_in_left = rotationDeg(options_.tof_rotation_deg_in_left);
  T_tof_in_left.translation() = options_.tof_translation_in_left;
  p.T_tof_in_world = p.T_left_in_world * T_tof_in_left;
  p.T_right_in_left = T_right_in_left;
  p.T_tof_in_left = T_tof_in_left;
  if (options_.sensor == TurntableSensor::kKinect)  // the table top is the support plane z = 0
    p.table = singlePart("table", makeBox({1.6f, 1.6f, 0.04f}), wood,
                         Eigen::Isometry3d(Eigen::Translation3d(0, 0.1, -0.02)));
  if (options_.randomize.background)
    for (int k = 0; k < 8; ++k) {
      p.table_textures.push_back(
          noiseTexture(Rgb(1, 1, 1), 0.05f + 0.05f * k, 0.02f + 0.03f * k, 100 + k));
      p.wall_textures.push_back(
          noiseTexture(Rgb(1, 1, 1), 0.03f + 0.04f * k, 0.05f + 0.05f * k, 200 + k));
    }
  Light key;
  key.vector = Eigen::Vector3d(0.4, 0.6, -0.7);
  key.intensity = 0.65f;
  Light fill;
  fill.vector = Eigen::Vector3d(-0.6, 0.3, -0.4);
  fill.intensity = 0.3f;
  fill.color = Rgb(0.95f, 0.97f, 1.0f);
  p.lights = {key, fill};
  p.tof = std::make_unique<TofSensor>(options_.tof_intrinsics.scaled(options_.scale),
                                      options_.tof_distortion, options_.tof);
}

TurntableRig::~TurntableRig() = default;

Renderer& TurntableRig::renderer() { return *renderer_; }

PinholeCamera TurntableRig::leftCamera() const {
  return PinholeCamera(options_.color_intrinsics.scaled(options_.scale), options_.color_distortion,
                       props_->T_left_in_world);
}
PinholeCamera TurntableRig::rightCamera() const {
  return PinholeCamera(options_.color_intrinsics.scaled(options_.scale), options_.color_distortion,
                       props_->T_right_in_world);
}
PinholeCamera TurntableRig::kinectCamera() const {
  return PinholeCamera(options_.kinect.intrinsics.scaled(options_.scale), Distortion{},
                       props_->T_left_in_world);
}

PinholeCamera TurntableRig::tofCamera() const {
  return PinholeCamera(options_.tof_intrinsics.scaled(options_.scale), options_.tof_distortion,
                       props_->T_tof_in_world);
}

io::DatasetInfo TurntableRig::datasetInfo(const std::string& name) const {
  io::DatasetInfo info;
  info.name = name;
  info.rig = "turntable";
  io::SensorSpec left, right, tof;
  left.camera = leftCamera();
  right.camera = rightCamera();
  tof.kind = io::SensorKind::kDepth;
  tof.camera = tofCamera();
  tof.depth_scale = 2e-4;  // 0.2 mm counts: the whole 7.5 m unambiguous range fits 16 bits
  info.sensors = {{"left", left}, {"right", right}, {"tof", tof}};
  info.fusion_color = "left";
  info.fusion_depth = "tof";
  if (options_.sensor == TurntableSensor::kKinect) {
    io::SensorSpec color, depth;
    color.camera = kinectCamera();
    depth.kind = io::SensorKind::kDepth;
    depth.camera = kinectCamera();
    depth.depth_scale = 1e-3;  // the Kinect's own 16-bit millimetres
    info.sensors = {{"kinect", color}, {"kinect_depth", depth}};
    info.fusion_color.clear();
    info.fusion_depth.clear();
  }
  info.extra = {{"generator", "mop::sim::TurntableRig"},
                {"sensor", turntableSensorName(options_.sensor)},
                {"randomize", options_.randomize.list()},
                {"views_per_object", options_.views},
                {"scale", options_.scale},
                {"tof",
                 {{"relative_noise", options_.tof.relative_noise},
                  {"min_amplitude", options_.tof.min_amplitude},
                  {"modulation_frequency_hz", options_.tof.modulation_frequency_hz},
                  {"supersample", options_.tof.supersample}}},
                {"color_noise", options_.color_noise}};
  return info;
}

Eigen::Isometry3d TurntableRig::restingPose(const ObjectEntry& object) const {
  if (object.support != "stand") return Eigen::Isometry3d::Identity();
  // Long axis (model x) tilted 75° up, leaning away from the head (+y at angle 0), the flat side
  // (model z) facing the head; lowest point on the stand's base, above the axis.
  const Eigen::Isometry3d R = rotationDeg({0, 0, 90}) * rotationDeg({0, -75, 0});
  Eigen::Vector3d lowest(0, 0, std::numeric_limits<double>::infinity());
  for (const auto& part : object.model->parts)
    for (const auto& v : part.mesh->positions) {
      const Eigen::Vector3d q = R * (part.T_part_in_model * v.cast<double>());
      if (q.z() < lowest.z()) lowest = q;
    }
  Eigen::Isometry3d T = R;
  T.translation() = Eigen::Vector3d(-lowest.x(), -lowest.y() - 0.01, kStandBaseHeight - lowest.z());
  return T;
}

namespace {

//! An approximate sRGB colour of a black body at `kelvin` (piecewise fit to the Planckian
//! locus, normalised to a maximum of 1).
Rgb blackBodyColor(double kelvin) {
  const double t = kelvin / 100.0;
  const auto clamp01 = [](double v) { return std::min(1.0, std::max(0.0, v)); };
  const double r = t <= 66 ? 1.0 : clamp01(1.2929 * std::pow(t - 60, -0.1332));
  const double g = t <= 66 ? clamp01(0.3901 * std::log(t) - 0.6318)
                           : clamp01(1.1298 * std::pow(t - 60, -0.0755));
  const double b = t >= 66 ? 1.0 : t <= 19 ? 0.0 : clamp01(0.5432 * std::log(t - 10) - 1.1963);
  const double m = std::max({r, g, b, 1e-6});
  return Rgb(static_cast<float>(r / m), static_cast<float>(g / m), static_cast<float>(b / m));
}

//! A random colour in HSV with value in [v_lo, v_hi] and saturation up to s_hi.
Rgb randomColor(std::mt19937_64& rng, double s_hi, double v_lo, double v_hi) {
  std::uniform_real_distribution<double> u(0, 1);
  const double h = 6 * u(rng), sat = s_hi * u(rng), v = v_lo + (v_hi - v_lo) * u(rng);
  const double c = v * sat, x = c * (1 - std::abs(std::fmod(h, 2.0) - 1)), m = v - c;
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h) % 6) {
    case 0:
      r = c, g = x;
      break;
    case 1:
      r = x, g = c;
      break;
    case 2:
      g = c, b = x;
      break;
    case 3:
      g = x, b = c;
      break;
    case 4:
      r = x, b = c;
      break;
    default:
      r = c, b = x;
      break;
  }
  return Rgb(static_cast<float>(r + m), static_cast<float>(g + m), static_cast<float>(b + m));
}

//! A copy of `model` whose parts' albedo is tinted per channel and brightened or darkened (meshes
//! and textures shared).
std::shared_ptr<Model> tinted(const Model& model, const Rgb& tint) {
  auto out = std::make_shared<Model>(model);
  for (auto& part : out->parts)
    part.material.diffuse = part.material.diffuse.cwiseProduct(tint).cwiseMin(1.0f);
  return out;
}

}  // namespace

namespace {

// Every randomised quantity has its own stream of the view's seed, so switching one
// randomisation on or off leaves the others' draws unchanged (ablations compare like with like).
std::mt19937_64 viewStream(std::uint64_t seed, std::uint64_t k) {
  return std::mt19937_64(deriveSeed(seed, 100 + k));
}
double uniformIn(std::mt19937_64& g, double lo, double hi) {
  std::uniform_real_distribution<double> u01(0, 1);
  return lo + (hi - lo) * u01(g);
}

}  // namespace

Eigen::Isometry3d TurntableRig::headPose(std::uint64_t seed) const {
  const TurntableRandomization& rz = options_.randomize;
  if (!rz.distance && !rz.elevation) return props_->T_left_in_world;
  const Eigen::Vector3d target(0, 0, options_.target_height_m);
  const Eigen::Vector3d eye0(0, -options_.camera_distance_m, options_.camera_height_m);
  double range = (eye0 - target).norm();
  double elevation = std::atan2(eye0.z() - target.z(), options_.camera_distance_m);
  auto gd = viewStream(seed, 1), ge = viewStream(seed, 2);
  if (rz.distance) range = uniformIn(gd, rz.distance_range_m[0], rz.distance_range_m[1]);
  if (rz.elevation)
    elevation = uniformIn(ge, rz.elevation_range_deg[0], rz.elevation_range_deg[1]) * kPi / 180;
  const Eigen::Vector3d eye =
      target + range * Eigen::Vector3d(0, -std::cos(elevation), std::sin(elevation));
  return lookAt(eye, target);
}

Scene TurntableRig::sceneOf(const ObjectEntry& object, const Eigen::Isometry3d& T_object_in_world,
                            const Eigen::Isometry3d& T_table_rot, std::uint64_t seed) const {
  const Props& p = *props_;
  const TurntableRandomization& rz = options_.randomize;
  Scene scene;
  scene.lights = p.lights;
  scene.ambient = Rgb(0.32f, 0.32f, 0.33f);
  if (rz.lighting) {
    auto g = viewStream(seed, 3);
    const double az = uniformIn(g, 0, 2 * kPi), el = uniformIn(g, 25, 80) * kPi / 180;
    const Rgb white =
        blackBodyColor(uniformIn(g, rz.color_temperature_k[0], rz.color_temperature_k[1]));
    Light key, fill;
    key.vector =
        -Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    key.intensity = static_cast<float>(uniformIn(g, 0.35, 0.95));
    key.color = white;
    const double faz = az + kPi + uniformIn(g, -0.8, 0.8), fel = uniformIn(g, 20, 60) * kPi / 180;
    fill.vector = -Eigen::Vector3d(std::cos(fel) * std::cos(faz), std::cos(fel) * std::sin(faz),
                                   std::sin(fel));
    fill.intensity = static_cast<float>(uniformIn(g, 0.05, 0.4));
    fill.color = white;
    scene.lights = {key, fill};
    const float amb = static_cast<float>(uniformIn(g, 0.18, 0.45));
    scene.ambient = amb * white;
  }
  scene.background.color = Rgb(0.5f, 0.5f, 0.5f);
  std::shared_ptr<const Model> model = object.model;
  if (rz.object_color) {
    auto g = viewStream(seed, 4);
    const double brightness = uniformIn(g, 0.7, 1.3);
    Rgb tint;
    for (int c = 0; c < 3; ++c) tint[c] = static_cast<float>(brightness * uniformIn(g, 0.8, 1.2));
    model = tinted(*object.model, tint);
  }
  scene.objects.push_back({model, T_object_in_world, kObjectId});
  const bool kinect = options_.sensor == TurntableSensor::kKinect;
  if (!kinect) scene.objects.push_back({p.turntable, T_table_rot, kTurntableId});
  std::shared_ptr<const Model> table = p.table, wall = p.backdrop;
  if (rz.background) {
    auto g = viewStream(seed, 5);
    auto t = std::make_shared<Model>(*p.table);
    t->parts[0].material.diffuse = randomColor(g, 0.6, 0.2, 0.95);
    t->parts[0].material.texture =
        p.table_textures[static_cast<std::size_t>(g() % p.table_textures.size())];
    auto w = std::make_shared<Model>(*p.backdrop);
    w->parts[0].material.diffuse = randomColor(g, 0.5, 0.25, 0.95);
    w->parts[0].material.texture =
        p.wall_textures[static_cast<std::size_t>(g() % p.wall_textures.size())];
    scene.background.color = randomColor(g, 0.3, 0.1, 0.9);
    table = t;
    wall = w;
  }
  scene.objects.push_back({table, Eigen::Isometry3d::Identity(), kTableId});
  scene.objects.push_back({wall, Eigen::Isometry3d::Identity(), kBackdropId});
  if (object.support == "stand") {
    // Base under the lowest point (restingPose puts it at (0, -0.01, base top)); a post behind
    // the object up to 60 % of its height, where the leaning object rests against it.
    const double h = object.model->bounds().sizes().x() * std::sin(75 * kPi / 180);
    scene.objects.push_back({p.stand_base, T_table_rot, kStandId});
    auto post = std::make_shared<Model>(*p.stand_post);
    Mesh m = *post->parts[0].mesh;
    m.transform(Eigen::Affine3f(Eigen::Scaling(1.0f, 1.0f, static_cast<float>(0.6 * h))));
    post->parts[0].mesh = std::make_shared<Mesh>(std::move(m));
    Eigen::Isometry3d T_post = Eigen::Isometry3d::Identity();
    T_post.translation() =
        Eigen::Vector3d(0, -0.01 + 0.6 * h / std::tan(75 * kPi / 180) + 0.012, 0);
    scene.objects.push_back({post, T_table_rot * T_post, kStandId});
  }
  return scene;
}

TurntableView TurntableRig::renderView(const ObjectEntry& object, int index, std::uint64_t seed) {
  if (!object.model)
    throw InvalidArgument("TurntableRig::renderView: object '" + object.name + "' has no model");
  requireField(index >= 0 && index < options_.views, "TurntableRig::renderView index", index,
               "must be in 0..views-1");
  const Props& p = *props_;
  const TurntableRandomization& rz = options_.randomize;
  TurntableView view;
  view.index = index;
  view.angle_deg = 360.0 * index / options_.views;
  const Eigen::Isometry3d T_table_rot = rotZ(view.angle_deg);
  const Eigen::Isometry3d T_rest = restingPose(object);
  view.T_object_in_world = T_table_rot * T_rest;
  view.T_head_in_world = headPose(seed);
  const Scene scene = sceneOf(object, view.T_object_in_world, T_table_rot, seed);
  const bool kinect = options_.sensor == TurntableSensor::kKinect;
  view.triangles = scene.triangleCount();

  double noise_factor = 1.0, color_noise = options_.color_noise;
  if (rz.noise) {
    auto g = viewStream(seed, 6);
    noise_factor = uniformIn(g, 0.6, 1.8);
    color_noise = options_.color_noise * uniformIn(g, 0.5, 2.5);
  }
  if (kinect) {
    KinectOptions ko = options_.kinect;
    ko.intrinsics = ko.intrinsics.scaled(options_.scale);
    ko.disparity_noise_px *= noise_factor;
    ko.color_noise = color_noise;
    const KinectSensor sensor(ko);
    view.kinect = sensor.render(*renderer_, scene, view.T_head_in_world, deriveSeed(seed, 4));
    view.kinect_mask = maskOf(view.kinect.object_id, kObjectId);
    return view;
  }
  const Eigen::Isometry3d T_left = view.T_head_in_world;
  RenderOutputs color_out;
  color_out.depth = false;
  const PinholeCamera left(options_.color_intrinsics.scaled(options_.scale),
                           options_.color_distortion, T_left);
  const PinholeCamera right(options_.color_intrinsics.scaled(options_.scale),
                            options_.color_distortion, T_left * p.T_right_in_left);
  const RenderResult L = renderer_->render(scene, left, color_out);
  const RenderResult R = renderer_->render(scene, right, color_out);
  view.left = L.color;
  view.right = R.color;
  addColorNoise(view.left, color_noise, deriveSeed(seed, 1));
  addColorNoise(view.right, color_noise, deriveSeed(seed, 2));
  view.left_mask = maskOf(L.object_id, kObjectId);
  view.right_mask = maskOf(R.object_id, kObjectId);
  if (rz.noise) {
    TofOptions to = options_.tof;
    to.relative_noise *= noise_factor;
    const TofSensor tof(options_.tof_intrinsics.scaled(options_.scale), options_.tof_distortion,
                        to);
    view.tof = tof.render(*renderer_, scene, T_left * p.T_tof_in_left, deriveSeed(seed, 3));
  } else {
    view.tof = p.tof->render(*renderer_, scene, T_left * p.T_tof_in_left, deriveSeed(seed, 3));
  }
  view.tof_mask = maskOf(view.tof.object_id, kObjectId);
  return view;
}

Json TurntableRunSummary::toJson() const {
  return {{"objects", objects},
          {"views_written", views_written},
          {"views_skipped", views_skipped},
          {"seconds", seconds}};
}

TurntableRunSummary writeTurntableDataset(const Json& doc, const std::string& base_dir,
                                          const std::string& out_dir,
                                          const TurntableRigOptions& rig_options,
                                          std::uint64_t seed,
                                          const ProgressOptions& progress_options) {
  const auto t0 = std::chrono::steady_clock::now();
  rig_options.validate();
  // Validate the whole document (structure) before touching the output directory.
  if (!doc.is_object() || !doc.contains("objects") || !doc["objects"].is_array() ||
      doc["objects"].empty())
    throw IoError(base_dir.empty() ? "object set" : base_dir, "object set has no 'objects'");
  {
    const ObjectSet check = objectSetFromJson(
        doc, "object set '" + doc.value("name", std::string("?")) + "'", base_dir);
    (void)check;
  }
  TurntableRig rig(rig_options);
  io::DatasetInfo info = rig.datasetInfo(doc.value("name", std::string("turntable")));
  info.extra["seed"] = seed;
  for (const auto& oj : doc["objects"]) {
    const std::string name = oj.at("name").get<std::string>();
    const std::string category = oj.value("category", name);
    io::CategorySpec* cat = nullptr;
    for (auto& c : info.categories)
      if (c.name == category) cat = &c;
    if (!cat) {
      info.categories.push_back({category, {}});
      cat = &info.categories.back();
    }
    cat->instances.push_back({name, Json{{"object", oj}}});
  }
  // PNG level 1: lossless like every level, and encoding the noisy colour images at the default
  // level 3 took more CPU than rendering them (zlib was ~45 % of a run's profile); level 1
  // files are ~5 % larger.
  io::DatasetWriterOptions write_options;
  write_options.png_compression = 1;
  io::DatasetWriter writer(out_dir, info, write_options);
  TurntableRunSummary summary;
  const int V = rig_options.views;
  Progress progress("turntable views", doc["objects"].size() * static_cast<std::size_t>(V),
                    progress_options);
  std::future<void> pending;
  for (const auto& oj : doc["objects"]) {
    const std::string name = oj.at("name").get<std::string>();
    const std::string category = oj.value("category", name);
    std::vector<int> todo;
    for (int v = 0; v < V; ++v)
      if (!writer.hasView({category, name, v})) todo.push_back(v);
    summary.views_skipped += static_cast<std::size_t>(V) - todo.size();
    progress.advance(static_cast<std::size_t>(V) - todo.size());
    ++summary.objects;
    if (todo.empty()) continue;
    const ObjectEntry object = objectFromJson(oj, "object set", base_dir);
    for (int v : todo) {
      const std::uint64_t view_seed =
          deriveSeed(seed, nameHash(category + "/" + name) * 4099 + static_cast<std::uint64_t>(v));
      TurntableView tv = rig.renderView(object, v, view_seed);
      io::ViewRecord rec;
      rec.key = {category, name, v};
      if (rig_options.sensor == TurntableSensor::kKinect) {
        rec.color["kinect"] = std::move(tv.kinect.color);
        rec.mask["kinect"] = std::move(tv.kinect_mask);
        rec.depth["kinect_depth"] = std::move(tv.kinect.depth);
      } else {
        rec.color["left"] = std::move(tv.left);
        rec.color["right"] = std::move(tv.right);
        rec.mask["left"] = std::move(tv.left_mask);
        rec.mask["right"] = std::move(tv.right_mask);
        rec.depth["tof"] = std::move(tv.tof.depth);
        rec.mask["tof"] = std::move(tv.tof_mask);
      }
      if (rig_options.randomize.distance || rig_options.randomize.elevation) {
        // The head moved: every sensor's pose of this view (the rig's relative calibration holds).
        const Eigen::Isometry3d T_head_from_default =
            tv.T_head_in_world * rig.leftCamera().T_camera_in_world().inverse();
        for (const auto& [name, spec] : info.sensors)
          rec.T_camera_in_world[name] = T_head_from_default * spec.camera.T_camera_in_world();
      }
      rec.T_object_in_world = tv.T_object_in_world;
      rec.turntable_angle_deg = tv.angle_deg;
      rec.extra = {{"seed", view_seed}, {"triangles", tv.triangles}};
      // Encode and write on a second thread while the next view renders.
      if (pending.valid()) pending.get();
      pending = std::async(std::launch::async, [&writer, &progress, r = std::move(rec)]() {
        writer.writeView(r);
        progress.advance();
      });
      ++summary.views_written;
    }
  }
  if (pending.valid()) pending.get();
  progress.finish();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

}  // namespace mop::sim
