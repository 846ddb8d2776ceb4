#pragma once
//! \file graph_cut.hpp
//! Binary labelling of an image grid by a minimum s-t cut (sec. 3.1.2): every pixel is a node,
//! neighbouring pixels are joined by edges (4- or 8-connected), unary costs become terminal
//! capacities. The max-flow is libmaxflow's Boykov–Kolmogorov algorithm [Boykov 04].
//!
//! Energy minimised (x_p = 1 object, 0 background):
//!   E(x) = Σ_p [x_p ? cost_object(p) : cost_background(p)] + Σ_{(p,q)∈N} w_pq [x_p ≠ x_q]
//! with w_pq ≥ 0. For 8-connectivity N holds, for each pixel p = (x, y), the pairs with
//! (x+1, y) "right", (x, y+1) "down", (x+1, y+1) "down-right" and (x-1, y+1) "down-left".

#include <opencv2/core.hpp>

namespace mop::segment {

enum class Connectivity { k4 = 4, k8 = 8 };

//! Pairwise weights w_pq, one CV_32F map per neighbour direction, the same size as the grid.
//! The entry at p holds the weight of the edge from p to its neighbour in that direction
//! (entries whose neighbour falls outside the grid are ignored). down_right / down_left are
//! empty for 4-connectivity.
struct PairwiseWeights {
  cv::Mat right, down, down_right, down_left;
  Connectivity connectivity() const {
    return down_right.empty() ? Connectivity::k4 : Connectivity::k8;
  }
};

//! Contrast-sensitive weights (Boykov–Jolly; the form GrabCut uses):
//!   w_pq = λ / ‖p − q‖ · exp(−β ‖I_p − I_q‖²),  β = 1 / (2 ⟨‖I_p − I_q‖²⟩)
//! where I is `image` (CV_32FC3 or CV_32FC1, e.g. L*a*b*), ⟨·⟩ the mean over all neighbour
//! pairs and ‖p − q‖ = 1 or √2 [px]. A flat image (all differences 0) gives w_pq = λ/‖p − q‖.
//! Throws DataError on wrong image type, InvalidArgument for λ < 0.
PairwiseWeights contrastWeights(const cv::Mat& image, double lambda, Connectivity connectivity);

struct GraphCutResult {
  cv::Mat labels;     //!< CV_8UC1, 1 = object (source side), 0 = background
  double energy = 0;  //!< E(labels), recomputed in double precision
  double flow = 0;    //!< value of the max-flow libmaxflow reports
};

//! Minimises E(x) above exactly (it is submodular since w_pq ≥ 0). cost_object and
//! cost_background are CV_32F maps of the grid size; they may be negative and must be finite.
//! Throws DataError on inconsistent sizes/types, non-finite costs or negative weights.
GraphCutResult graphCut(const cv::Mat& cost_object, const cv::Mat& cost_background,
                        const PairwiseWeights& weights);

//! The same minimisation with some pixels' labels fixed: only pixels where `free` (CV_8UC1) is
//! non-zero get a node; every other pixel keeps its label from `fixed_labels` (CV_8UC1, 1 =
//! object), and its edges to free pixels enter the free pixels' terminal capacities. Exact for
//! the restricted problem; used to refine a coarse cut in a band around its boundary.
GraphCutResult graphCut(const cv::Mat& cost_object, const cv::Mat& cost_background,
                        const PairwiseWeights& weights, const cv::Mat& fixed_labels,
                        const cv::Mat& free);

//! E(labels) of the energy above, for checking a labelling (double precision).
double labelingEnergy(const cv::Mat& labels, const cv::Mat& cost_object,
                      const cv::Mat& cost_background, const PairwiseWeights& weights);

}  // namespace mop::segment
