// The rendered in-hand environment (sec. 3.1-3.3 on mop::sim's iCub rig).

#include "mop/active/sim_environment.hpp"

#include <algorithm>
#include <cmath>

#include "mop/active/keyframe_feature.hpp"
#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/core/rng.hpp"
#include "mop/features/color_histogram.hpp"
#include "mop/segment/inhand_segmenter.hpp"
#include "mop/sim/inhand_geometry.hpp"
#include "mop/sim/inhand_rig.hpp"

namespace mop::active {

void SimEnvironmentOptions::validate() const {
  requireField(grasp_rotation_deg.allFinite(), "grasp_rotation_deg", "non-finite",
               "must be finite");
  requireField(encoder_noise_deg >= 0 && encoder_noise_deg <= 10, "encoder_noise_deg",
               encoder_noise_deg, "must be in [0, 10] [deg]");
  requireField(pixel_noise_sigma >= 0, "pixel_noise_sigma", pixel_noise_sigma, "must be >= 0");
  requireField(box_size_m == 0 || (box_size_m > 0 && box_size_m < 2), "box_size_m", box_size_m,
               "must be 0 (from the set) or in (0, 2) [m]");
  requireField(inner_box_scale >= 0 && inner_box_scale < 1, "inner_box_scale", inner_box_scale,
               "must be 0 (the segmenter's own) or in (0, 1)");
  requireField(histogram_bins >= 2 && histogram_bins <= 64, "histogram_bins", histogram_bins,
               "must be in 2..64");
  requireField(table_samples >= 100, "table_samples", table_samples, "must be >= 100");
  region.validate();
}

double expectedBoxEdge(const sim::ObjectSet& set) {
  double e = 0;
  for (const auto& o : set.objects) e = std::max(e, o.model->bounds().sizes().maxCoeff());
  return 1.15 * e + 0.02;
}

Eigen::VectorXf abHistogram(const cv::Mat& bgr, const cv::Mat& mask, int bins) {
  features::ColorHistogramOptions o;
  o.bins = bins;
  const features::ColorHistogram hist(o);
  features::ObjectView view;
  view.color = bgr;
  view.mask = mask.empty() ? cv::Mat::zeros(bgr.size(), CV_8UC1) : mask;
  const std::vector<float> h = hist.compute(view);
  return Eigen::Map<const Eigen::VectorXf>(h.data(), static_cast<Eigen::Index>(h.size()));
}

Eigen::VectorXf inHandObservation(const cv::Mat& bgr, const cv::Mat& mask, int bins,
                                  bool sqrt_histogram) {
  Eigen::VectorXf h = abHistogram(bgr, mask, bins);
  if (sqrt_histogram) h = h.cwiseMax(0.0f).cwiseSqrt();
  return h;
}

Viewpoint rigViewpoint(const sim::InHandGeometry& geometry, const Eigen::VectorXd& q) {
  return geometry.evaluate(q).viewpoint;
}

struct SimInHandEnvironment::Impl {
  sim::ObjectSet set;
  std::unique_ptr<sim::InHandRig> rig;
  std::unique_ptr<segment::InHandSegmenter> segmenter;
  // One viewpoint table per object (the palm offset, hence the geometry, depends on the object).
  std::vector<std::unique_ptr<sim::ViewpointJointTable>> tables;
  int object = -1;
  Eigen::VectorXd q;           // commanded (true) joints [rad]
  Eigen::VectorXd q_reported;  // encoder readings [rad]
  Rng rng{0};
  double box_edge = 0;  // [m]
  int last_pixels = 0;
  double last_iou = 0;
  cv::Mat last_image, last_mask;
  Eigen::VectorXf last_keyframe_feature;

  const sim::ViewpointJointTable& table(const SimEnvironmentOptions& o) {
    auto& t = tables[static_cast<std::size_t>(object)];
    if (!t) {
      sim::ViewpointTableOptions to;
      to.samples = o.table_samples;
      to.seed = o.table_seed;
      t = std::make_unique<sim::ViewpointJointTable>(rig->geometry(), to);
    }
    return *t;
  }

  void setJoints(const Eigen::VectorXd& q_new, double noise_deg) {
    q = q_new;
    q_reported = q;
    if (noise_deg > 0) {
      for (Eigen::Index i = 0; i < q.size(); ++i)
        q_reported[i] += rng.normal(0.0, noise_deg / kDegPerRad);
      q_reported = rig->geometry().arm().clampToLimits(q_reported);
    }
  }
};

SimInHandEnvironment::SimInHandEnvironment(sim::ObjectSet set, const SimEnvironmentOptions& options)
    : options_(options), impl_(std::make_unique<Impl>()) {
  options_.validate();
  if (set.objects.empty()) throw InvalidArgument("object set '" + set.name + "' has no objects");
  impl_->set = std::move(set);
  sim::InHandRigOptions ro;
  ro.geometry.grasp_rotation_deg = options_.grasp_rotation_deg;
  // The environment adds the encoder noise itself (per move, not per render) so that the
  // reported joints stay the same while the arm does not move.
  ro.encoder_noise_deg = 0.0;
  ro.pixel_noise_sigma = options_.pixel_noise_sigma;
  ro.render_second_eye = options_.segment && options_.stereo;
  ro.validate();
  impl_->rig = std::make_unique<sim::InHandRig>(ro);
  segment::InHandSegmenterOptions so = options_.extended_segmentation
                                           ? segment::extendedOptions()
                                           : segment::InHandSegmenterOptions{};
  if (!options_.extended_segmentation) so.inner_box_scale = 0.35;
  so.use_disparity = options_.stereo;
  if (options_.inner_box_scale > 0) so.inner_box_scale = options_.inner_box_scale;
  impl_->segmenter = std::make_unique<segment::InHandSegmenter>(so);
  impl_->tables.resize(impl_->set.objects.size());
  impl_->box_edge = options_.box_size_m > 0 ? options_.box_size_m : expectedBoxEdge(impl_->set);
}

SimInHandEnvironment::~SimInHandEnvironment() = default;

int SimInHandEnvironment::objectCount() const {
  return static_cast<int>(impl_->set.objects.size());
}

std::vector<std::string> SimInHandEnvironment::objectNames() const {
  std::vector<std::string> n;
  for (const auto& o : impl_->set.objects) n.push_back(o.name);
  return n;
}

void SimInHandEnvironment::reset(int object, std::uint64_t seed) {
  if (object < 0 || object >= objectCount())
    throw InvalidArgument("SimInHandEnvironment::reset: no object " + std::to_string(object) +
                          " (the set has " + std::to_string(objectCount()) + ")");
  if (object != impl_->object) {
    impl_->rig->setObject(impl_->set.objects[static_cast<std::size_t>(object)].model);
    impl_->object = object;
  }
  impl_->rng = Rng(seed);
  moveTo(options_.region.sample(impl_->rng));
}

void SimInHandEnvironment::moveTo(const Viewpoint& target) {
  if (impl_->object < 0) throw DataError("SimInHandEnvironment: moveTo before reset");
  const sim::JointSolution sol =
      impl_->table(options_).solve(options_.region.clamp(target), impl_->q);
  impl_->setJoints(sol.q, options_.encoder_noise_deg);
}

Viewpoint SimInHandEnvironment::measuredViewpoint() const {
  if (impl_->object < 0) throw DataError("SimInHandEnvironment: no object in the hand");
  return rigViewpoint(impl_->rig->geometry(), impl_->q_reported);
}

Viewpoint SimInHandEnvironment::trueViewpoint() const {
  if (impl_->object < 0) throw DataError("SimInHandEnvironment: no object in the hand");
  return impl_->rig->geometry().evaluate(impl_->q).viewpoint;
}

Eigen::VectorXf SimInHandEnvironment::observe() {
  if (impl_->object < 0) throw DataError("SimInHandEnvironment: observe before reset");
  const std::uint64_t seed = impl_->rng.engine()();
  const sim::InHandView view = impl_->rig->render(impl_->q, seed);
  cv::Mat mask = view.mask;
  if (options_.segment) {
    // The box comes from what the robot believes: forward kinematics of the encoder readings;
    // N's origin is the object centre (InHandRig::setObject), its axes the hand's.
    const sim::InHandState believed = impl_->rig->geometry().evaluate(impl_->q_reported);
    segment::ObjectBox box;
    box.T_object_in_camera =
        view.state.main_camera.T_camera_in_world().inverse() * believed.T_N_in_root;
    box.size = Eigen::Vector3d::Constant(impl_->box_edge);
    segment::StereoInput st;
    if (options_.stereo)
      st = segment::StereoInput{view.second_color, {}, impl_->rig->geometry().options().baseline_m};
    const cv::Mat self = options_.self_model ? impl_->rig->selfMask(impl_->q_reported) : cv::Mat();
    const segment::InHandSegmentation r =
        impl_->segmenter->segment(view.color, view.state.main_camera, box, st, self);
    mask = r.mask;
    impl_->last_iou = segment::maskIoU(mask, view.mask);
  } else {
    impl_->last_iou = 1.0;
  }
  impl_->last_pixels = cv::countNonZero(mask);
  impl_->last_image = view.color;
  impl_->last_mask = mask;
  impl_->last_keyframe_feature = fourierKeyframeFeature(view.color, mask);
  return inHandObservation(view.color, mask, options_.histogram_bins, options_.sqrt_histogram);
}

Eigen::VectorXd SimInHandEnvironment::joints() const { return impl_->q_reported; }

void SimInHandEnvironment::moveJoints(const Eigen::VectorXd& q) {
  if (impl_->object < 0) throw DataError("SimInHandEnvironment: moveJoints before reset");
  const sim::DhChain& arm = impl_->rig->geometry().arm();
  if (q.size() != static_cast<Eigen::Index>(arm.size()))
    throw InvalidArgument("SimInHandEnvironment::moveJoints: " + std::to_string(q.size()) +
                          " joints given, the arm has " + std::to_string(arm.size()));
  const Eigen::VectorXd c = arm.clampToLimits(q);
  if (!impl_->rig->geometry().evaluate(c).visible) return;  // the gaze cannot follow: refused
  impl_->setJoints(c, options_.encoder_noise_deg);
}

Eigen::VectorXd SimInHandEnvironment::jointMin() const {
  return impl_->rig->geometry().arm().lowerLimits();
}
Eigen::VectorXd SimInHandEnvironment::jointMax() const {
  return impl_->rig->geometry().arm().upperLimits();
}

int SimInHandEnvironment::lastObjectPixels() const { return impl_->last_pixels; }
cv::Mat SimInHandEnvironment::lastImage() const { return impl_->last_image; }
Eigen::VectorXf SimInHandEnvironment::lastKeyframeFeature() const {
  return impl_->last_keyframe_feature;
}
double SimInHandEnvironment::lastMaskIoU() const { return impl_->last_iou; }
cv::Mat SimInHandEnvironment::lastMask() const { return impl_->last_mask; }
double SimInHandEnvironment::objectOffset() const {
  if (impl_->object < 0) throw DataError("SimInHandEnvironment: no object in the hand");
  return impl_->rig->objectOffset();
}

}  // namespace mop::active
