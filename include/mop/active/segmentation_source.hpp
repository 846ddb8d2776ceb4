#pragma once
//! \file segmentation_source.hpp
//! The rendered iCub rig as a view source of the in-hand segmentation experiment
//! (segment::runInHandExperiment, `mop experiment segmentation --source sim`).

#include <memory>
#include <string>
#include <vector>

#include "mop/core/options.hpp"
#include "mop/core/progress.hpp"
#include "mop/segment/inhand_experiment.hpp"

namespace mop::active {

struct RigInHandSourceOptions {
  //! In-hand presets (sim::inHandPresetNames), one group each; empty = all of them.
  std::vector<std::string> sets;
  double box_size_m = 0;  //!< edge of the expected-object box; 0 = expectedBoxEdge of the set
  double encoder_noise_deg = 0.5;     //!< noise of the joint readings the box is computed from
  std::size_t table_samples = 20000;  //!< joint samples of each viewpoint table
  bool stereo = true;                 //!< render the second eye
  bool self_model = false;            //!< the samples carry the robot's predicted self mask
  //! InvalidArgument naming the field (an unknown preset: the message lists the names).
  void validate() const;

  //! The flags of `mop experiment segmentation --source sim` (`sets` and `stereo` have their
  //! own: `--sets` a comma-separated list, `--mono`).
  template <class Self, class V>
  static void describeFields(Self& o, V& v) {
    using options::field;
    v(o.encoder_noise_deg,
      field("--encoder-noise",
            "rendered rig: noise of the joint readings the box is computed from [deg]")
          .range(0, 10));
    v(o.self_model, field("--self-model",
                          "rendered rig: the robot predicts its own hand and arm "
                          "(self mask from the encoder readings) for the colour "
                          "models (beyond the dissertation)"));
    v(o.table_samples,
      field("--table-samples", "rendered rig: joint samples of the viewpoint table").atLeast(100));
    v(o.box_size_m,
      field("--box-size",
            "edge of the expected-object box [m], 0 = the default: 0.19 for synthetic; for sim "
            "1.15 x the largest object edge of the set + 2 cm"));
  }
};

//! For each preset, its objects in turn in the robot's hand (view v holds object v mod N), at
//! viewpoints drawn area-uniformly from the band the dissertation's robot reached (θ 0–90°,
//! φ 160–270°, sec. 3.6) and turned into joints by a viewpoint table per object (Eq. 13-14). The
//! expected-object box comes from forward kinematics of the *reported* joints (encoder noise),
//! as on the robot; the truth is the rig's visible-object mask. A view with fewer than 200 object
//! pixels (hand behind the table top, palm between eye and object) is replaced by a fresh
//! viewpoint (DataError after 50 tries). Groups are named "sim-PRESET".
class RigInHandSource : public segment::InHandSampleSource {
 public:
  //! Validates the options, then creates the renderer (UnavailableError without EGL).
  explicit RigInHandSource(const RigInHandSourceOptions& options);
  ~RigInHandSource() override;
  std::string name() const override { return "sim"; }
  std::vector<std::string> groups() const override;
  void beginGroup(std::size_t group, std::uint64_t seed, int views) override;
  segment::InHandSample sample(int v) override;
  std::string note() const override;
  std::optional<segment::RenderedSourceInfo> rendered() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

//! `mop experiment segmentation` as one call: the views of the procedural scenes
//! (`source` "synthetic") or of the rendered rig ("sim"), segmented and scored by
//! segment::runInHandExperiment, and its files written into `out`: segmentation_inhand.json, the
//! Fig. 26 examples (segmentation_inhand_examples.png) and the worst-view pages
//! (segmentation_inhand_worst_NN.png).
struct SegmentationRun {
  std::string out;                   //!< output folder (created)
  std::string source = "synthetic";  //!< synthetic | sim
  std::string sets;                  //!< sim: comma-separated presets ("" = all five)
  bool quick = false;                //!< at most 12 views per group
  bool mono = false;                 //!< no stereo disparity cue
  bool extended = false;             //!< recorded: the segmenter started from extendedOptions()
  segment::InHandExperimentOptions experiment;  //!< views, seed, worst; its segmenter is used
  RigInHandSourceOptions rig;                   //!< the rig's (and --box-size for both)

  template <class Self, class V>
  static void describeFields(Self& o, V& v) {
    using options::field;
    v(o.out, field("--out", "output directory").required());
    v(o.source, field("--source",
                      "where the views come from: synthetic (procedural ray-cast scenes) or sim "
                      "(the rendered iCub rig)")
                    .oneOf({"synthetic", "sim"}));
    v(o.sets, field("--sets", "--source sim: comma-separated in-hand presets (default: all five)"));
    v(o.mono, field("--mono", "no stereo disparity cue"));
    v(o.quick, field("--quick", "at most 12 views per group"));
  }
};

segment::InHandExperimentResult runSegmentationRun(const SegmentationRun& run,
                                                   const ProgressOptions& progress = {});

}  // namespace mop::active
