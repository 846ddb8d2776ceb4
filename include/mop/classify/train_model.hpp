#pragma once
//! \file train_model.hpp
//! The composite classifier of sec. 2.5 trained on every view of a feature table, as a model
//! file's content (what `mop train` writes; the Python module's mop.classify.train).

#include <cstdint>

#include "mop/classify/composite.hpp"
#include "mop/classify/feature_table.hpp"
#include "mop/classify/model_file.hpp"
#include "mop/core/options.hpp"
#include "mop/core/progress.hpp"

namespace mop::classify {

struct TrainModelOptions {
  int words = 50;  //!< bag-of-words vocabulary size (sec. 2.4)
  //! Coarse C/γ grid (step 2^4), 3 grid folds, 5 out-of-fold folds: minutes instead of hours.
  bool quick = false;
  //! Leave out perforators and phones, merge forks, knives and spoons (sec. 2.6.1).
  bool thesis_classes = false;
  int mlp_bags = FusionOptions{}.bags;
  double mlp_bag_fraction = FusionOptions{}.bag_fraction;
  std::uint64_t seed = 1;  //!< folds and vocabularies
  void validate() const;

  //! The flags of `mop train` (and of `mop experiment categorization`, which has its own --quick).
  template <class Self, class V>
  static void describeFields(Self& o, V& v) {
    using options::field;
    v(o.words, field("--words", "bag-of-words vocabulary size (sec. 2.4)").range(2, 100000));
    v(o.mlp_bags, field("--mlp-bags",
                        "MLPs averaged per class in layer 2, each on a random "
                        "subset of the training objects (1 = the dissertation's "
                        "single MLP per class)")
                      .range(1, 1000));
    v(o.mlp_bag_fraction,
      field("--mlp-bag-fraction", "probability that a training object is in one MLP's subset")
          .range(0.01, 1.0));
    v(o.quick, field("--quick",
                     "coarse C/gamma grid (step 2^4), 3 grid folds: minutes instead "
                     "of hours"));
    v(o.thesis_classes, field("--thesis-classes",
                              "exclude perforators/phones, merge forks/knives/spoons into "
                              "silverware (sec. 2.6.1)"));
    v(o.seed, field("--seed", "seed of folds and vocabularies (and of an experiment's splits)"));
  }
};

//! Trains on every view of `table` (classes = its categories after the mapping; groups = its
//! objects). DataError when fewer than 2 classes remain. `progress` advances once per SVM.
ModelFile trainModel(const FeatureTable& table, const TrainModelOptions& options,
                     const ProgressOptions& progress = {});

}  // namespace mop::classify
