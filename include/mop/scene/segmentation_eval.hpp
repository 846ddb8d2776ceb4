#pragma once
//! \file segmentation_eval.hpp
//! Scoring object candidates against per-point ground truth, as on the modified Object
//! Segmentation Database (mOSD): labels 0 invalid, 1-9 table, >= 20 object parts, object id =
//! label / 10 (parts of one object merged, see ../shared/data/mosd/README.md).
//!
//! Definitions (per cloud; IoU over points, a candidate C and a ground-truth object G:
//! |C ∩ G| / |C ∪ G|):
//!  - found: objects whose best-overlap candidate has IoU >= iou_threshold; recall = found/objects
//!  - precision: candidates whose best-overlap object has IoU >= iou_threshold, over candidates
//!  - over-segmented: objects with >= 2 candidates that each lie mostly (> 50 % of their points)
//!    inside the object and each cover >= 10 % of it
//!  - under-segmented: candidates holding >= 50 % of each of >= 2 objects
//!  - mean IoU: mean over objects of the best candidate IoU (0 when nothing overlaps)

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "mop/core/json.hpp"

namespace mop::scene {

//! Ground-truth object id per point from mOSD labels: -1 invalid (label 0), 0 table or
//! background (1-19), label / 10 for labels >= 20.
std::vector<int> mosdObjectIds(const std::vector<std::uint32_t>& labels);

//! The mOSD learn-set subset of a file name "learnN.pcd": boxes (0-16), stacked (17-24),
//! occluded (25-32), cylindrical (33-44); "other" for anything else.
std::string mosdSubset(const std::string& filename);
//! The subsets in report order.
const std::vector<std::string>& mosdSubsets();

struct SegmentationScore {
  int objects = 0;             //!< ground-truth objects
  int found = 0;               //!< objects matched with IoU >= threshold
  int candidates = 0;          //!< candidates produced
  int correct_candidates = 0;  //!< candidates matched with IoU >= threshold
  int over_segmented = 0;      //!< objects split into >= 2 candidates
  int under_segmented = 0;     //!< candidates merging >= 2 objects
  double sum_iou = 0.0;        //!< sum over objects of the best IoU
  double ms = 0.0;             //!< segmentation time [ms] (summed when accumulated)
  int clouds = 0;              //!< clouds accumulated

  double precision() const { return candidates ? double(correct_candidates) / candidates : 0.0; }
  double recall() const { return objects ? double(found) / objects : 1.0; }
  double meanIou() const { return objects ? sum_iou / objects : 0.0; }
  double msPerCloud() const { return clouds ? ms / clouds : 0.0; }
  //! Sums counts and times (for per-subset summaries).
  SegmentationScore& operator+=(const SegmentationScore& o);
};

//! Scores `candidates` (lists of point indices) against `object_ids` (from mosdObjectIds or
//! any labelling: < 1 = not an object). Throws InvalidArgument for an index out of range.
//! The result has clouds = 1 and ms = 0 (the caller times the segmentation).
SegmentationScore scoreSegmentation(const std::vector<int>& object_ids,
                                    const std::vector<std::vector<int>>& candidates,
                                    double iou_threshold = 0.5);

//! Per ground-truth object: how the candidates cover it (for failure analysis).
struct ObjectMatch {
  int id = 0;               //!< object id (label / 10 for mOSD)
  std::size_t points = 0;   //!< ground-truth points
  double best_iou = 0.0;    //!< IoU of the best-overlap candidate
  int best_candidate = -1;  //!< its index (-1 when no candidate overlaps)
  double covered = 0.0;     //!< share of the object's points inside any candidate
  int pieces = 0;           //!< candidates holding >= 10 % of the object
  std::vector<int>
      merged_with;  //!< other objects with >= 50 % of their points in the best candidate
  //! "found", "over" (split into >= 2 pieces), "under" (merged with other objects), "partial"
  //! (one piece, too small or with extra points), "missed" (< 10 % covered).
  std::string verdict;
};
std::vector<ObjectMatch> matchObjects(const std::vector<int>& object_ids,
                                      const std::vector<std::vector<int>>& candidates,
                                      double iou_threshold = 0.5);
Json toJson(const ObjectMatch& m);
//! The inverse of toJson(ObjectMatch); IoError naming `where` and the field.
ObjectMatch objectMatchFromJson(const Json& j, const std::string& where);

//! {"objects", "found", "candidates", "correct_candidates", "precision", "recall",
//!  "over_segmented", "under_segmented", "sum_iou", "mean_iou", "ms"} (+ "clouds" when
//!  `with_clouds`). ms is per cloud; precision, recall and mean_iou are derived from the counts
//!  and sum_iou.
Json toJson(const SegmentationScore& s, bool with_clouds = false);
//! The inverse of toJson(SegmentationScore): the counts and sum_iou as written, clouds = 1 when
//! the field is absent (one cloud's score), ms = the per-cloud time × clouds. The derived
//! ratios must agree with the counts (requireDerivedNumber); IoError naming `where` otherwise.
SegmentationScore segmentationScoreFromJson(const Json& j, const std::string& where);

}  // namespace mop::scene
