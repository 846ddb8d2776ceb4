#pragma once
//! \file viz.hpp
//! Figures and JSON of single recognition trials: Fig. 41 of the dissertation shows, per
//! iteration, the eye's view, a heat map of the planner's expected utility over the reachable
//! view sphere, and the object probabilities.

#include <map>
#include <string>
#include <vector>

#include "mop/active/recognition_trial.hpp"
#include "mop/core/json.hpp"

namespace mop::active {

constexpr const char* kTrialFormat = "mop-active-trial";
constexpr int kTrialVersion = 1;

//! One trial as `trial.json` records it: objects by name, viewpoints in degrees.
struct TrialRecord {
  std::string object, decision;  //!< the held object; the decision after the last view
  bool correct = false;
  std::string recognizer;  //!< "pf" or "knn"
  bool planned = false, boosting = false;
  int views = 0;
  struct Step {
    double theta_deg = 0, phi_deg = 0;
    std::string decision;
    double entropy = 0;                           //!< [nats]
    std::map<std::string, double> probabilities;  //!< object name → p
  };
  std::vector<Step> steps;
  //! {"format": "mop-active-trial", "version": 1, "object", "decision", "correct", "recognizer",
  //! "planned", "boosting", "views", "steps": [
  //! {"theta_deg", "phi_deg", "decision", "entropy", "probabilities": {name: p}}]}.
  Json toJson() const;
  //! Reads toJson()'s document back; IoError naming `where` for another format or version (an
  //! older file says which command rewrites it) and for a malformed field, among them steps
  //! without a probability for the held object.
  static TrialRecord fromJson(const Json& j, const std::string& where);
  //! `mop active recognize`'s text: a line per view (viewpoint, decision, entropy), then the
  //! decision and whether it is right.
  std::string summaryText() const;
};

TrialRecord trialRecord(const TrialResult& r, const std::vector<std::string>& names,
                        const std::string& recognizer, bool planned, bool boosting);
//! trialRecord(...).toJson().
Json trialJson(const TrialResult& r, const std::vector<std::string>& names,
               const std::string& recognizer, bool planned, bool boosting);

//! The utility of rated candidates rasterised over `region` (θ down the rows, φ across the
//! columns, one pixel per `step`), each pixel taking its nearest candidate; NaN where there is
//! none within 3 steps.
cv::Mat utilityRaster(const std::vector<std::pair<Viewpoint, double>>& candidates,
                      const ViewRegion& region, double step = deg2rad(1.0));

//! Writes `view_NN.png` per step into `dir` (created): eye view (when recorded), utility heat
//! map with the current viewpoint (white) and the chosen target (black), and bars of the object
//! probabilities. Files are written atomically.
void writeTrialFigures(const std::string& dir, const TrialResult& r,
                       const std::vector<std::string>& names, const ViewRegion& region);

}  // namespace mop::active
