#include "mop/segment/inhand_experiment.hpp"

#include <algorithm>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "mop/core/check.hpp"
#include "mop/core/rng.hpp"

namespace mop::segment {

// ---- Procedural source ----------------------------------------------------------------------

SyntheticInHandSource::SyntheticInHandSource(double box_size_m)
    : box_size_m_(box_size_m > 0 ? box_size_m : 0.19) {
  requireField(box_size_m >= 0 && box_size_m < 2, "box_size_m", box_size_m,
               "must be 0 (0.19 m) or in (0, 2) [m]");
  SyntheticInHandOptions base;
  SyntheticInHandOptions nohand = base;
  nohand.hand = false;
  SyntheticInHandOptions err = base;
  err.expected_offset_error = 0.025;
  groups_ = {
      {"synthetic-hand", base}, {"synthetic-nohand", nohand}, {"synthetic-fk-error-2.5cm", err}};
}

std::vector<std::string> SyntheticInHandSource::groups() const {
  std::vector<std::string> out;
  for (const auto& g : groups_) out.push_back(g.first);
  return out;
}

void SyntheticInHandSource::beginGroup(std::size_t group, std::uint64_t seed, int /*views*/) {
  requireField(group < groups_.size(), "group", group, "must be < 3");
  group_ = group;
  seed_ = seed;
}

InHandSample SyntheticInHandSource::sample(int v) {
  const auto& [group, o] = groups_[group_];
  const SyntheticInHandScene s =
      makeSyntheticInHandScene(deriveSeed(seed_, group_ * 100000 + std::size_t(v)), o);
  InHandSample x;
  x.group = group;
  x.left = s.left;
  x.right = s.right;
  x.truth = s.mask;
  x.camera = s.camera;
  x.baseline = s.baseline;
  x.box.T_object_in_camera = s.T_expected_in_camera;
  x.box.size = Eigen::Vector3d::Constant(box_size_m_);
  return x;
}

std::string SyntheticInHandSource::note() const {
  return "synthetic: procedural ray-cast scenes (mop::segment::makeSyntheticInHandScene); "
         "mean_ms is wall-clock per image in this run (speed: bench_segment)";
}

// ---- Scores ---------------------------------------------------------------------------------

InHandSummary summarize(const InHandScores& s) {
  InHandSummary r;
  const std::size_t n = s.iou.size();
  r.views = n;
  r.failed = s.failed;
  if (n == 0) return r;
  std::vector<double> sorted = s.iou;
  std::sort(sorted.begin(), sorted.end());
  r.mean_iou = std::accumulate(s.iou.begin(), s.iou.end(), 0.0) / double(n);
  r.median_iou = sorted[n / 2];
  r.min_iou = sorted.front();
  r.fraction_iou_ge_0_9 =
      double(std::count_if(s.iou.begin(), s.iou.end(), [](double v) { return v >= 0.9; })) /
      double(n);
  r.mean_ms = std::accumulate(s.ms.begin(), s.ms.end(), 0.0) / double(n);
  if (!s.iou_no_robot.empty())
    r.mean_iou_ignoring_robot = std::accumulate(s.iou_no_robot.begin(), s.iou_no_robot.end(), 0.0) /
                                double(s.iou_no_robot.size());
  return r;
}

Json InHandSummary::toJson() const {
  Json j;
  j["views"] = views;
  j["failed"] = failed;
  if (views == 0) return j;
  j["mean_iou"] = mean_iou;
  j["median_iou"] = median_iou;
  j["min_iou"] = min_iou;
  j["fraction_iou_ge_0_9"] = fraction_iou_ge_0_9;
  j["mean_ms"] = mean_ms;
  if (mean_iou_ignoring_robot) j["mean_iou_ignoring_robot"] = *mean_iou_ignoring_robot;
  return j;
}

InHandSummary InHandSummary::fromJson(const Json& j, const std::string& where) {
  InHandSummary s;
  s.views = requireJson<std::size_t>(j, "views", where);
  s.failed = requireJson<int>(j, "failed", where);
  if (s.views == 0) return s;
  s.mean_iou = requireJson<double>(j, "mean_iou", where);
  s.median_iou = requireJson<double>(j, "median_iou", where);
  s.min_iou = requireJson<double>(j, "min_iou", where);
  s.fraction_iou_ge_0_9 = requireJson<double>(j, "fraction_iou_ge_0_9", where);
  s.mean_ms = requireJson<double>(j, "mean_ms", where);
  if (j.contains("mean_iou_ignoring_robot"))
    s.mean_iou_ignoring_robot = requireJson<double>(j, "mean_iou_ignoring_robot", where);
  return s;
}

// ---- Tiles ----------------------------------------------------------------------------------

namespace {

// Fig. 26-style example: image with both boxes, ground truth and mask outlines.
cv::Mat exampleTile(const InHandSample& x, const InHandSegmentation& r) {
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
cv::Mat diagnosticTile(const InHandSample& x, const InHandSegmentation& r, double iou) {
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

// The `keep` diagnostic tiles with the lowest IoU seen so far.
class WorstViews {
 public:
  explicit WorstViews(int keep) : keep_(keep) {}
  void offer(const InHandSample& x, const InHandSegmentation& r, double iou) {
    if (keep_ <= 0) return;
    auto top = std::max_element(worst_.begin(), worst_.end(),
                                [](const auto& p, const auto& q) { return p.first < q.first; });
    if (int(worst_.size()) < keep_)
      worst_.emplace_back(iou, diagnosticTile(x, r, iou));
    else if (iou < top->first)
      *top = {iou, diagnosticTile(x, r, iou)};
  }
  //! Lowest IoU first, `per_page` tiles one under the other per page.
  std::vector<cv::Mat> pages(std::size_t per_page) {
    std::sort(worst_.begin(), worst_.end(),
              [](const auto& p, const auto& q) { return p.first < q.first; });
    std::vector<cv::Mat> out;
    for (std::size_t page = 0; page * per_page < worst_.size(); ++page) {
      std::vector<cv::Mat> rows;
      for (std::size_t i = page * per_page; i < std::min(worst_.size(), (page + 1) * per_page); ++i)
        rows.push_back(worst_[i].second);
      cv::Mat mosaic;
      cv::vconcat(rows, mosaic);
      out.push_back(mosaic);
    }
    return out;
  }

 private:
  int keep_;
  std::vector<std::pair<double, cv::Mat>> worst_;  // (IoU, diagnostic tile)
};

}  // namespace

// ---- The experiment -------------------------------------------------------------------------

void InHandExperimentOptions::validate() const {
  requireField(views >= 1, "views", views, "must be >= 1");
  requireField(examples >= 0, "examples", examples, "must be >= 0");
  requireField(worst >= 0 && worst <= 100, "worst", worst, "must be in [0, 100]");
  segmenter.validate();
}

InHandExperimentResult runInHandExperiment(const InHandExperimentOptions& options,
                                           InHandSampleSource& source,
                                           const ProgressOptions& progress_options) {
  options.validate();
  InHandSegmenterOptions opt = options.segmenter;
  opt.keep_maps = options.worst > 0;  // maps for the diagnostic tiles; the masks do not change
  const InHandSegmenter seg(opt);
  const std::vector<std::string> group_names = source.groups();
  const int views = options.views;

  std::map<std::string, InHandScores> by_group;
  InHandScores all;
  std::vector<cv::Mat> tiles;
  WorstViews worst(options.worst);
  InHandExperimentResult result;
  Progress progress("segmentation (in-hand, " + source.name() + ")", group_names.size() * views,
                    progress_options);
  for (std::size_t gi = 0; gi < group_names.size(); ++gi) {
    source.beginGroup(gi, options.seed, views);
    for (int v = 0; v < views; ++v) {
      const InHandSample x = source.sample(v);
      StereoInput st;
      if (opt.use_disparity) st = StereoInput{x.right, {}, x.baseline};
      const InHandSegmentation r = seg.segment(x.left, x.camera, x.box, st, x.self_mask);
      InHandScores& gs = by_group[x.group];
      result.box_size_m[x.group] = x.box.size.x();
      if (!r.ok) {
        ++gs.failed;
        ++all.failed;
      }
      const double iou = maskIoU(r.mask, x.truth);
      gs.iou.push_back(iou);
      if (!x.robot_truth.empty()) {
        const cv::Mat keep = x.robot_truth == 0;
        const double iou_nr = maskIoU(r.mask & keep, x.truth & keep);
        gs.iou_no_robot.push_back(iou_nr);
        all.iou_no_robot.push_back(iou_nr);
      }
      gs.ms.push_back(r.timing.total_ms);
      all.iou.push_back(iou);
      all.ms.push_back(r.timing.total_ms);
      result.views.push_back({x.group, x.object, x.viewpoint, iou, r.ok, r.message,
                              cv::countNonZero(x.truth), r.timing.total_ms});
      if (v < options.examples / int(group_names.size()) + 1 &&
          int(tiles.size()) < options.examples)
        tiles.push_back(exampleTile(x, r));
      worst.offer(x, r, iou);
      progress.advance();
    }
  }
  progress.finish();

  result.source = source.name();
  result.note = source.note();
  result.seed = options.seed;
  result.extended = options.extended;
  result.segmenter = opt;
  result.all = summarize(all);
  for (const auto& [name, s] : by_group) result.groups[name] = summarize(s);
  result.rendered = source.rendered();
  if (!tiles.empty()) cv::vconcat(tiles, result.examples);
  constexpr std::size_t kPerPage = 5;  // views per page (pages stay viewable)
  result.worst_pages = worst.pages(kPerPage);
  return result;
}

Json InHandExperimentResult::toJson() const {
  Json inhand = all.toJson();
  inhand["source"] = source;
  inhand["stereo"] = segmenter.use_disparity;
  inhand["box_size_m"] = box_size_m;
  inhand["seed"] = seed;
  inhand["image_size"] = {320, 240};
  // The segmenter's options that differ between the dissertation's pipeline and the extensions.
  inhand["segmenter"] = {
      {"extended", extended},
      {"inner_box_scale", segmenter.inner_box_scale},
      {"reestimate_iterations", segmenter.reestimate_iterations},
      {"object_model_near_only", segmenter.object_model_near_only},
      {"inner_depth_margin_m", segmenter.inner_depth_margin},
      {"self_color_model", segmenter.self_color_model},
      {"component_by_evidence", segmenter.component_by_evidence},
      {"background_from_far", segmenter.background_from_far},
      {"max_cut_nodes", segmenter.max_cut_nodes},
      {"max_training_samples", segmenter.max_training_samples},
      {"object_log_prior", segmenter.object_log_prior},
      {"edge_log_prior", segmenter.edge_log_prior},
      {"background_outlier_log_density", segmenter.background_outlier_log_density},
      {"disparity_scale", segmenter.disparity_scale},
      {"matcher", segmenter.matcher == StereoMatcher::kSemiGlobal ? "sgbm" : "bm"}};
  if (rendered) {
    inhand["encoder_noise_deg"] = rendered->encoder_noise_deg;
    inhand["self_model"] = rendered->self_model;
    inhand["views_replaced_object_hidden"] = rendered->views_replaced;
    inhand["viewpoint_band_deg"] = {{"theta", rendered->theta_band_deg},
                                    {"phi", rendered->phi_band_deg}};
    Json detail = Json::array();
    for (const InHandViewScore& v : views)
      detail.push_back({{"group", v.group},
                        {"object", v.object},
                        {"theta_deg", v.viewpoint_deg[0]},
                        {"phi_deg", v.viewpoint_deg[1]},
                        {"iou", v.iou},
                        {"ok", v.ok},
                        {"message", v.message},
                        {"truth_pixels", v.truth_pixels},
                        {"ms", v.ms}});
    inhand["views_detail"] = detail;
  }
  inhand["note"] = note;
  for (const auto& [name, s] : groups) inhand["groups"][name] = s.toJson();
  return {{"format", kInHandExperimentFormat},
          {"version", kInHandExperimentVersion},
          {"experiment", "segmentation"},
          {"inhand", inhand}};
}

InHandExperimentResult InHandExperimentResult::fromJson(const Json& j, const std::string& where) {
  requireResultFormat(j, kInHandExperimentFormat, kInHandExperimentVersion, where,
                      "mop experiment segmentation --out DIR");
  const std::string exp = requireJson<std::string>(j, "experiment", where);
  if (exp != "segmentation")
    throw IoError(where, "field 'experiment' is '" + exp + "', expected 'segmentation'");
  if (!j.contains("inhand") || !j.at("inhand").is_object())
    throw IoError(where, "field 'inhand': expected an object");
  const Json& in = j.at("inhand");
  const std::string w = where + ": inhand";
  InHandExperimentResult r;
  r.all = InHandSummary::fromJson(in, w);
  r.source = requireJson<std::string>(in, "source", w);
  r.note = requireJson<std::string>(in, "note", w);
  r.seed = requireJson<std::uint64_t>(in, "seed", w);
  r.box_size_m = requireJson<std::map<std::string, double>>(in, "box_size_m", w);
  r.segmenter.use_disparity = requireJson<bool>(in, "stereo", w);
  if (!in.contains("segmenter")) throw IoError(w, "missing field 'segmenter'");
  const Json& so = in.at("segmenter");
  const std::string ws = w + ".segmenter";
  InHandSegmenterOptions& o = r.segmenter;
  r.extended = requireJson<bool>(so, "extended", ws);
  o.inner_box_scale = requireJson<double>(so, "inner_box_scale", ws);
  o.reestimate_iterations = requireJson<int>(so, "reestimate_iterations", ws);
  o.object_model_near_only = requireJson<bool>(so, "object_model_near_only", ws);
  o.inner_depth_margin = requireJson<double>(so, "inner_depth_margin_m", ws);
  o.self_color_model = requireJson<bool>(so, "self_color_model", ws);
  o.component_by_evidence = requireJson<bool>(so, "component_by_evidence", ws);
  o.background_from_far = requireJson<bool>(so, "background_from_far", ws);
  o.max_cut_nodes = requireJson<int>(so, "max_cut_nodes", ws);
  o.max_training_samples = requireJson<int>(so, "max_training_samples", ws);
  o.object_log_prior = requireJson<double>(so, "object_log_prior", ws);
  o.edge_log_prior = requireJson<double>(so, "edge_log_prior", ws);
  o.background_outlier_log_density = requireJson<double>(so, "background_outlier_log_density", ws);
  o.disparity_scale = requireJson<double>(so, "disparity_scale", ws);
  const std::string matcher = requireJson<std::string>(so, "matcher", ws);
  if (matcher != "sgbm" && matcher != "bm")
    throw IoError(ws, "field 'matcher': '" + matcher + "', expected sgbm or bm");
  o.matcher = matcher == "sgbm" ? StereoMatcher::kSemiGlobal : StereoMatcher::kBlockMatching;
  if (in.contains("groups")) {
    if (!in.at("groups").is_object()) throw IoError(w, "field 'groups': expected an object");
    for (const auto& [name, g] : in.at("groups").items())
      r.groups[name] = InHandSummary::fromJson(g, w + ".groups." + name);
  }
  if (in.contains("views_detail")) {
    RenderedSourceInfo info;
    info.encoder_noise_deg = requireJson<double>(in, "encoder_noise_deg", w);
    info.self_model = requireJson<bool>(in, "self_model", w);
    info.views_replaced = requireJson<int>(in, "views_replaced_object_hidden", w);
    if (!in.contains("viewpoint_band_deg")) throw IoError(w, "missing field 'viewpoint_band_deg'");
    const Json& band = in.at("viewpoint_band_deg");
    const auto theta = requireJson<std::vector<int>>(band, "theta", w + ".viewpoint_band_deg");
    const auto phi = requireJson<std::vector<int>>(band, "phi", w + ".viewpoint_band_deg");
    if (theta.size() != 2 || phi.size() != 2)
      throw IoError(w + ".viewpoint_band_deg", "expected [lo, hi] for theta and phi");
    info.theta_band_deg = {theta[0], theta[1]};
    info.phi_band_deg = {phi[0], phi[1]};
    r.rendered = info;
    const Json& detail = in.at("views_detail");
    if (!detail.is_array()) throw IoError(w, "field 'views_detail': expected an array");
    for (std::size_t i = 0; i < detail.size(); ++i) {
      const std::string wv = w + ".views_detail[" + std::to_string(i) + "]";
      InHandViewScore v;
      v.group = requireJson<std::string>(detail[i], "group", wv);
      v.object = requireJson<std::string>(detail[i], "object", wv);
      v.viewpoint_deg = {requireJson<double>(detail[i], "theta_deg", wv),
                         requireJson<double>(detail[i], "phi_deg", wv)};
      v.iou = requireJson<double>(detail[i], "iou", wv);
      v.ok = requireJson<bool>(detail[i], "ok", wv);
      v.message = requireJson<std::string>(detail[i], "message", wv);
      v.truth_pixels = requireJson<int>(detail[i], "truth_pixels", wv);
      v.ms = requireJson<double>(detail[i], "ms", wv);
      r.views.push_back(std::move(v));
    }
  }
  return r;
}

}  // namespace mop::segment
