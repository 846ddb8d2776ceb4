// mop experiment segmentation: the in-hand figure/ground evaluation (sec. 3.1.2, Fig. 26) —
// mean IoU of mop::segment's masks against ground truth and the time per eye image.
// The table-top half (mOSD) is `mop eval-seg` (mop::scene).

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <numeric>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli.hpp"
#include "mop/active/sim_environment.hpp"
#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/core/rng.hpp"
#include "mop/segment/inhand_segmenter.hpp"
#include "mop/segment/synthetic_scene.hpp"
#include "mop/sim/inhand_geometry.hpp"
#include "mop/sim/inhand_presets.hpp"
#include "mop/sim/inhand_rig.hpp"

namespace fs = std::filesystem;

namespace mop::cli {

namespace {

struct SegArgs {
  std::string out;
  std::string source = "synthetic";
  int views = 60;
  std::uint64_t seed = 1;
  bool quick = false;
  bool json = false;
  double box_size = 0;  // [m]; 0 = 0.19 for synthetic, from the set's objects for sim
  bool mono = false;
  int examples = 6;
  int worst =
      0;  // views with the lowest IoU drawn to segmentation_inhand_worst_NN.png (5 per page)
  // --source sim
  std::string sets;                // comma-separated preset names; empty = all five
  double encoder_noise_deg = 0.5;  // noise of the joints the box is computed from [deg]
  std::size_t table_samples = 20000;
  bool self_model = false;
  double inner_scale = 0;  // 0 = the segmenter's default
  // Options beyond the dissertation (segment::InHandSegmenterOptions); negative = default.
  bool extended = false;  // segment::extendedOptions() as the base
  int iterations = 0;
  std::string matcher = "bm";
  double object_prior = 0;
  int max_cut_nodes = -1;
  int train_samples = 0;
  double disparity_scale = 0;
  double outlier = 0;
  bool near_only = false;
  double inner_depth_margin = -1;
  bool by_evidence = false;
  bool far_background = false;
  double edge_prior = 0;
  bool self_color = false;
  int self_margin = -1;
  double disparity_bonus = -1, far_penalty = -1, depth_margin = -1;
};

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct Sample {
  std::string group;
  cv::Mat left, right, truth;
  PinholeCamera camera;
  double baseline = 0;
  segment::ObjectBox box;
  std::string object;                 // sim: the held object
  cv::Mat self_mask;                  // sim --self-model: predicted robot body
  cv::Mat robot_truth;                // sim: rendered robot body (for the IoU without it)
  std::array<double, 2> viewpoint{};  // sim: true (θ, φ) [deg]
};

struct Scores {
  std::vector<double> iou, ms;
  std::vector<double> iou_no_robot;  // sim: IoU with the robot's own pixels left out of both masks
  int failed = 0;
};

Json summarize(const Scores& s) {
  Json j;
  const std::size_t n = s.iou.size();
  j["views"] = n;
  j["failed"] = s.failed;
  if (n == 0) return j;
  std::vector<double> sorted = s.iou;
  std::sort(sorted.begin(), sorted.end());
  j["mean_iou"] = std::accumulate(s.iou.begin(), s.iou.end(), 0.0) / double(n);
  j["median_iou"] = sorted[n / 2];
  j["min_iou"] = sorted.front();
  j["fraction_iou_ge_0_9"] =
      double(std::count_if(s.iou.begin(), s.iou.end(), [](double v) { return v >= 0.9; })) /
      double(n);
  j["mean_ms"] = std::accumulate(s.ms.begin(), s.ms.end(), 0.0) / double(n);
  if (!s.iou_no_robot.empty())
    j["mean_iou_ignoring_robot"] =
        std::accumulate(s.iou_no_robot.begin(), s.iou_no_robot.end(), 0.0) /
        double(s.iou_no_robot.size());
  return j;
}

// Procedural scenes (mop::segment::makeSyntheticInHandScene) in three groups: the default
// scene (grey hand below the object, 1 cm forward-kinematics error), no hand, 2.5 cm error.
std::vector<std::pair<std::string, segment::SyntheticInHandOptions>> syntheticGroups() {
  segment::SyntheticInHandOptions base;
  segment::SyntheticInHandOptions nohand = base;
  nohand.hand = false;
  segment::SyntheticInHandOptions err = base;
  err.expected_offset_error = 0.025;
  return {
      {"synthetic-hand", base}, {"synthetic-nohand", nohand}, {"synthetic-fk-error-2.5cm", err}};
}

Sample syntheticSample(const std::string& group, const segment::SyntheticInHandOptions& o,
                       std::uint64_t seed, double box_size) {
  const segment::SyntheticInHandScene s = segment::makeSyntheticInHandScene(seed, o);
  Sample x;
  x.group = group;
  x.left = s.left;
  x.right = s.right;
  x.truth = s.mask;
  x.camera = s.camera;
  x.baseline = s.baseline;
  x.box.T_object_in_camera = s.T_expected_in_camera;
  x.box.size = Eigen::Vector3d::Constant(box_size);
  return x;
}

// The rendered in-hand rig (mop::sim::InHandRig): for each preset, its objects in turn in the
// robot's hand, at viewpoints drawn area-uniformly from the band the dissertation's robot
// reached (θ 0–90°, φ 160–270°, sec. 3.6) and turned into joints by the viewpoint table
// (Eq. 13-14). The expected-object box comes from forward kinematics of the *reported* joints
// (encoder noise), as on the robot; the ground truth is the rig's visible-object mask.
class SimSampler {
 public:
  SimSampler(const SegArgs& a, bool stereo) : a_(a) {
    sim::InHandRigOptions ro;
    ro.encoder_noise_deg = a.encoder_noise_deg;
    ro.render_second_eye = stereo;
    ro.validate();
    rig_ = std::make_unique<sim::InHandRig>(ro);  // UnavailableError without EGL
  }

  static std::vector<std::string> groups(const std::string& sets) {
    if (sets.empty()) return sim::inHandPresetNames();
    const std::vector<std::string> out = splitList(sets);
    for (const auto& n : out)
      if (!sim::isInHandPreset(n)) sim::inHandPresetJson(n);  // throws, listing the names
    requireField(!out.empty(), "--sets", sets, "names no in-hand preset");
    return out;
  }

  //! Views of one preset: object `v % objects` at the v-th viewpoint.
  void beginGroup(const std::string& preset, std::uint64_t seed) {
    preset_ = preset;
    set_ = sim::loadInHandPreset(preset);
    seed_ = seed;
    current_ = static_cast<std::size_t>(-1);
    Rng rng(deriveSeed(seed, 0x5e9));
    targets_.clear();
    const double c0 = std::cos(90.0 * kDeg), c1 = std::cos(0.0 * kDeg);
    for (int i = 0; i < a_.views; ++i)
      targets_.push_back({std::acos(rng.uniform(c0, c1)) / kDeg, rng.uniform(160.0, 270.0)});
    box_edge_ = a_.box_size > 0 ? a_.box_size : active::expectedBoxEdge(set_);  // unless --box-size
    tables_.clear();
    tables_.resize(set_.objects.size());
  }

  int replacedViews() const { return replaced_; }

  Sample sample(int v) {
    const std::size_t oi = static_cast<std::size_t>(v) % set_.objects.size();
    if (oi != current_) {
      rig_->setObject(set_.objects[oi].model);
      current_ = oi;
    }
    if (!tables_[oi]) {  // one table per object: its palm offset depends on the object
      sim::ViewpointTableOptions to;
      to.samples = a_.table_samples;
      to.seed = deriveSeed(seed_, 0x7ab);
      tables_[oi] = std::make_unique<sim::ViewpointJointTable>(rig_->geometry(), to);
    }
    const sim::ViewpointJointTable& table = *tables_[oi];
    // A configuration can put the hand behind the table top or the palm between eye and object;
    // such views (fewer than kMinVisible object pixels) are replaced by a fresh viewpoint.
    constexpr int kMinVisible = 200;
    sim::Viewpoint target = targets_[static_cast<std::size_t>(v)];
    sim::InHandView view;
    for (int attempt = 0;; ++attempt) {
      const sim::JointSolution sol = table.solve(target);
      view = rig_->render(sol.q, deriveSeed(seed_, 1000 + v + 100000 * attempt));
      if (static_cast<int>(view.object_pixels) >= kMinVisible) break;
      ++replaced_;
      if (attempt == 50)
        throw DataError("in-hand rig: object '" + set_.objects[oi].name +
                        "' not visible in 50 viewpoints");
      const double c0 = std::cos(90.0 * kDeg);
      target = {std::acos(retry_rng_.uniform(c0, 1.0)) / kDeg, retry_rng_.uniform(160.0, 270.0)};
    }
    // Encoder noise may push a reading just past a limit; the robot's FK would still use it.
    const sim::InHandState believed =
        rig_->geometry().evaluate(rig_->geometry().arm().clampToLimits(view.q_reported));
    Sample x;
    x.group = "sim-" + preset_;
    x.left = view.color;
    x.right = view.second_color;
    x.truth = view.mask;
    x.camera = view.state.main_camera;
    x.baseline = rig_->geometry().options().baseline_m;
    // N's origin is the object centre (InHandRig::setObject), its axes the hand's.
    x.box.T_object_in_camera =
        view.state.main_camera.T_camera_in_world().inverse() * believed.T_N_in_root;
    x.box.size = Eigen::Vector3d::Constant(box_edge_);
    x.object = set_.objects[oi].name;
    if (a_.self_model)
      x.self_mask = rig_->selfMask(rig_->geometry().arm().clampToLimits(view.q_reported));
    x.robot_truth = view.robot_mask;
    x.viewpoint = {view.state.viewpoint.theta_deg, view.state.viewpoint.phi_deg};
    return x;
  }

 private:
  const SegArgs& a_;
  std::unique_ptr<sim::InHandRig> rig_;
  std::vector<std::unique_ptr<sim::ViewpointJointTable>> tables_;
  sim::ObjectSet set_;
  std::string preset_;
  std::uint64_t seed_ = 0;
  double box_edge_ = 0;
  int replaced_ = 0;
  Rng retry_rng_{0x4e7};
  std::size_t current_ = static_cast<std::size_t>(-1);
  std::vector<sim::Viewpoint> targets_;
};

// Fig. 26-style example: image with both boxes, ground truth and mask outlines.
cv::Mat exampleTile(const Sample& x, const segment::InHandSegmentation& r) {
  cv::Mat vis = x.left.clone();
  cv::rectangle(vis, r.outer, cv::Scalar(0, 255, 0));
  cv::rectangle(vis, r.inner, cv::Scalar(0, 0, 255));
  std::vector<std::vector<cv::Point>> c;
  cv::findContours(x.truth.clone(), c, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  cv::drawContours(vis, c, -1, cv::Scalar(255, 255, 0), 1);
  c.clear();
  cv::findContours(r.mask.clone(), c, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  cv::drawContours(vis, c, -1, cv::Scalar(255, 0, 255), 1);
  cv::Mat cut = cv::Mat::zeros(x.left.size(), x.left.type());
  x.left.copyTo(cut, r.mask);
  cv::Mat tile;
  cv::hconcat(vis, cut, tile);
  return tile;
}

// Diagnostic tile of one view: the example tile, then log P_obj − log P_bg before the
// disparity cue (grey, 128 = 0, ±8 nats full scale), the disparity over the outer box, and the
// predicted self mask (blue) with the true robot pixels (red).
cv::Mat diagnosticTile(const Sample& x, const segment::InHandSegmentation& r, double iou) {
  cv::Mat tile = exampleTile(x, r);
  cv::Mat ratio(x.left.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  cv::Mat disp(x.left.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  if (!r.object_log_likelihood.empty() && r.outer.area() > 0) {
    cv::Mat q = r.object_log_likelihood - r.background_log_likelihood, q8, up;
    q.convertTo(q8, CV_8U, 16.0, 128.0);
    cv::resize(q8, up, r.outer.size(), 0, 0, cv::INTER_NEAREST);
    cv::cvtColor(up, ratio(r.outer), cv::COLOR_GRAY2BGR);
  }
  if (!r.disparity.empty()) {
    cv::Mat d = r.disparity.clone(), d8;
    cv::patchNaNs(d, 0.0);
    double mx = 1;
    cv::minMaxLoc(d, nullptr, &mx);
    d.convertTo(d8, CV_8U, 255.0 / std::max(1.0, mx));
    cv::cvtColor(d8, disp(r.outer), cv::COLOR_GRAY2BGR);
  }
  cv::Mat self(x.left.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  if (!x.self_mask.empty()) self.setTo(cv::Scalar(255, 0, 0), x.self_mask);
  if (!x.robot_truth.empty()) {
    std::vector<cv::Mat> ch;
    cv::split(self, ch);
    ch[2].setTo(255, x.robot_truth);
    cv::merge(ch, self);
  }
  cv::Mat out;
  cv::hconcat(std::vector<cv::Mat>{tile, ratio, disp, self}, out);
  cv::putText(out, x.group + " " + x.object + " IoU " + std::to_string(iou).substr(0, 5),
              cv::Point(4, 14), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 255, 255), 1);
  return out;
}

void runSegmentationExperiment(const SegArgs& a, const GlobalOptions& g) {
  requireField(a.views >= 1, "--views", a.views, "must be >= 1");
  requireField(a.box_size == 0 || (a.box_size > 0 && a.box_size < 2), "--box-size", a.box_size,
               "must be 0 (default) or in (0, 2) [m]");
  requireField(a.encoder_noise_deg >= 0 && a.encoder_noise_deg <= 10, "--encoder-noise",
               a.encoder_noise_deg, "must be in [0, 10] [deg]");
  requireField(a.table_samples >= 100, "--table-samples", a.table_samples, "must be >= 100");
  const int views = a.quick ? std::min(a.views, 12) : a.views;
  SegArgs args = a;
  args.views = views;

  segment::InHandSegmenterOptions opt =
      a.extended ? segment::extendedOptions() : segment::InHandSegmenterOptions{};
  opt.use_disparity = !a.mono;
  opt.seed = a.seed;
  if (a.inner_scale > 0) opt.inner_box_scale = a.inner_scale;
  // Flags only switch options on (they add to --extended's set, never remove from it).
  if (a.iterations > 0) opt.reestimate_iterations = a.iterations;
  if (a.object_prior != 0) opt.object_log_prior = a.object_prior;
  if (a.edge_prior != 0) opt.edge_log_prior = a.edge_prior;
  if (a.outlier != 0) opt.background_outlier_log_density = a.outlier;
  if (a.near_only) opt.object_model_near_only = true;
  if (a.inner_depth_margin >= 0) opt.inner_depth_margin = a.inner_depth_margin;
  if (a.by_evidence) opt.component_by_evidence = true;
  if (a.far_background) opt.background_from_far = true;
  if (a.self_color) opt.self_color_model = true;
  if (a.max_cut_nodes >= 0) opt.max_cut_nodes = a.max_cut_nodes;
  if (a.train_samples > 0) opt.max_training_samples = a.train_samples;
  if (a.disparity_scale > 0) opt.disparity_scale = a.disparity_scale;
  if (a.self_margin >= 0) opt.self_margin = a.self_margin;
  if (a.matcher == "sgbm") opt.matcher = segment::StereoMatcher::kSemiGlobal;
  if (a.disparity_bonus >= 0) opt.disparity_bonus = a.disparity_bonus;
  if (a.far_penalty >= 0) opt.far_penalty = a.far_penalty;
  if (a.depth_margin >= 0) opt.depth_margin = a.depth_margin;
  opt.keep_maps = a.worst > 0;  // maps for the diagnostic tiles; the masks do not change
  opt.validate();
  const segment::InHandSegmenter seg(opt);
  requireField(a.worst >= 0 && a.worst <= 100, "--worst", a.worst, "must be in [0, 100]");
  std::vector<std::pair<double, cv::Mat>> worst;  // (IoU, diagnostic tile), the lowest IoUs
  const bool sim_source = a.source == "sim";
  std::vector<std::string> group_names;
  std::vector<std::pair<std::string, segment::SyntheticInHandOptions>> synthetic;
  std::unique_ptr<SimSampler> sampler;
  if (sim_source) {
    group_names = SimSampler::groups(a.sets);
    sampler = std::make_unique<SimSampler>(args, !a.mono);
  } else {
    synthetic = syntheticGroups();
    for (const auto& gr : synthetic) group_names.push_back(gr.first);
  }
  fs::create_directories(a.out);

  std::map<std::string, Scores> by_group;
  Scores all;
  std::vector<cv::Mat> tiles;
  Json per_view = Json::array();
  std::map<std::string, double> box_edges;
  Progress progress("segmentation (in-hand, " + a.source + ")", group_names.size() * views,
                    g.progress());
  for (std::size_t gi = 0; gi < group_names.size(); ++gi) {
    if (sim_source) sampler->beginGroup(group_names[gi], deriveSeed(a.seed, gi));
    for (int v = 0; v < views; ++v) {
      const Sample x = sim_source ? sampler->sample(v)
                                  : syntheticSample(synthetic[gi].first, synthetic[gi].second,
                                                    deriveSeed(a.seed, gi * 100000 + v),
                                                    a.box_size > 0 ? a.box_size : 0.19);
      segment::StereoInput st;
      if (!a.mono) st = segment::StereoInput{x.right, {}, x.baseline};
      const segment::InHandSegmentation r = seg.segment(x.left, x.camera, x.box, st, x.self_mask);
      Scores& gs = by_group[x.group];
      box_edges[x.group] = x.box.size.x();
      if (!r.ok) {
        ++gs.failed;
        ++all.failed;
      }
      const double iou = segment::maskIoU(r.mask, x.truth);
      gs.iou.push_back(iou);
      if (!x.robot_truth.empty()) {
        const cv::Mat keep = x.robot_truth == 0;
        const double iou_nr = segment::maskIoU(r.mask & keep, x.truth & keep);
        gs.iou_no_robot.push_back(iou_nr);
        all.iou_no_robot.push_back(iou_nr);
      }
      gs.ms.push_back(r.timing.total_ms);
      all.iou.push_back(iou);
      all.ms.push_back(r.timing.total_ms);
      if (sim_source)
        per_view.push_back({{"group", x.group},
                            {"object", x.object},
                            {"theta_deg", x.viewpoint[0]},
                            {"phi_deg", x.viewpoint[1]},
                            {"iou", iou},
                            {"ok", r.ok},
                            {"message", r.message},
                            {"truth_pixels", cv::countNonZero(x.truth)},
                            {"ms", r.timing.total_ms}});
      if (v < a.examples / int(group_names.size()) + 1 && int(tiles.size()) < a.examples)
        tiles.push_back(exampleTile(x, r));
      if (a.worst > 0) {
        auto top = std::max_element(worst.begin(), worst.end(),
                                    [](const auto& p, const auto& q) { return p.first < q.first; });
        if (int(worst.size()) < a.worst)
          worst.emplace_back(iou, diagnosticTile(x, r, iou));
        else if (iou < top->first)
          *top = {iou, diagnosticTile(x, r, iou)};
      }
      progress.advance();
    }
  }
  progress.finish();

  Json j;
  j["experiment"] = "segmentation";
  Json inhand = summarize(all);
  inhand["source"] = a.source;
  inhand["stereo"] = !a.mono;
  inhand["box_size_m"] = box_edges;
  inhand["seed"] = a.seed;
  inhand["image_size"] = {320, 240};
  // The segmenter's options that differ between the dissertation's pipeline and the extensions.
  inhand["segmenter"] = {
      {"extended", a.extended},
      {"inner_box_scale", opt.inner_box_scale},
      {"reestimate_iterations", opt.reestimate_iterations},
      {"object_model_near_only", opt.object_model_near_only},
      {"inner_depth_margin_m", opt.inner_depth_margin},
      {"self_color_model", opt.self_color_model},
      {"component_by_evidence", opt.component_by_evidence},
      {"background_from_far", opt.background_from_far},
      {"max_cut_nodes", opt.max_cut_nodes},
      {"max_training_samples", opt.max_training_samples},
      {"object_log_prior", opt.object_log_prior},
      {"edge_log_prior", opt.edge_log_prior},
      {"background_outlier_log_density", opt.background_outlier_log_density},
      {"disparity_scale", opt.disparity_scale},
      {"matcher", opt.matcher == segment::StereoMatcher::kSemiGlobal ? "sgbm" : "bm"}};
  if (sim_source) {
    inhand["encoder_noise_deg"] = a.encoder_noise_deg;
    inhand["self_model"] = a.self_model;
    inhand["views_replaced_object_hidden"] = sampler->replacedViews();
    inhand["viewpoint_band_deg"] = {{"theta", {0, 90}}, {"phi", {160, 270}}};
    inhand["note"] =
        "sim: the rendered in-hand rig (mop::sim::InHandRig: table, wall, robot arm and hand), "
        "box from forward kinematics of the noisy reported joints; mean_ms is wall-clock per "
        "image in this run (speed: bench_segment)";
    inhand["views_detail"] = per_view;
  } else {
    inhand["note"] =
        "synthetic: procedural ray-cast scenes (mop::segment::makeSyntheticInHandScene); "
        "mean_ms is wall-clock per image in this run (speed: bench_segment)";
  }
  for (const auto& [name, s] : by_group) inhand["groups"][name] = summarize(s);
  j["inhand"] = inhand;
  writeJsonFile((fs::path(a.out) / "segmentation_inhand.json").string(), j);
  if (!tiles.empty()) {
    cv::Mat mosaic;
    cv::vconcat(tiles, mosaic);
    const std::string png = (fs::path(a.out) / "segmentation_inhand_examples.png").string();
    std::vector<uchar> bytes;
    if (!cv::imencode(".png", mosaic, bytes)) throw IoError(png, "could not encode PNG");
    writeTextAtomic(png, std::string(bytes.begin(), bytes.end()));
  }
  if (!worst.empty()) {
    std::sort(worst.begin(), worst.end(),
              [](const auto& p, const auto& q) { return p.first < q.first; });
    constexpr std::size_t kPerPage = 5;  // views per PNG (pages stay viewable)
    for (std::size_t page = 0; page * kPerPage < worst.size(); ++page) {
      std::vector<cv::Mat> rows;
      for (std::size_t i = page * kPerPage; i < std::min(worst.size(), (page + 1) * kPerPage); ++i)
        rows.push_back(worst[i].second);
      cv::Mat mosaic;
      cv::vconcat(rows, mosaic);
      char name[64];
      std::snprintf(name, sizeof name, "segmentation_inhand_worst_%02zu.png", page);
      const std::string png = (fs::path(a.out) / name).string();
      std::vector<uchar> bytes;
      if (!cv::imencode(".png", mosaic, bytes)) throw IoError(png, "could not encode PNG");
      writeTextAtomic(png, std::string(bytes.begin(), bytes.end()));
    }
  }
  if (a.json) {
    printJson(j);
  } else {
    std::cout << "in-hand segmentation (" << a.source << ", " << all.iou.size()
              << " views): mean IoU " << inhand.value("mean_iou", 0.0) << ", median "
              << inhand.value("median_iou", 0.0) << ", " << inhand.value("mean_ms", 0.0)
              << " ms/image; results in " << a.out << "\n";
  }
}

}  // namespace

void registerExperimentSegmentationCommand(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = experimentCommand(app)->add_subcommand(
      "segmentation", "in-hand figure/ground segmentation (sec. 3.1.2): mean IoU and ms/image");
  auto a = std::make_shared<SegArgs>();
  cmd->add_option("--out", a->out, "output directory")->required();
  cmd->add_option("--source", a->source,
                  "where the views come from: synthetic (procedural ray-cast scenes) or sim (the "
                  "rendered iCub rig)")
      ->check(CLI::IsMember({"synthetic", "sim"}))
      ->capture_default_str();
  cmd->add_option("--sets", a->sets,
                  "--source sim: comma-separated in-hand presets (default: all five)");
  cmd->add_option("--encoder-noise", a->encoder_noise_deg,
                  "--source sim: noise of the joint readings the box is computed from [deg]")
      ->capture_default_str();
  cmd->add_option("--inner-scale", a->inner_scale,
                  "inner (object-model) box edges as a fraction of the outer box (default 0.5; "
                  "0.45 with --extended)");
  cmd->add_flag("--self-model", a->self_model,
                "--source sim: the robot predicts its own hand and arm (self mask from the encoder "
                "readings) for the colour models (beyond the dissertation)");
  cmd->add_option("--table-samples", a->table_samples,
                  "--source sim: joint samples of the viewpoint table")
      ->capture_default_str();
  cmd->add_option("--views", a->views, "views per group")->capture_default_str();
  cmd->add_option("--seed", a->seed, "seed of scenes and segmenter")->capture_default_str();
  cmd->add_option("--box-size", a->box_size,
                  "edge of the expected-object box [m] (default: 0.19 for synthetic; for sim 1.15 "
                  "x the largest object edge of the set + 2 cm)")
      ->capture_default_str();
  cmd->add_flag("--mono", a->mono, "no stereo disparity cue");
  cmd->add_flag("--extended", a->extended,
                "start from segment::extendedOptions() (beyond the dissertation: inner box 0.45, "
                "background from far pixels, "
                "object model from the inner box's depth, body colour model, component by "
                "evidence); the other flags still apply");
  cmd->add_option("--iterations", a->iterations,
                  "re-estimate both colour models from the cut and cut again this many times "
                  "(GrabCut-style, beyond the dissertation; 0 = its single pass)")
      ->capture_default_str();
  cmd->add_option("--matcher", a->matcher,
                  "stereo matcher: bm (cv::StereoBM) or sgbm (cv::StereoSGBM)")
      ->check(CLI::IsMember({"bm", "sgbm"}))
      ->capture_default_str();
  cmd->add_option("--object-prior", a->object_prior,
                  "log P(object) - log P(background) added to every box pixel's unary [nats] "
                  "(beyond the dissertation; 0 = none)")
      ->capture_default_str();
  cmd->add_option("--bg-outlier", a->outlier,
                  "log density of a uniform outlier component added to the background model "
                  "[nats], e.g. -16 (beyond the dissertation; 0 = off)")
      ->capture_default_str();
  cmd->add_flag("--near-object-model", a->near_only,
                "train the object model only on inner-box pixels at the box's depth (stereo)");
  cmd->add_option(
      "--inner-depth-margin", a->inner_depth_margin,
      "with --near-object-model: margin around the inner box's depth range [m] (default 0.02)");
  cmd->add_option("--edge-prior", a->edge_prior,
                  "log prior [nats, <= 0] added towards the outer box's edge (0 on the inner box; "
                  "default 0 = off)");
  cmd->add_flag(
      "--far-background", a->far_background,
      "with stereo: box pixels that the disparity puts behind the box train the background model");
  cmd->add_flag("--component-by-evidence", a->by_evidence,
                "keep the mask component with the most object evidence instead of the largest");
  cmd->add_flag(
      "--self-color-model", a->self_color,
      "with --self-model: a colour model of the robot's body, used only near its predicted pixels");
  cmd->add_option("--self-margin", a->self_margin,
                  "with --self-color-model: where the body model applies, px around the predicted "
                  "body (default 6)");
  cmd->add_option("--train-samples", a->train_samples,
                  "training pixels per colour model at most (default 200)");
  cmd->add_option(
      "--max-cut-nodes", a->max_cut_nodes,
      "cap on the coarse cut grid's nodes (0 = none, the default; 4096 with --extended)");
  cmd->add_option("--disparity-scale", a->disparity_scale,
                  "match the stereo pair at this fraction of the image size (default 1)");
  cmd->add_option("--disparity-bonus", a->disparity_bonus,
                  "nats added to log P_obj of pixels at the box's depth (default 1.5)");
  cmd->add_option("--far-penalty", a->far_penalty,
                  "nats subtracted from log P_obj of pixels behind the box (default 3)");
  cmd->add_option("--depth-margin", a->depth_margin,
                  "margin around the box's depth range for the disparity cue [m] (default 0.05)");
  cmd->add_option("--worst", a->worst,
                  "draw the N views with the lowest IoU (image, boxes, truth and mask outlines, "
                  "cut-out, likelihood ratio, disparity, self mask) to "
                  "segmentation_inhand_worst_NN.png (5 per page)")
      ->capture_default_str();
  cmd->add_flag("--quick", a->quick, "at most 12 views per group");
  cmd->add_flag("--json", a->json, "print JSON on stdout");
  cmd->callback([a, &g]() { runSegmentationExperiment(*a, g); });
}

}  // namespace mop::cli
