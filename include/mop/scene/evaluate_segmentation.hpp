#pragma once
//! \file evaluate_segmentation.hpp
//! The evaluation protocol of `mop eval-seg`: the table-top segmentation (and, optionally, the
//! two PCL peers of peers.hpp) run on labelled clouds (mOSD layout: x y z rgb label, read with
//! mop's validated PCD reader) and scored per cloud and per subset with scoreSegmentation
//! (segmentation_eval.hpp). The subset of a cloud comes from its file name (sceneSubset).

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mop/core/json.hpp"
#include "mop/core/progress.hpp"
#include "mop/scene/peers.hpp"
#include "mop/scene/segmentation_eval.hpp"
#include "mop/scene/table_top.hpp"

namespace mop::scene {

struct EvaluateSegmentationOptions {
  TableTopOptions segmentation;  //!< our pipeline's options
  bool peers = true;             //!< also run pcl_euclidean and pcl_lccp on every cloud
  bool details = false;          //!< keep the per-object verdicts (matchObjects) of every cloud
  EuclideanPeerOptions euclidean;
  LccpPeerOptions lccp;
  //! Throws InvalidArgument naming the field and value.
  void validate() const;
};

//! One method on one cloud.
struct CloudEvaluation {
  std::string file;                                 //!< file name (no directory)
  std::string subset;                               //!< sceneSubset(file)
  SegmentationScore score;                          //!< score.ms = segmentation wall time [ms]
  std::optional<std::vector<ObjectMatch>> details;  //!< when EvaluateSegmentationOptions::details
};

//! One method on all clouds: per cloud, and pooled per subset and over "all".
struct MethodEvaluation {
  std::vector<CloudEvaluation> clouds;
  std::map<std::string, SegmentationScore> summary;  //!< subset (and "all") → pooled score
  void add(CloudEvaluation c);
  //! {"clouds": [...], "summary": {...}}
  Json toJson() const;
  //! The inverse of toJson. The summary is read as written (it is not recomputed from the
  //! clouds); IoError naming `where` and the field path.
  static MethodEvaluation fromJson(const Json& j, const std::string& where);
};

//! The format of the `mop eval-seg --json` document (version kSegmentationEvaluationVersion).
inline constexpr const char* kSegmentationEvaluationFormat = "mop-segmentation-evaluation";
inline constexpr int kSegmentationEvaluationVersion = 1;

struct SegmentationEvaluation {
  MethodEvaluation ours;
  std::map<std::string, MethodEvaluation> peers;  //!< "pcl_euclidean", "pcl_lccp" (when run)
  TableTopOptions options;
  //! The `mop eval-seg --json` document: {"format": kSegmentationEvaluationFormat, "version",
  //! "clouds", "summary", "peers", "options"}.
  Json toJson() const;
  //! The inverse of toJson, for the document of `file` (named in every error): format and
  //! version through core's requireResultFormat (a file without them, written before version 1,
  //! is an IoError saying so), then every method, cloud and summary entry.
  static SegmentationEvaluation fromJson(const Json& j, const std::string& file);
  //! `mop eval-seg`'s table: a row per subset (sceneSubsets(), then "all") and method (ours,
  //! then the peers) with objects, found, recall, precision, over, under, mean IoU and ms.
  std::string summaryText() const;
};

//! The labelled clouds to evaluate: `path` itself when it is a file, else the .pcd files of
//! the directory in numeric order of the number in their names (learn2 before learn10).
//! IoError naming the path when it does not exist or holds no .pcd file.
std::vector<std::string> listSceneClouds(const std::string& path);

//! The subset of a cloud by file name: the mOSD learn subsets for "learnN.pcd" (mosdSubset),
//! the synthetic scene kind for "<kind>N.pcd" (syntheticSceneKinds), else "other".
std::string sceneSubset(const std::string& filename);
//! The kinds of `mop synth tabletop`, in report order: boxes, stacked, occluded, cylinders,
//! mixed, complex.
const std::vector<std::string>& syntheticSceneKinds();
//! Every subset name sceneSubset can return, in report order ("other" last).
std::vector<std::string> sceneSubsets();

//! Runs the protocol on `files`. Every file's header is validated first (io::readPcdHeader;
//! a `label` field is required), so a bad or unlabelled file is an IoError naming it before
//! any cloud is segmented. Throws InvalidArgument for bad options.
SegmentationEvaluation evaluateSegmentation(const std::vector<std::string>& files,
                                            const EvaluateSegmentationOptions& options = {},
                                            const ProgressOptions& progress = {true});

}  // namespace mop::scene
