// mop features DATASET --out FILE: every descriptor of sec. 2.4 for every view of a mop dataset
// or of a Washington RGB-D Object Dataset folder (its turntable views).
// mop features --list [--json]: the descriptors with modality, dimension and bag-of-words flag.

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "bind_options.hpp"
#include "cli.hpp"
#include "dataset_views.hpp"
#include "mop/core/error.hpp"
#include "mop/core/json.hpp"
#include "mop/features/extraction.hpp"
#include "mop/features/feature_file.hpp"
#include "mop/features/registry.hpp"

namespace mop::cli {

void registerFeaturesCommand(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = topCommand(app, "features");
  struct Args {
    std::string dataset, out, descriptors, descriptor_options;
    DatasetViewOptions views;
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
    const auto registry = features::builtinRegistry();
    if (a->list) {
      Json list = Json::array();
      for (const auto& name : registry.names()) {
        const auto d = registry.create(name);
        list.push_back({{"name", name},
                        {"modality", features::toString(d.modality)},
                        {"dim", d.dim()},
                        {"bow", d.isBagOfWords()},
                        {"options", d.options}});
      }
      if (a->json) {
        printJson({{"descriptors", list}});
      } else {
        for (const auto& d : list)
          std::cout << d["name"].get<std::string>() << "  " << d["modality"].get<std::string>()
                    << "  dim " << d["dim"]
                    << (d["bow"].get<bool>() ? "  (local, bag of words)" : "") << "\n";
      }
      return;
    }
    if (a->dataset.empty()) throw UsageError("features: DATASET is required (or --list)");
    if (a->out.empty()) throw UsageError("features: --out FILE is required");
    std::vector<std::string> names =
        a->descriptors.empty() ? registry.names() : splitList(a->descriptors);
    const std::vector<features::DescriptorInstance> selected =
        features::createDescriptors(registry, names, a->descriptor_options);
    const auto source = datasetViews(a->dataset, a->views);
    features::ExtractionOptions eo;
    eo.threads = a->threads;
    eo.resume = !a->no_resume;
    const auto r = features::extractFeatures(*source, selected, datasetId(a->dataset, a->views),
                                             a->out, eo, g.progress());
    if (a->json) {
      printJson({{"out", a->out},
                 {"views", r.views},
                 {"computed", r.computed},
                 {"resumed", r.resumed},
                 {"descriptors", names}});
    } else if (!g.quiet) {
      std::cerr << "features: " << r.views << " views (" << r.computed << " computed, " << r.resumed
                << " resumed) -> " << a->out << "\n";
    }
  });
}

}  // namespace mop::cli
