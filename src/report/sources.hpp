#pragma once
// Internal to mop::report: the readers of the experiment outputs (one per experiment) and the
// helpers that turn data into figure specifications (the panel format of plot.py).

#include <Eigen/Core>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "mop/report/report.hpp"

namespace mop::report::detail {

//! One folder being examined.
struct Folder {
  std::string abs;              //!< absolute path
  std::string rel;              //!< relative to the report's input DIR ("." = DIR)
  std::set<std::string> files;  //!< names of the regular files in it
  std::set<std::string> used;   //!< names a reader consumed (or accounted for)
  bool has(const std::string& name) const { return files.count(name) > 0; }
  std::string path(const std::string& name) const { return abs + "/" + name; }
  std::string relPath(const std::string& name) const {
    return rel == "." ? name : rel + "/" + name;
  }
  //! The folder's name for titles and messages (DIR's own name for ".").
  std::string display() const;
  //! Reads a JSON file of this folder (IoError names it) and marks it used.
  Json json(const std::string& name);
};

// Readers: each returns a section when its output is present in the folder and throws IoError
// naming the file when it is malformed.
std::optional<Section> readCategorization(Folder& f);
std::optional<Section> readActive(Folder& f);
std::optional<Section> readRotation(Folder& f);
std::optional<Section> readVtm(Folder& f);
std::optional<Section> readSegmentation(Folder& f);
std::optional<Section> readScenes(Folder& f, int max_images);
//! `mop active recognize --viz DIR`: trial.json + view_NN.png (sources_trial.cpp).
std::optional<Section> readTrial(Folder& f, int max_images);
//! `doc` is a parsed JSON file of the folder; a section when it is a `mop eval-seg --json` output
//! (read by scene::SegmentationEvaluation::fromJson).
std::optional<Section> readEvalSeg(Folder& f, const std::string& name, const Json& doc);

// ---- image figures ----
//! A PNG an experiment wrote, as CV_8UC3 (IoError naming the file when it does not decode).
cv::Mat readImage(const std::string& path);
//! `image` resized to `width` (aspect kept; unchanged for width <= 0) on a white band of `band`
//! pixels with `caption` in it.
cv::Mat captioned(const cv::Mat& image, const std::string& caption, int width, int band = 22);
//! An image figure (no plotting data).
Figure imageFigure(std::string id, std::string title, std::string thesis, std::string caption,
                   std::vector<std::string> sources, std::string command, cv::Mat image);

// ---- formatting ----
std::string fixed(double v, int digits);               //!< "–" for NaN
std::string percent(double fraction, int digits = 1);  //!< 0.521 → "52.1"; "–" for NaN
std::string percentPm(double mean, double sd);         //!< "52.1 ± 10.7"
std::string jsonScalar(const Json& j);                 //!< short text of a recorded option

// ---- figure specifications (plot.py panels) ----
struct Series {
  std::string label;
  std::vector<double> x, y;
  std::vector<double> band;  //!< ± band around y (optional)
  std::string color, marker, linestyle;
};
Json linesPanel(const std::string& title, const std::string& xlabel, const std::string& ylabel,
                const std::vector<Series>& series,
                std::optional<std::pair<double, double>> ylim = {},
                const std::string& legend = "best");
//! Row-normalised confusion matrix panel from counts (rows: true class); cells show the
//! row percentage when `annotate`.
Json confusionPanel(const std::string& title, const std::vector<std::vector<double>>& counts,
                    const std::vector<std::string>& row_labels,
                    const std::vector<std::string>& col_labels, bool annotate, bool colorbar);
Json barsPanel(const std::string& title, const std::string& ylabel,
               const std::vector<std::string>& categories,
               const std::vector<std::pair<std::string, std::vector<double>>>& groups,
               const std::vector<std::vector<double>>& errors = {},
               std::optional<std::pair<double, double>> ylim = {});
Json figureSpec(const std::vector<Json>& panels, int rows, int cols, double width_in,
                double height_in, const std::string& title = "");
//! The rows of a count matrix, as the panels and the recall helpers take them.
std::vector<std::vector<double>> countRows(const Eigen::MatrixXd& counts);
//! Recall of each row of a count matrix (diagonal / row sum); NaN for rows without samples.
std::vector<double> perClassRecall(const std::vector<std::vector<double>>& counts);
//! Normalised accuracy (mean recall over classes that have samples) of a count matrix.
double normalisedAccuracy(const std::vector<std::vector<double>>& counts);

//! Colour / marker / line style of an active-recognition condition name (pf|knn + planned|random
//! [+boost]); the dissertation marks boosting with squares (Fig. 43).
Series conditionStyle(const std::string& name);

}  // namespace mop::report::detail
