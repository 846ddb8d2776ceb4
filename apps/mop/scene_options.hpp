#pragma once
// The table-top segmentation flags shared by `mop scene` and `mop eval-seg`: the fields of
// scene::TableTopOptions (described in mop/scene/table_top.hpp) plus --plain and --cues.

#include <CLI/CLI.hpp>

#include "bind_options.hpp"
#include "mop/scene/table_top.hpp"

namespace mop::cli {

struct SceneFlags {
  scene::TableTopOptions options;
  bool plain = false, cues = false;
  BoundOptions<scene::TableTopOptions> bound;

  //! After parsing: the options with --plain and --cues applied (scene::applyPlainAndCues).
  scene::TableTopOptions resolve() const {
    return scene::applyPlainAndCues(options, plain, cues,
                                    [this](const std::string& n) { return bound.given(n); });
  }
};

inline void addSceneOptions(CLI::App* cmd, SceneFlags& f) {
  f.bound = bindOptions(cmd, f.options);
  cmd->add_flag("--plain", f.plain,
                "the dissertation's pipeline alone (sec. 2.6.4): mean shift at 8 cm, no cues, no "
                "colour edge, no footprint split; --bandwidth and the cue flags given with it "
                "still apply");
  cmd->add_flag("--cues", f.cues,
                "beyond the dissertation, on by default: --convex-merge --support-split "
                "--container-merge (normal cues; bandwidth unchanged; after --plain: the plain "
                "bandwidth with the cues)");
}

}  // namespace mop::cli
