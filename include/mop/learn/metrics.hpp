#pragma once
//! \file metrics.hpp
//! Evaluation measures of sec. 2.6: confusion matrices, accuracy normalised by class size (the
//! mean of per-class recalls, Table 3), per-class accuracy (Table 4), ROC curves and the
//! equal-error rate (Fig. 16).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mop/core/json.hpp"

namespace mop::learn {

class ConfusionMatrix {
 public:
  explicit ConfusionMatrix(int classes = 0);
  //! Counts one sample of true class `truth` predicted as `predicted`.
  void add(int truth, int predicted, double weight = 1.0);
  void merge(const ConfusionMatrix& other);
  int classes() const { return static_cast<int>(counts_.rows()); }
  double count(int truth, int predicted) const { return counts_(truth, predicted); }
  double support(int truth) const;  //!< samples of a true class
  double total() const;
  //! Recall of each class (row-normalised diagonal); NaN for classes without samples.
  std::vector<double> perClassAccuracy() const;
  //! Mean recall over classes that have samples ("accuracy normalised by class size").
  double normalizedAccuracy() const;
  //! Fraction of all samples on the diagonal.
  double overallAccuracy() const;
  //! Rows divided by their sums (zero rows stay zero).
  Eigen::MatrixXd rowNormalized() const;
  const Eigen::MatrixXd& counts() const { return counts_; }
  //! {"classes", "counts" (rows: true class), "per_class_accuracy", "normalized_accuracy" (null
  //! for NaN)}.
  Json toJson(const std::vector<std::string>& class_names) const;
  //! Reads toJson()'s document back: a matrix over `class_names` (its "classes" must be them) of
  //! non-negative counts; the accuracies are derived from the counts and must agree with them.
  //! IoError naming `where` and the field otherwise.
  static ConfusionMatrix fromJson(const Json& j, const std::vector<std::string>& class_names,
                                  const std::string& where);
  //! CSV with a header row of predicted names and one row per true class (counts).
  std::string toCsv(const std::vector<std::string>& class_names) const;

 private:
  Eigen::MatrixXd counts_;
};

//! One point of a ROC curve: accept when score ≥ threshold.
struct RocPoint {
  double threshold = 0;
  double fpr = 0;  //!< false positives / negatives
  double tpr = 0;  //!< true positives / positives
};

struct RocCurve {
  std::vector<RocPoint> points;  //!< from (0,0) (threshold +inf) to (1,1), one per distinct score
  double auc = 0;                //!< trapezoidal area
  double eer = 0;                //!< equal-error rate (FPR = 1 − TPR), linearly interpolated
  //! {"fpr", "tpr", "auc", "eer" (null for NaN)}; the thresholds are only in toCsv().
  Json toJson() const;
  //! Reads toJson()'s document back, the thresholds NaN (not in it). IoError naming `where` for
  //! fpr and tpr of different or zero length, a point outside [0, 1] or a missing field.
  static RocCurve fromJson(const Json& j, const std::string& where);
  std::string toCsv() const;
};

//! ROC of scores with binary ground truth. Throws DataError without both positives and
//! negatives, or on non-finite scores.
RocCurve rocCurve(const std::vector<double>& scores, const std::vector<bool>& positive);

//! Pooled one-vs-rest ROC of a multi-class scorer: every (sample, class) pair is one score,
//! positive when the sample belongs to the class (how Fig. 16 summarises all classes).
//! `scores` is samples × classes; `labels` the true class per sample.
RocCurve pooledOneVsRestRoc(const Eigen::MatrixXd& scores, const std::vector<int>& labels);

//! Equal-error rate of a ROC curve (see RocCurve::eer).
double equalErrorRate(const std::vector<RocPoint>& points);

//! Mean and (sample) standard deviation; std = 0 for fewer than two values.
struct MeanStd {
  double mean = 0, std = 0;
  int n = 0;
};
MeanStd meanStd(const std::vector<double>& values);

//! Distance between two samples' distributions that needs no labels: the squared maximum mean
//! discrepancy (Gretton et al. 2012), unbiased estimate, Gaussian kernel exp(−|x−y|² / (2σ²))
//! with σ the median pairwise distance of the pooled rows (median heuristic). 0 in expectation
//! when both come from one distribution; grows as they part. At most `max_rows` rows of each
//! (evenly spaced) are used. InvalidArgument for fewer than 2 rows or mismatched columns.
struct Mmd {
  double mmd2 = 0;   //!< unbiased MMD²
  double sigma = 0;  //!< kernel width used
  int rows_a = 0, rows_b = 0;
};
Mmd maximumMeanDiscrepancy(const Eigen::MatrixXf& a, const Eigen::MatrixXf& b, int max_rows = 400);

}  // namespace mop::learn
