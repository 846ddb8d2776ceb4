#pragma once
//! \file inhand_experiment.hpp
//! The in-hand figure/ground evaluation (sec. 3.1.2, Fig. 26) as a library function: views
//! from a sample source (procedural scenes here; the rendered rig is
//! mop::active::RigInHandSource), each segmented by InHandSegmenter and scored against its
//! ground-truth mask (IoU, time per image), summarised per group and overall, with Fig. 26-style
//! example tiles and diagnostic tiles of the worst views. `mop experiment segmentation` runs it
//! and writes toJson() as segmentation_inhand.json.

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mop/core/camera.hpp"
#include "mop/core/json.hpp"
#include "mop/core/progress.hpp"
#include "mop/segment/inhand_segmenter.hpp"
#include "mop/segment/synthetic_scene.hpp"

namespace mop::segment {

constexpr const char* kInHandExperimentFormat = "mop-segmentation-experiment";
constexpr int kInHandExperimentVersion = 1;

//! One view of the experiment: the eye images, the expected-object box and the truth.
struct InHandSample {
  std::string group;
  cv::Mat left, right, truth;  //!< BGR eye images (right empty without stereo), truth mask
  PinholeCamera camera;
  double baseline = 0;  //!< stereo baseline [m]
  ObjectBox box;
  std::string object;                 //!< the held object's name (rendered sources)
  cv::Mat self_mask;                  //!< predicted robot body, or empty
  cv::Mat robot_truth;                //!< true robot pixels, or empty
  std::array<double, 2> viewpoint{};  //!< true (θ, φ) [deg] (rendered sources)
};

//! What a rendered source records about itself in the result (absent for procedural scenes).
struct RenderedSourceInfo {
  double encoder_noise_deg = 0;  //!< noise of the joints the box is computed from [deg]
  bool self_model = false;       //!< the samples carry a predicted self mask
  int views_replaced = 0;        //!< views re-drawn because the object was hidden
  std::array<int, 2> theta_band_deg{0, 90}, phi_band_deg{160, 270};  //!< the band drawn from [deg]
};

//! Where the views come from: groups of views, each begun before its views are drawn.
class InHandSampleSource {
 public:
  virtual ~InHandSampleSource() = default;
  virtual std::string name() const = 0;  //!< "synthetic", "sim"
  virtual std::vector<std::string> groups() const = 0;
  //! Starts group `group` (index into groups()) of `views` views; `seed` is the experiment's.
  virtual void beginGroup(std::size_t group, std::uint64_t seed, int views) = 0;
  //! View `v` (0 ≤ v < views) of the current group.
  virtual InHandSample sample(int v) = 0;
  //! One line on what the views are, recorded as the result's note.
  virtual std::string note() const = 0;
  virtual std::optional<RenderedSourceInfo> rendered() const { return std::nullopt; }
};

//! Procedural scenes (makeSyntheticInHandScene) in three groups: "synthetic-hand" (grey hand
//! below the object, 1 cm forward-kinematics error), "synthetic-nohand", and
//! "synthetic-fk-error-2.5cm"; view v of group g has seed deriveSeed(seed, g·100000 + v).
class SyntheticInHandSource : public InHandSampleSource {
 public:
  //! `box_size_m`: edge of the expected-object box; 0 = 0.19 m.
  explicit SyntheticInHandSource(double box_size_m = 0);
  std::string name() const override { return "synthetic"; }
  std::vector<std::string> groups() const override;
  void beginGroup(std::size_t group, std::uint64_t seed, int views) override;
  InHandSample sample(int v) override;
  std::string note() const override;

 private:
  std::vector<std::pair<std::string, SyntheticInHandOptions>> groups_;
  double box_size_m_;
  std::size_t group_ = 0;
  std::uint64_t seed_ = 0;
};

//! Scores of a set of views.
struct InHandScores {
  std::vector<double> iou, ms;
  std::vector<double> iou_no_robot;  //!< IoU with the robot's own pixels left out of both masks
  int failed = 0;                    //!< views whose segmentation was not ok
};

//! The summary of InHandScores (means over the views; all 0 for no views).
struct InHandSummary {
  std::size_t views = 0;
  int failed = 0;
  double mean_iou = 0, median_iou = 0, min_iou = 0;
  double fraction_iou_ge_0_9 = 0;
  double mean_ms = 0;
  std::optional<double> mean_iou_ignoring_robot;  //!< when the views had robot truth
  //! {"views", "failed", and with views: "mean_iou", "median_iou" (the upper median),
  //! "min_iou", "fraction_iou_ge_0_9", "mean_ms", "mean_iou_ignoring_robot"}.
  Json toJson() const;
  static InHandSummary fromJson(const Json& j, const std::string& where);
};

InHandSummary summarize(const InHandScores& scores);

//! One view's score.
struct InHandViewScore {
  std::string group, object;
  std::array<double, 2> viewpoint_deg{};  //!< (θ, φ)
  double iou = 0;
  bool ok = false;
  std::string message;
  int truth_pixels = 0;
  double ms = 0;
};

struct InHandExperimentOptions {
  int views = 60;  //!< per group
  std::uint64_t seed = 1;
  //! The segmenter (its keep_maps is set when worst > 0); use_disparity means stereo views.
  InHandSegmenterOptions segmenter;
  bool extended = false;  //!< recorded only: segmenter started from extendedOptions()
  int examples = 6;       //!< example tiles (Fig. 26) at most
  int worst = 0;          //!< diagnostic tiles of the views with the lowest IoU, 0..100
  void validate() const;

  //! The flags of `mop experiment segmentation` (the segmenter's are its own).
  template <class Self, class V>
  static void describeFields(Self& o, V& v) {
    using options::field;
    v(o.views, field("--views", "views per group").atLeast(1));
    v(o.seed, field("--seed", "seed of scenes and segmenter"));
    v(o.worst, field("--worst",
                     "draw the N views with the lowest IoU (image, boxes, truth and mask outlines, "
                     "cut-out, likelihood ratio, disparity, self mask) to "
                     "segmentation_inhand_worst_NN.png (5 per page)")
                   .range(0, 100));
  }
};

struct InHandExperimentResult {
  std::string source, note;
  std::uint64_t seed = 0;
  bool extended = false;
  InHandSegmenterOptions segmenter;
  InHandSummary all;
  std::map<std::string, InHandSummary> groups;
  std::map<std::string, double> box_size_m;  //!< per group
  std::vector<InHandViewScore> views;        //!< in the order run
  std::optional<RenderedSourceInfo> rendered;
  //! Example tiles one under the other (image with outer/inner boxes and truth/mask outlines,
  //! cut-out); empty when examples = 0.
  cv::Mat examples;
  //! Diagnostic tiles of the worst views, lowest IoU first, 5 per page (example tile,
  //! log-likelihood ratio, disparity, self mask and robot truth).
  std::vector<cv::Mat> worst_pages;
  //! segmentation_inhand.json: {"format": "mop-segmentation-experiment", "version": 1,
  //! "experiment": "segmentation", "inhand": {summary of all views, "source", "stereo",
  //! "box_size_m", "seed", "image_size", "segmenter", "note", "groups": {name: summary}, and for
  //! rendered sources "encoder_noise_deg", "self_model", "views_replaced_object_hidden",
  //! "viewpoint_band_deg", "views_detail"}}.
  Json toJson() const;
  //! Reads toJson()'s document back (`mop report`): the recorded segmenter options over the
  //! defaults, no images. IoError naming `where` for another format or version (an older file
  //! says which command rewrites it) and for a malformed field.
  static InHandExperimentResult fromJson(const Json& j, const std::string& where);
};

//! Runs `options.views` views of every group of `source` through one InHandSegmenter.
InHandExperimentResult runInHandExperiment(const InHandExperimentOptions& options,
                                           InHandSampleSource& source,
                                           const ProgressOptions& progress = {});

}  // namespace mop::segment
