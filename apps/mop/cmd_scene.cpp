// mop scene CLOUD|FRAME [--model MODEL] [--json] [--out DIR]: object candidates in a table-top
// scene (sec. 2.6.4), labelled by a classifier model when one is given (Fig. 23).
// mop eval-seg DIR [--json]: the scene pipeline and two PCL peers scored on labelled clouds (mOSD,
// mop synth tabletop) by scene::evaluateSegmentation.

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "cli.hpp"
#include "mop/classify/model_file.hpp"
#include "mop/classify/scene_labels.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/io/kinect.hpp"
#include "mop/io/pcd.hpp"
#include "mop/scene/candidate_view.hpp"
#include "mop/scene/evaluate_segmentation.hpp"
#include "mop/scene/table_top.hpp"

namespace mop::cli {
namespace {

namespace fs = std::filesystem;
using scene::TableTopOptions;

// The input of `mop scene`: a PCD cloud, or a Kinect frame (<stem>_depth.tiff, <stem>_rgb.tiff,
// <stem>.xml; any of them or the stem names it) turned into an organized cloud. A frame carries
// its camera; for PCD clouds it is fitted (estimateCamera) when needed.
struct SceneInput {
  CloudXYZRGBA cloud;
  std::optional<PinholeCamera> camera;
  std::string stem;  // output file names
};

SceneInput loadSceneInput(const std::string& path) {
  SceneInput in;
  std::error_code ec;
  bool kinect = io::looksLikeKinectFrame(path);
  if (!kinect && fs::path(path).extension() != ".pcd") {  // the frame's .xml or its stem
    try {
      kinect = fs::exists(io::kinectFramePaths(path).depth, ec);
    } catch (const IoError&) {
    }
  }
  if (kinect) {
    const RgbdFrame f = io::readKinectFrame(path);
    in.cloud = *toOrganizedCloud(f);
    in.camera = f.camera;
    in.stem = fs::path(io::kinectFramePaths(path).xml).stem().string();
    return in;
  }
  in.cloud = *io::readPcdXYZRGBA(path);
  in.stem = fs::path(path).stem().string();
  return in;
}

// The model of --model, with the mode checked before any work.
std::unique_ptr<classify::ViewClassifier> loadSceneClassifier(const std::string& path,
                                                              const std::string& mode) {
  classify::ModelFile m = classify::loadModel(path);
  if (!mode.empty() && !m.classifier.hasMode(mode))
    throw UsageError("--mode " + mode + ": not in the model " + path);
  return std::make_unique<classify::ViewClassifier>(std::move(m), mode);
}

// Options shared by `scene` and `eval-seg`.
void addSceneOptions(CLI::App* cmd, TableTopOptions& o, std::string& kernel, bool& plain) {
  cmd->add_option("--bandwidth", o.mean_shift.bandwidth, "mean-shift bandwidth [m]")
      ->capture_default_str();
  cmd->add_option("--kernel", kernel, "mean-shift kernel: flat or gaussian")->capture_default_str();
  cmd->add_option("--bin-size", o.mean_shift.bin_size, "mean-shift voxel bin [m] (0 = none)")
      ->capture_default_str();
  cmd->add_option("--seed-spacing", o.mean_shift.seed_spacing,
                  "mean-shift seed grid [m] (0 = every bin)")
      ->capture_default_str();
  cmd->add_option("--min-points", o.min_cluster_points, "drop clusters with fewer points")
      ->capture_default_str();
  cmd->add_option("--plane-threshold", o.plane.distance_threshold, "RANSAC inlier distance [m]")
      ->capture_default_str();
  cmd->add_option("--roi-x", o.roi.size_x, "region of interest along the table x [m]")
      ->capture_default_str();
  cmd->add_option("--roi-y", o.roi.size_y, "region of interest along the table y [m]")
      ->capture_default_str();
  cmd->add_option("--roi-min-height", o.roi.min_height,
                  "lowest point above the table [m] (default changed from 1 cm to 5 mm: higher "
                  "recall on mOSD, docs/scene.md)")
      ->capture_default_str();
  cmd->add_option("--roi-height", o.roi.max_height, "region of interest height [m]")
      ->capture_default_str();
  cmd->add_option("--seed", o.plane.seed, "RANSAC seed")->capture_default_str();
  cmd->add_flag("--convex-merge", o.convex_merge.enabled,
                "beyond the dissertation (on by default; with --plain: only this cue): split "
                "clusters into connected fragments and re-merge "
                "them across convex boundaries (normal cue)");
  cmd->add_option("--connect-radius", o.convex_merge.connect_radius,
                  "--convex-merge: neighbour distance of voxel bins [m]")
      ->capture_default_str();
  cmd->add_option("--normal-radius", o.convex_merge.normal_radius,
                  "--convex-merge: PCA radius of the bin normals [m]")
      ->capture_default_str();
  cmd->add_option("--flat-tolerance", o.convex_merge.flat_tolerance_deg,
                  "--convex-merge: normals closer than this count as flat [deg]")
      ->capture_default_str();
  cmd->add_option("--convex-fraction", o.convex_merge.min_convex_fraction,
                  "--convex-merge: merge when this share of the boundary is convex or flat")
      ->capture_default_str();
  cmd->add_flag("--plain", plain,
                "the dissertation's pipeline alone (sec. 2.6.4): mean shift at 8 cm, no cues, no "
                "colour edge, no "
                "footprint split; --bandwidth and the cue flags given with it still apply");
  cmd->add_flag_callback(
      "--cues",
      [&o] {
        o.convex_merge.enabled = true;
        o.support_split.enabled = true;
        o.container_merge.enabled = true;
      },
      "beyond the dissertation, on by default: --convex-merge --support-split --container-merge "
      "(normal cues; bandwidth unchanged; after --plain: the plain bandwidth with the cues)");
  cmd->add_flag("--support-split", o.support_split.enabled,
                "beyond the dissertation (on by default): split objects standing on others at the "
                "visible top "
                "face below them");
  cmd->add_flag(
      "--container-merge", o.container_merge.enabled,
      "beyond the dissertation (on by default): join a concave cluster (a bowl's inside) with the "
      "cluster of the same height next to it (its outside)");
  cmd->add_option("--container-gap", o.container_merge.bridge_radius,
                  "--container-merge: largest gap between inside and outside [m]")
      ->capture_default_str();
  cmd->add_option("--container-concave", o.container_merge.min_concave_fraction,
                  "--container-merge: concave share of the curved surface of an inside")
      ->capture_default_str();
  cmd->add_option("--support-min-height", o.support_split.min_support_height,
                  "--support-split: lowest support face above the table [m]")
      ->capture_default_str();
  cmd->add_option("--color-tolerance", o.convex_merge.color_tolerance,
                  "--convex-merge: colour cue, concave boundaries of similar RGB (distance below "
                  "this, 0 = off) merge too")
      ->capture_default_str();
  cmd->add_option("--color-edge", o.convex_merge.color_edge,
                  "--convex-merge: colour edge, flat boundaries whose chromaticity differs by more "
                  "than this "
                  "(0-1.4, 0 = off) do not merge")
      ->capture_default_str();
  cmd->add_flag(
      "--footprint-split", o.footprint_split.enabled,
      "beyond the dissertation (on by default): cut clusters whose top-view footprint has a neck "
      "(objects side by side in contact)");
  cmd->add_option("--footprint-solidity", o.footprint_split.max_solidity,
                  "--footprint-split: only footprints whose area / convex hull area is below this")
      ->capture_default_str();
  cmd->add_option("--footprint-neck", o.footprint_split.neck_ratio,
                  "--footprint-split: also cut where the footprint's width along its major axis "
                  "falls below this "
                  "share of its widest parts (0 = off)")
      ->capture_default_str();
  cmd->add_option("--footprint-neck-concave", o.footprint_split.neck_min_concave,
                  "--footprint-neck: cut only where at least this share of the bin pairs across "
                  "the cut is concave (0 = no check)")
      ->capture_default_str();
  cmd->add_flag("--color-edge-veto", o.convex_merge.color_edge_veto,
                "--color-edge: convex boundaries across the colour edge do not merge either");
}

// After parsing: --plain turns off the cues whose flags were not given and restores the
// dissertation's bandwidth (and no colour edge) unless --bandwidth (--color-edge) was given;
// the kernel name is parsed.
TableTopOptions finalSceneOptions(const CLI::App* cmd, TableTopOptions o, const std::string& kernel,
                                  bool plain) {
  o.mean_shift.kernel = scene::meanShiftKernelFromString(kernel);
  if (!plain) return o;
  const bool cues = cmd->count("--cues") > 0;
  const TableTopOptions d = TableTopOptions::dissertation();
  if (cmd->count("--bandwidth") == 0) o.mean_shift.bandwidth = d.mean_shift.bandwidth;
  if (cmd->count("--color-edge") == 0) o.convex_merge.color_edge = d.convex_merge.color_edge;
  if (!cues && cmd->count("--convex-merge") == 0) o.convex_merge.enabled = false;
  if (!cues && cmd->count("--support-split") == 0) o.support_split.enabled = false;
  if (!cues && cmd->count("--container-merge") == 0) o.container_merge.enabled = false;
  if (cmd->count("--footprint-split") == 0) o.footprint_split.enabled = false;
  return o;
}

// ---------------------------------------------------------------------------------------------
// mop scene

void runScene(const std::string& path, const TableTopOptions& o, bool json, const std::string& out,
              const std::string& model_path, const std::string& mode) {
  o.validate();
  // The model first: a bad model is reported before any work or output.
  std::unique_ptr<classify::ViewClassifier> classifier;
  if (!model_path.empty()) classifier = loadSceneClassifier(model_path, mode);
  SceneInput in = loadSceneInput(path);
  const bool organized = in.cloud.height > 1;
  if (classifier && !organized)
    throw DataError(path + ": unorganized cloud: candidates cannot become image views to classify");
  const classify::ScenePipelineResult run =
      classify::runScenePipeline(in.cloud, in.camera, o, classifier.get(), o.plane.seed);
  const scene::TableTopScene& s = run.scene;
  const double ms =
      run.scene.plane_ms + run.scene.roi_ms + run.scene.cluster_ms + run.scene.candidates_ms;
  if (!s.message.empty()) std::cerr << "mop scene: " << path << ": " << s.message << "\n";
  if (run.camera) in.camera = run.camera;
  if (!out.empty() && organized && !in.camera && !s.candidates.empty())
    in.camera = scene::estimateCamera(in.cloud);

  // Labels (Fig. 23: "class (confidence)").
  std::vector<scene::CandidateLabel> labels;
  if (classifier) labels = classify::candidateLabelTexts(run.labels, *classifier);
  Json doc = classify::sceneCandidatesJson(run, o, path, classifier.get(), model_path);

  if (!out.empty()) {
    if (!organized) {
      std::cerr << "mop scene: " << path << ": unorganized cloud, no annotated image written\n";
    } else {
      const PinholeCamera cam = in.camera ? *in.camera : scene::estimateCamera(in.cloud);
      const cv::Mat img = scene::drawCandidates(scene::cloudColorImage(in.cloud), cam, s, labels);
      fs::create_directories(out);
      const std::string img_path = (fs::path(out) / (in.stem + "_scene.png")).string();
      doc["image"] = img_path;
      scene::writePngAtomic(img_path, img);
      writeJsonFile((fs::path(out) / (in.stem + "_scene.json")).string(), doc);
    }
  }
  if (json) {
    printJson(doc);
    return;
  }
  std::cout << path << ": " << s.candidates.size() << " candidates (" << std::fixed
            << std::setprecision(1) << ms << " ms)\n";
  for (std::size_t k = 0; k < s.candidates.size(); ++k) {
    const auto& c = s.candidates[k];
    std::cout << "  #" << k << "  " << std::setw(6) << c.indices.size() << " points  centroid ["
              << std::setprecision(3) << c.centroid.x() << ", " << c.centroid.y() << ", "
              << c.centroid.z() << "] m  size " << c.box_in_table.sizes().x() << " x "
              << c.box_in_table.sizes().y() << " x " << c.box_in_table.sizes().z() << " m";
    if (classifier) std::cout << "  " << labels[k].text;
    std::cout << "\n";
  }
}

// ---------------------------------------------------------------------------------------------
// mop eval-seg

void runEvalSeg(const std::string& path, const scene::EvaluateSegmentationOptions& o, bool json,
                const GlobalOptions& g) {
  o.validate();
  const scene::SegmentationEvaluation e =
      scene::evaluateSegmentation(scene::listSceneClouds(path), o, g.progress());
  if (json) {
    printJson(e.toJson());
    return;
  }
  std::vector<std::string> order = scene::sceneSubsets();
  order.push_back("all");
  std::cout << std::left << std::setw(12) << "subset" << std::setw(15) << "method" << std::right
            << std::setw(8) << "objects" << std::setw(7) << "found" << std::setw(8) << "recall"
            << std::setw(8) << "prec." << std::setw(6) << "over" << std::setw(6) << "under"
            << std::setw(8) << "mIoU" << std::setw(9) << "ms"
            << "\n";
  auto row = [&](const std::string& subset, const std::string& method,
                 const scene::MethodEvaluation& m) {
    auto it = m.summary.find(subset);
    if (it == m.summary.end()) return;
    const auto& s = it->second;
    std::cout << std::left << std::setw(12) << subset << std::setw(15) << method << std::right
              << std::setw(8) << s.objects << std::setw(7) << s.found << std::fixed
              << std::setprecision(3) << std::setw(8) << s.recall() << std::setw(8) << s.precision()
              << std::setw(6) << s.over_segmented << std::setw(6) << s.under_segmented
              << std::setw(8) << s.meanIou() << std::setprecision(1) << std::setw(9)
              << s.msPerCloud() << "\n";
  };
  for (const auto& sub : order) {
    row(sub, "mop_meanshift", e.ours);
    for (const auto& [name, m] : e.peers) row(sub, name, m);
  }
}

}  // namespace

void registerSceneCommand(CLI::App& app, const GlobalOptions& /*g*/) {
  auto* cmd = topCommand(app, "scene");
  struct Args {
    std::string path, out, model, mode, kernel = "flat";
    bool json = false, plain = false;
    TableTopOptions o;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("CLOUD", a->path,
                  "point cloud (.pcd, organized or not) or Kinect frame (<stem>_depth.tiff, "
                  "<stem>_rgb.tiff, <stem>.xml or the stem)")
      ->required();
  cmd->add_option("--model", a->model,
                  "classifier model (mop train) labelling every candidate: label, confidence in "
                  "[-1, 1], per-class scores; the image shows 'label (confidence)' (Fig. 23)");
  cmd->add_option("--mode", a->mode, "--model: 2d, 3d or 2d+3d (default: the model's largest)");
  cmd->add_option("--out", a->out, "directory for the annotated image and candidates JSON");
  cmd->add_flag("--json", a->json, "print JSON on stdout");
  addSceneOptions(cmd, a->o, a->kernel, a->plain);
  cmd->callback([a, cmd]() {
    const TableTopOptions o = finalSceneOptions(cmd, a->o, a->kernel, a->plain);
    runScene(a->path, o, a->json, a->out, a->model, a->mode);
  });
}

void registerEvalSegCommand(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = topCommand(app, "eval-seg");
  struct Args {
    std::string path, kernel = "flat";
    bool json = false, no_peers = false, details = false, plain = false;
    TableTopOptions o;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("DIR", a->path, "folder of labelled .pcd clouds (or one cloud)")->required();
  cmd->add_flag("--details", a->details,
                "--json: per cloud, every object's verdict (found, over, under, partial, missed), "
                "best IoU, coverage and pieces");
  cmd->add_flag("--json", a->json, "print JSON on stdout");
  cmd->add_flag("--no-peers", a->no_peers, "skip the PCL peers");
  addSceneOptions(cmd, a->o, a->kernel, a->plain);
  cmd->callback([a, cmd, &g]() {
    scene::EvaluateSegmentationOptions o;
    o.segmentation = finalSceneOptions(cmd, a->o, a->kernel, a->plain);
    o.peers = !a->no_peers;
    o.details = a->details;
    runEvalSeg(a->path, o, a->json, g);
  });
}

}  // namespace mop::cli
