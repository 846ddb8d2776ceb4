// The root of the `mop` command line, shared by the full tool (main.cpp) and the front (front.cpp).

#include "app.hpp"

#include <iostream>
#include <stdexcept>

#include "mop/core/error.hpp"
#include "mop/core/version.hpp"

namespace mop::cli {

namespace {
struct TopCommand {
  const char* name;
  const char* help;
  bool group;  //!< needs one of its own subcommands (`mop bench scene`, `mop synth inhand`, ...)
};

// Every top-level command in --help order; the register*Command functions fill them in.
const std::vector<TopCommand>& topCommands() {
  static const std::vector<TopCommand> k = {
      {"bench", "speed, with peer libraries on the same input in the same run", true},
      {"demo",
       "the main job: train the classifier on simulated data, label real table-top scenes, "
       "recognise objects in the simulated iCub's hand, and write DIR/report.html (its path "
       "is the last line on stdout)",
       false},
      {"experiment", "reproduce the dissertation's experiments", true},
      {"active",
       "chapter 3 pieces: learn objects by exploration, recognise a held object by turning it",
       true},
      {"eval-seg",
       "score the scene segmentation and PCL peers on labelled clouds (mOSD, mop synth tabletop)",
       false},
      {"classify", "classify every view of a feature file with a trained model", false},
      {"features", "compute the descriptors of sec. 2.4 for every view of a dataset, or list them",
       false},
      {"fuse",
       "register a time-of-flight depth image to a colour image (sec. 2.3.1) and write the fused "
       "view (colour, valid mask, organized cloud in the colour camera frame)",
       false},
      {"info",
       "what a cloud (.pcd), Kinect frame (*_depth.tiff), mop dataset, Washington RGB-D dataset, "
       "model or memory holds",
       false},
      {"report",
       "figures + report.html from experiment outputs: finds the outputs of mop experiment "
       "categorization|active|rotation|vtm|segmentation, mop eval-seg --json and mop scene --out "
       "in DIR and its subfolders, draws the dissertation's figures (Table 3/4, Fig. 16-22, 26, "
       "32-34, 43-45, 49) with Debian's python3 + matplotlib and writes OUTDIR/report.html",
       false},
      {"synth", "generate data with the simulator (turntable, in-hand rig, table-top scenes)",
       true},
      {"scene",
       "object candidates in a table-top scene: plane RANSAC, region of interest, mean-shift "
       "clustering (sec. 2.6.4) and, by default, convex merge, support split and container merge",
       false},
      {"train",
       "train the composite 2D+3D classifier (sec. 2.5) on every view of a feature file (mop "
       "features) or a dataset",
       false},
  };
  return k;
}
}  // namespace

void printJson(const Json& j) { std::cout << j.dump(2) << std::endl; }

std::unique_ptr<CLI::App> makeRootApp(GlobalOptions& g) {
  auto app = std::make_unique<CLI::App>(
      "mop - multimodal object perception for robotics (colour + depth categorisation, "
      "active in-hand recognition)");
  app->require_subcommand(1);
  app->set_version_flag("--version", std::string("mop ") + mop::versionString());
  app->add_flag("-q,--quiet", g.quiet, "no progress output on stderr");
  for (const TopCommand& c : topCommands()) {
    CLI::App* cmd = app->add_subcommand(c.name, c.help);
    if (c.group) cmd->require_subcommand(1);
  }
  return app;
}

CLI::App* topCommand(CLI::App& app, const std::string& name) {
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    if (sub->get_name() == name) return sub;
  throw std::logic_error("mop: top-level command '" + name + "' is not in apps/mop/app.cpp");
}

int parseAndRun(CLI::App& app, const std::vector<std::string>& args) {
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them reversed
  try {
    app.parse(reversed);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const UsageError& e) {
    std::cerr << "mop: " << e.what() << "\n";
    return 2;
  } catch (const mop::InvalidArgument& e) {
    std::cerr << "mop: invalid argument: " << e.what() << "\n";
    return 2;
  } catch (const mop::Error& e) {
    std::cerr << "mop: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "mop: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace mop::cli
