// mop experiment segmentation: the in-hand figure/ground evaluation (sec. 3.1.2, Fig. 26) —
// mean IoU of mop::segment's masks against ground truth and the time per eye image.
// The table-top half (mOSD) is `mop eval-seg` (mop::scene).

#include <algorithm>
#include <map>
#include <filesystem>
#include <iostream>
#include <numeric>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli.hpp"
#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/core/rng.hpp"
#include "mop/segment/inhand_segmenter.hpp"
#include "mop/segment/synthetic_scene.hpp"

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
  double box_size = 0.19;  // [m]
  bool mono = false;
  int examples = 6;
};

struct Sample {
  std::string group;
  cv::Mat left, right, truth;
  PinholeCamera camera;
  double baseline = 0;
  segment::ObjectBox box;
};

struct Scores {
  std::vector<double> iou, ms;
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
  return {{"synthetic-hand", base}, {"synthetic-nohand", nohand}, {"synthetic-fk-error-2.5cm", err}};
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

void runSegmentationExperiment(const SegArgs& a, const GlobalOptions& g) {
  requireField(a.views >= 1, "--views", a.views, "must be >= 1");
  requireField(a.box_size > 0 && a.box_size < 2, "--box-size", a.box_size, "must be in (0, 2) [m]");
  if (a.source != "synthetic")
    throw UsageError("--source " + a.source + ": only 'synthetic' is available in this build");
  fs::create_directories(a.out);
  const int views = a.quick ? std::min(a.views, 12) : a.views;

  segment::InHandSegmenterOptions opt;
  opt.use_disparity = !a.mono;
  opt.seed = a.seed;
  const segment::InHandSegmenter seg(opt);
  const auto groups = syntheticGroups();

  std::map<std::string, Scores> by_group;
  Scores all;
  std::vector<cv::Mat> tiles;
  Progress progress("segmentation (in-hand)", groups.size() * views, g.progress());
  for (std::size_t gi = 0; gi < groups.size(); ++gi) {
    for (int v = 0; v < views; ++v) {
      const Sample x = syntheticSample(groups[gi].first, groups[gi].second,
                                       deriveSeed(a.seed, gi * 100000 + v), a.box_size);
      segment::StereoInput st;
      if (!a.mono) st = segment::StereoInput{x.right, {}, x.baseline};
      const segment::InHandSegmentation r = seg.segment(x.left, x.camera, x.box, st);
      Scores& gs = by_group[x.group];
      if (!r.ok) {
        ++gs.failed;
        ++all.failed;
      }
      const double iou = segment::maskIoU(r.mask, x.truth);
      gs.iou.push_back(iou);
      gs.ms.push_back(r.timing.total_ms);
      all.iou.push_back(iou);
      all.ms.push_back(r.timing.total_ms);
      if (v < a.examples / int(groups.size()) + 1 && int(tiles.size()) < a.examples)
        tiles.push_back(exampleTile(x, r));
      progress.advance();
    }
  }
  progress.finish();

  Json j;
  j["experiment"] = "segmentation";
  Json inhand = summarize(all);
  inhand["source"] = a.source;
  inhand["stereo"] = !a.mono;
  inhand["box_size_m"] = a.box_size;
  inhand["seed"] = a.seed;
  inhand["image_size"] = {320, 240};
  inhand["note"] =
      "synthetic: procedural ray-cast scenes (mop::segment::makeSyntheticInHandScene), not the "
      "mop::sim in-hand rig; mean_ms is wall-clock per image in this run (speed: bench_segment)";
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
  cmd->add_option("--source", a->source, "where the views come from")
      ->check(CLI::IsMember({"synthetic"}))
      ->capture_default_str();
  cmd->add_option("--views", a->views, "views per group")->capture_default_str();
  cmd->add_option("--seed", a->seed, "seed of scenes and segmenter")->capture_default_str();
  cmd->add_option("--box-size", a->box_size, "edge of the expected-object box [m]")
      ->capture_default_str();
  cmd->add_flag("--mono", a->mono, "no stereo disparity cue");
  cmd->add_flag("--quick", a->quick, "at most 12 views per group");
  cmd->add_flag("--json", a->json, "print JSON on stdout");
  cmd->callback([a, &g]() { runSegmentationExperiment(*a, g); });
}

}  // namespace mop::cli
