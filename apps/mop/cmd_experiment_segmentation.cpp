// mop experiment segmentation: the in-hand figure/ground evaluation (sec. 3.1.2, Fig. 26) —
// mean IoU of mop::segment's masks against ground truth and the time per eye image.
// The table-top half (mOSD) is `mop eval-seg` (mop::scene).

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli.hpp"
#include "mop/active/segmentation_source.hpp"
#include "mop/core/check.hpp"
#include "mop/core/files.hpp"
#include "mop/scene/candidate_view.hpp"
#include "mop/segment/inhand_experiment.hpp"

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

// The segmenter's options from the flags: --extended picks the base, the other flags only
// switch options on (they add to --extended's set, never remove from it).
segment::InHandSegmenterOptions segmenterOptions(const SegArgs& a) {
  segment::InHandSegmenterOptions opt =
      a.extended ? segment::extendedOptions() : segment::InHandSegmenterOptions{};
  opt.use_disparity = !a.mono;
  opt.seed = a.seed;
  if (a.inner_scale > 0) opt.inner_box_scale = a.inner_scale;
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
  return opt;
}

// --source sim: the rendered rig (mop::active), else the procedural scenes (mop::segment).
std::unique_ptr<segment::InHandSampleSource> sampleSource(const SegArgs& a) {
  if (a.source != "sim") return std::make_unique<segment::SyntheticInHandSource>(a.box_size);
  active::RigInHandSourceOptions o;
  o.sets = splitList(a.sets);
  requireField(a.sets.empty() || !o.sets.empty(), "--sets", a.sets, "names no in-hand preset");
  o.box_size_m = a.box_size;
  o.encoder_noise_deg = a.encoder_noise_deg;
  o.table_samples = a.table_samples;
  o.stereo = !a.mono;
  o.self_model = a.self_model;
  return std::make_unique<active::RigInHandSource>(o);
}

void runSegmentationExperiment(const SegArgs& a, const GlobalOptions& g) {
  requireField(a.views >= 1, "--views", a.views, "must be >= 1");
  requireField(a.box_size == 0 || (a.box_size > 0 && a.box_size < 2), "--box-size", a.box_size,
               "must be 0 (default) or in (0, 2) [m]");
  requireField(a.encoder_noise_deg >= 0 && a.encoder_noise_deg <= 10, "--encoder-noise",
               a.encoder_noise_deg, "must be in [0, 10] [deg]");
  requireField(a.table_samples >= 100, "--table-samples", a.table_samples, "must be >= 100");
  requireField(a.worst >= 0 && a.worst <= 100, "--worst", a.worst, "must be in [0, 100]");
  segment::InHandExperimentOptions o;
  o.views = a.quick ? std::min(a.views, 12) : a.views;
  o.seed = a.seed;
  o.segmenter = segmenterOptions(a);
  o.extended = a.extended;
  o.examples = a.examples;
  o.worst = a.worst;
  o.validate();
  const std::unique_ptr<segment::InHandSampleSource> source = sampleSource(a);
  fs::create_directories(a.out);
  const segment::InHandExperimentResult r = segment::runInHandExperiment(o, *source, g.progress());

  const Json j = r.toJson();
  writeJsonFile((fs::path(a.out) / "segmentation_inhand.json").string(), j);
  if (!r.examples.empty())
    scene::writePngAtomic((fs::path(a.out) / "segmentation_inhand_examples.png").string(),
                          r.examples);
  for (std::size_t page = 0; page < r.worst_pages.size(); ++page) {
    char name[64];
    std::snprintf(name, sizeof name, "segmentation_inhand_worst_%02zu.png", page);
    scene::writePngAtomic((fs::path(a.out) / name).string(), r.worst_pages[page]);
  }
  if (a.json) {
    printJson(j);
  } else {
    std::cout << "in-hand segmentation (" << a.source << ", " << r.all.views << " views): mean IoU "
              << r.all.mean_iou << ", median " << r.all.median_iou << ", " << r.all.mean_ms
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
