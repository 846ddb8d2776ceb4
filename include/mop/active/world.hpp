#pragma once
//! \file world.hpp
//! The in-hand worlds chapter 3 runs in, behind one description: the analytic box world
//! (`kind = "box"`, BoxWorld) or the rendered iCub rig holding an object set (`kind = "sim"`,
//! SimInHandEnvironment with a built-in preset or a mop-object-set JSON file). A world hands out
//! environments (one per worker thread) with the object turned in the hand by a grasp offset.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mop/active/box_world.hpp"
#include "mop/active/experiment.hpp"
#include "mop/active/memory_database.hpp"
#include "mop/active/recognizer_settings.hpp"
#include "mop/active/sim_environment.hpp"
#include "mop/core/json.hpp"
#include "mop/core/options.hpp"
#include "mop/sim/object_set.hpp"

namespace mop::active {

struct WorldOptions {
  std::string kind = "box";  //!< "box" or "sim"
  // kind = "box"
  int objects = 24;     //!< boxes; with "sim": at most this many objects of the set
  int palette = 6;      //!< side colours
  double noise = 0.01;  //!< observation noise per histogram bin
  // kind = "sim"
  std::string set = "office8";  //!< preset name or mop-object-set JSON file
  bool truth_mask = false;      //!< describe the renderer's mask instead of segmenting
  //! The rig's segmenter: "extended" (segment::extendedOptions(), the default) or "self-model"
  //! (the dissertation's pipeline + self mask, inner box 0.35: the earlier rig results).
  std::string segmenter = "extended";
  double encoder_noise_deg = 0.5;
  std::size_t table_samples = 20000;
  //! Reachable part of the view sphere; unset = defaultRegionOfSet (box world: sec. 3.6).
  std::optional<ViewRegion> region;
  std::uint64_t seed = 1;
  void validate() const;

  //! The fields as `mop experiment active|rotation|vtm` and `mop active` take them (`region` has
  //! no scalar flag: the CLI's `--region` takes it in degrees).
  template <class Self, class V>
  static void describeFields(Self& o, V& v) {
    using options::field;
    v(o.kind,
      field("--world",
            "box: analytic coloured boxes; sim: the rendered iCub rig holding an object set")
          .oneOf({"box", "sim"}));
    v(o.objects,
      field("--objects", "box: number of boxes; sim: at most this many objects of the set")
          .range(2, 2000));
    v(o.palette, field("--palette", "box: number of side colours").range(2, 64));
    v(o.noise,
      field("--noise", "box: observation noise (std. dev. per histogram bin)").range(0.0, 1.0));
    v(o.set, field("--set",
                   "sim: object set, a preset (boxes24, cups-dots, brown-cups, teaboxes, office8) "
                   "or a mop-object-set JSON file"));
    v(o.truth_mask,
      field("--truth-mask",
            "sim: describe the renderer's object mask instead of segmenting the eye image"));
    v(o.segmenter,
      field("--segmenter",
            "sim: in-hand segmenter, extended (segment::extendedOptions) or self-model "
            "(dissertation pipeline + self mask, inner box 0.35: the earlier rig results)")
          .oneOf({"extended", "self-model"}));
    v(o.encoder_noise_deg,
      field("--encoder-noise", "sim: joint encoder noise [deg]").range(0.0, 10.0));
    v(o.table_samples,
      field("--table-samples", "sim: joint samples of each viewpoint table").range(100, 10000000));
    v(o.seed, field("--seed", "seed of the world, the learning and the trials"));
  }
};

//! The reachable region the dissertation used for a set (sec. 3.6): elevation 20–90° for the
//! sets it ran on the real robot (office8, teaboxes, brown-cups), 0–90° otherwise; azimuth
//! 160–270°.
ViewRegion defaultRegionOfSet(const std::string& set);

class InHandWorld {
 public:
  //! Builds the world (the object set is loaded here: InvalidArgument for an unknown preset,
  //! IoError naming the file for a broken set file).
  explicit InHandWorld(const WorldOptions& options);
  const std::string& kind() const { return options_.kind; }
  const std::vector<std::string>& names() const { return names_; }
  const ViewRegion& region() const { return region_; }
  const WorldOptions& options() const { return options_; }
  //! Environments with the object turned by `grasp_deg` about the hand's z axis.
  EnvironmentFactory factory(double grasp_deg = 0.0) const;
  //! {"world", "objects", "object_names", "region_deg", and "sim": {...} for the rig}.
  Json describe() const;

 private:
  WorldOptions options_;
  std::vector<std::string> names_;
  ViewRegion region_;
  std::unique_ptr<BoxWorld> box_;
  std::shared_ptr<sim::ObjectSet> set_;
  SimEnvironmentOptions sim_options_;
};

//! Learns every object of the world (learnObjects on its environments, the learned grasp).
ObjectMemory learnWorld(const InHandWorld& world, const LearningOptions& options,
                        const ProgressOptions& progress = {});

//! Learns the objects of the world that `memory` does not hold yet and commits each one to it as
//! soon as it is learned (in world order, one transaction per object, V_est maps on the world's
//! region): an interrupted run leaves whole objects, and a rerun learns only the rest. Objects
//! of the memory that are not in the world are kept. Returns the names learned by this call.
std::vector<std::string> learnWorldInto(const InHandWorld& world, const LearningOptions& options,
                                        MemoryDatabase& memory,
                                        const ProgressOptions& progress = {});

// ---- The experiments of chapter 3 as library functions with typed results --------------------

constexpr const char* kActiveResultFormat = "mop-active-experiment";
constexpr const char* kRotationResultFormat = "mop-rotation-experiment";
constexpr const char* kVtmResultFormat = "mop-vtm-experiment";
constexpr int kExperimentResultVersion = 1;

struct ActiveExperimentOptions {
  int trials_per_object = 10;  //!< per condition (sec. 3.6: 10)
  int iterations = 15;         //!< views after the first (sec. 3.6: 15)
  ParticleFilterOptions filter;
  ActionPlannerOptions planner;
  int knn_k = 3;
  double stop_entropy = 0;
  int boost_views = 0;  //!< TrialOptions::boost_views
  //! Conditions to run (names of dissertationConditions); empty = all eight.
  std::vector<std::string> conditions;
  std::uint64_t seed = 5;
  void validate() const;
};

struct ActiveExperimentResult {
  Json world;  //!< InHandWorld::describe()
  std::vector<std::string> names;
  std::size_t keyframes = 0;
  double likelihood_sigma = 0;    //!< the observation width the filter used
  double tail_dof = 0;            //!< the observation tail ν the filter used (0 = Gaussian)
  double revisit_angle_deg = 0;   //!< ActionPlannerOptions::revisit_angle in use [deg]
  double outside_margin_deg = 0;  //!< ParticleFilterOptions::outside_margin in use [deg]
  int trials_per_object = 0, iterations = 0;
  std::vector<ConditionResult> conditions;
  //! `active.json`: {"format": "mop-active-experiment", "version": 1, ...world, "conditions":
  //! [...]}.
  Json toJson() const;
  //! Reads toJson()'s document back (`mop report`); IoError naming `where` for another format or
  //! version (an older file says which command rewrites it) and for a malformed field.
  static ActiveExperimentResult fromJson(const Json& j, const std::string& where);
  //! `active_accuracy.csv` (entropy false) / `active_entropy.csv`: a row per iteration
  //! ("iteration", then one column per condition).
  std::string curveCsv(bool entropy) const;
  //! The command's summary: {"world": `world_kind`, "objects", "keyframes", "likelihood_sigma",
  //! "tail_dof", "trials_per_object", "iterations", "conditions": {name: {"final_accuracy",
  //! "final_entropy", "final_log_loss", "accuracy", "calibration": {"confident_trials",
  //! "confident_accuracy"}}}}.
  Json summaryJson(const std::string& world_kind) const;
  //! The command's text summary: a line per condition with its final accuracy, entropy, log
  //! loss and calibration.
  std::string summaryText() const;
};

ActiveExperimentResult runActiveExperiment(const InHandWorld& world, const ObjectMemory& memory,
                                           const ActiveExperimentOptions& options,
                                           const ProgressOptions& progress = {});

//! The trials' options from the recogniser's settings (filter, planner, kNN, stopping, boosting).
ActiveExperimentOptions experimentOptions(const RecognizerSettings& settings, int trials_per_object,
                                          int iterations);

struct RotationExperimentOptions {
  ActiveExperimentOptions trials;  //!< conditions default to the four without boosting
  std::vector<double> offsets_deg{-30, -15, 0, 15, 30, 45, 60};  //!< sec. 3.6.1.2, Fig. 45
  void validate() const;
};

struct RotationExperimentResult {
  Json world;
  std::vector<std::string> names;
  std::vector<double> offsets_deg;
  //! condition name → accuracy after the last iteration, one per offset
  std::vector<std::pair<std::string, std::vector<double>>> accuracy;
  //! condition name → calibration per offset
  std::vector<std::pair<std::string, std::vector<Calibration>>> calibration;
  Json toJson() const;
  //! Reads toJson()'s document back; IoError naming `where` (as ActiveExperimentResult::fromJson).
  static RotationExperimentResult fromJson(const Json& j, const std::string& where);
  std::string csv() const;
  //! The command's summary: {"world": `world_kind`, "objects", "offsets_deg", "conditions"}.
  Json summaryJson(const std::string& world_kind) const;
};

RotationExperimentResult runRotationExperiment(const InHandWorld& world, const ObjectMemory& memory,
                                               const RotationExperimentOptions& options,
                                               const ProgressOptions& progress = {});

struct VtmExperimentOptions {
  int trials_per_object = 10;
  std::vector<double> offsets_deg{0, 30};  //!< sec. 3.2.5: the learned grasp and turned +30°
  VtmOptions vtm;
  //! true: vtm.match_threshold and vtm.verify_threshold are scaled to the memory's own keyframe
  //! spread (vtmThresholdsFromMemory); false (default): used as given (set on the box world).
  //! Measured on the rig's boxes24 (docs/active.md): scaled, worse with the learned grasp.
  bool thresholds_from_memory = false;
  std::uint64_t seed = 1;
  void validate() const;
};

struct VtmExperimentResult {
  Json world;
  std::vector<std::string> names;
  struct Offset {
    double offset_deg = 0;
    double accuracy = 0;
    Eigen::MatrixXi confusion;  //!< objects × (objects + 1): last column "no decision"
  };
  std::vector<Offset> offsets;
  double match_threshold = 0, verify_threshold = 0;  //!< the thresholds the trials used
  Json toJson() const;
  //! Reads toJson()'s document back; IoError naming `where` (as ActiveExperimentResult::fromJson).
  static VtmExperimentResult fromJson(const Json& j, const std::string& where);
  //! The command's text summary: "offset D deg: accuracy A" per offset.
  std::string summaryText() const;
};

//! The VTM thresholds carried over to another memory by its own spread: `base` (set on the box
//! world, where the 95 % quantile of the leave-one-out keyframe distances — each keyframe against
//! the nearest other keyframe of its object within 20°, estimateMixtureSpread — is
//! kBoxWorldSpreadQ95) scaled by this memory's 95 % quantile over the box world's. Returns `base`
//! unchanged when the memory has no two keyframes of one object.
constexpr double kBoxWorldSpreadQ95 = 0.115;
VtmOptions vtmThresholdsFromMemory(const VtmOptions& base, const ObjectMemory& memory);

VtmExperimentResult runVtmExperiment(const InHandWorld& world, const ObjectMemory& memory,
                                     const VtmExperimentOptions& options,
                                     const ProgressOptions& progress = {});

}  // namespace mop::active
