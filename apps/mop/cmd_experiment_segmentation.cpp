// mop experiment segmentation: the in-hand figure/ground evaluation (sec. 3.1.2, Fig. 26) —
// mean IoU of mop::segment's masks against ground truth and the time per eye image.
// The table-top half (mOSD) is `mop eval-seg` (mop::scene).

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "bind_options.hpp"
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
  std::string out, source = "synthetic", sets;
  bool quick = false, json = false, mono = false, extended = false;
  segment::InHandExperimentOptions experiment;  // --views, --seed, --worst
  active::RigInHandSourceOptions rig;           // --encoder-noise, --table-samples, ...
  segment::InHandSegmenterOptions segmenter;    // the segmenter's flags, over the base
  BoundOptions<segment::InHandSegmenterOptions> segmenter_flags;
};

// --source sim: the rendered rig (mop::active), else the procedural scenes (mop::segment).
std::unique_ptr<segment::InHandSampleSource> sampleSource(const SegArgs& a) {
  if (a.source != "sim") return std::make_unique<segment::SyntheticInHandSource>(a.rig.box_size_m);
  active::RigInHandSourceOptions o = a.rig;
  o.sets = splitList(a.sets);
  requireField(a.sets.empty() || !o.sets.empty(), "--sets", a.sets, "names no in-hand preset");
  o.stereo = !a.mono;
  return std::make_unique<active::RigInHandSource>(o);
}

void runSegmentationExperiment(const SegArgs& a, const GlobalOptions& g) {
  requireField(a.rig.box_size_m == 0 || (a.rig.box_size_m > 0 && a.rig.box_size_m < 2),
               "--box-size", a.rig.box_size_m, "must be 0 (default) or in (0, 2) [m]");
  segment::InHandExperimentOptions o = a.experiment;
  if (a.quick) o.views = std::min(o.views, 12);
  // --extended picks the base; the segmenter flags given on the command line apply on top.
  o.segmenter = a.extended ? segment::extendedOptions() : segment::InHandSegmenterOptions{};
  a.segmenter_flags.copyGiven(a.segmenter, o.segmenter);
  o.segmenter.use_disparity = !a.mono;
  o.segmenter.seed = o.seed;
  o.extended = a.extended;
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
  bindOptions(cmd, a->rig);
  bindOptions(cmd, a->experiment);
  cmd->add_flag("--mono", a->mono, "no stereo disparity cue");
  cmd->add_flag("--extended", a->extended,
                "start from segment::extendedOptions() (beyond the dissertation: inner box 0.45, "
                "background from far pixels, object model from the inner box's depth, body colour "
                "model, component by evidence, at most 4096 cut nodes); the other flags still "
                "apply");
  a->segmenter_flags = bindOptions(cmd, a->segmenter);
  cmd->add_flag("--quick", a->quick, "at most 12 views per group");
  cmd->add_flag("--json", a->json, "print JSON on stdout");
  cmd->callback([a, &g]() { runSegmentationExperiment(*a, g); });
}

}  // namespace mop::cli
