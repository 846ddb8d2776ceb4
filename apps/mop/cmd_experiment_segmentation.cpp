// mop experiment segmentation: the in-hand figure/ground evaluation (sec. 3.1.2, Fig. 26) —
// mean IoU of mop::segment's masks against ground truth and the time per eye image, run by
// active::runSegmentationRun. The table-top half (mOSD) is `mop eval-seg` (mop::scene).

#include <iostream>
#include <memory>

#include "bind_options.hpp"
#include "cli.hpp"
#include "mop/active/segmentation_source.hpp"

namespace mop::cli {

void registerExperimentSegmentationCommand(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = experimentCommand(app)->add_subcommand(
      "segmentation", "in-hand figure/ground segmentation (sec. 3.1.2): mean IoU and ms/image");
  struct Args {
    active::SegmentationRun run;
    segment::InHandSegmenterOptions segmenter;  // the segmenter's flags, over the base
    BoundOptions<segment::InHandSegmenterOptions> segmenter_flags;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  bindOptions(cmd, a->run);
  bindOptions(cmd, a->run.rig);
  bindOptions(cmd, a->run.experiment);
  cmd->add_flag("--extended", a->run.extended,
                "start from segment::extendedOptions() (beyond the dissertation: inner box 0.45, "
                "background from far pixels, object model from the inner box's depth, body colour "
                "model, component by evidence, at most 4096 cut nodes); the other flags still "
                "apply");
  a->segmenter_flags = bindOptions(cmd, a->segmenter);
  cmd->add_flag("--json", a->json, "print JSON on stdout");
  cmd->callback([a, &g]() {
    active::SegmentationRun run = a->run;
    // --extended picks the base; the segmenter flags given on the command line apply on top.
    run.experiment.segmenter =
        run.extended ? segment::extendedOptions() : segment::InHandSegmenterOptions{};
    a->segmenter_flags.copyGiven(a->segmenter, run.experiment.segmenter);
    const segment::InHandExperimentResult r = active::runSegmentationRun(run, g.progress());
    if (a->json)
      printJson(r.toJson());
    else
      std::cout << "in-hand segmentation (" << run.source << ", " << r.all.views
                << " views): mean IoU " << r.all.mean_iou << ", median " << r.all.median_iou << ", "
                << r.all.mean_ms << " ms/image; results in " << run.out << "\n";
  });
}

}  // namespace mop::cli
