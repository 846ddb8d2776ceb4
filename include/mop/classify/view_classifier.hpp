#pragma once
//! \file view_classifier.hpp
//! A model file (mop train) applied to object views: the model's descriptors of the chosen mode
//! are computed on the view with the options recorded in the model, bag-of-words descriptors are
//! quantised with the model's vocabularies, and the composite classifier gives label, scores and
//! calibrated probabilities. What `mop scene --model`, `mop bench scene --model`, the ROS node
//! and the Python module use to label table-top candidates (Fig. 23); the same code labels real
//! mOSD segments and rendered views.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "mop/classify/model_file.hpp"
#include "mop/features/descriptor.hpp"
#include "mop/features/extraction.hpp"
#include "mop/features/registry.hpp"
#include "mop/scene/candidate_view.hpp"

namespace mop::classify {

//! A table-top candidate (scene::makeCandidateView) as the object view the descriptors see: its
//! colour crop, mask, organized points and camera; `seed` seeds the descriptors that sample (D2).
features::ObjectView toObjectView(const scene::CandidateView& v, std::uint64_t seed);

class ViewClassifier {
 public:
  //! Loads the model (IoError / DataError name the file). `mode` empty = the model's default;
  //! a mode the model lacks is an InvalidArgument naming the mode and the file.
  ViewClassifier(const std::string& model_path, const std::string& mode = "");
  //! An already loaded model.
  ViewClassifier(ModelFile model, const std::string& mode);

  //! Where one classify() call spent its time [ms, wall].
  struct Timing {
    double descriptors_ms = 0;                    //!< the mode's descriptors on the view
    double classify_ms = 0;                       //!< bag-of-words histograms, SVM bank and fusion
    std::map<std::string, double> descriptor_ms;  //!< each descriptor of the mode [ms]
  };
  Prediction classify(const features::ObjectView& view, Timing* timing = nullptr) const;
  //! A table-top candidate: classify(toObjectView(view, seed)).
  Prediction classify(const scene::CandidateView& view, std::uint64_t seed,
                      Timing* timing = nullptr) const;
  const std::string& className(int label) const;
  const std::vector<std::string>& classNames() const;
  const std::string& mode() const { return mode_; }
  const ModelFile& model() const { return model_; }

 private:
  void init(const std::string& where);
  ModelFile model_;
  std::string mode_;
  std::vector<int> used_;                                  // model columns the mode reads
  std::vector<features::DescriptorInstance> descriptors_;  // one per used column
};

}  // namespace mop::classify
