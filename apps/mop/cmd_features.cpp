// mop features DATASET --out FILE: every descriptor of sec. 2.4 for every view of a mop dataset
// or of a Washington RGB-D Object Dataset folder (its turntable views).
// mop features --list [--json]: the descriptors with modality, dimension and bag-of-words flag.

#include <iostream>

#include "bind_options.hpp"
#include "cli.hpp"
#include "mop/classify/dataset_views.hpp"
#include "mop/features/registry.hpp"

namespace mop::cli {

void registerFeaturesCommand(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = topCommand(app, "features");
  struct Args {
    std::string dataset, out, descriptors, descriptor_options;
    classify::DatasetViewOptions views;
    int threads = 0;
    bool list = false, json = false, no_resume = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("DATASET", a->dataset,
                  "mop dataset directory or Washington RGB-D Object Dataset folder");
  cmd->add_option("--out", a->out, "feature file to write (docs/formats.md, 'mop feature file')");
  cmd->add_option("--descriptors", a->descriptors,
                  "comma-separated descriptor names (default: all registered)");
  cmd->add_option(
      "--descriptor-options", a->descriptor_options,
      "JSON file {\"<descriptor>\": {<field>: value, ...}, ...}: options other than the "
      "defaults (fields as in --list --json); the feature file records them");
  cmd->add_option("--threads", a->threads, "worker threads (0 = one per core)")
      ->check(CLI::Range(0, 256));
  bindOptions(cmd, a->views);
  cmd->add_flag("--no-resume", a->no_resume, "ignore an unfinished FILE.partial and start over");
  cmd->add_flag("--list", a->list, "list the descriptors instead of computing them");
  cmd->add_flag("--json", a->json, "print JSON on stdout");
  cmd->callback([a, &g]() {
    if (a->list) {
      const auto registry = features::builtinRegistry();
      if (a->json)
        printJson({{"descriptors", features::describeDescriptors(registry)}});
      else
        std::cout << features::describeDescriptorsText(registry);
      return;
    }
    if (a->dataset.empty()) throw UsageError("features: DATASET is required (or --list)");
    if (a->out.empty()) throw UsageError("features: --out FILE is required");
    features::ExtractionOptions eo;
    eo.threads = a->threads;
    eo.resume = !a->no_resume;
    const std::vector<std::string> names = splitList(a->descriptors);
    const auto r = classify::extractDatasetFeatures(
        a->dataset, a->views, names, a->descriptor_options, a->out, eo, g.progress());
    if (a->json) {
      printJson({{"out", a->out},
                 {"views", r.views},
                 {"computed", r.computed},
                 {"resumed", r.resumed},
                 {"descriptors", names.empty() ? features::builtinRegistry().names() : names}});
    } else if (!g.quiet) {
      std::cerr << "features: " << r.views << " views (" << r.computed << " computed, " << r.resumed
                << " resumed) -> " << a->out << "\n";
    }
  });
}

}  // namespace mop::cli
