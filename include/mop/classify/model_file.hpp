#pragma once
//! \file model_file.hpp
//! The model file of `mop train` (docs/formats.md, "mop model"): a checked binary archive
//! (magic "mop-model", format version kModelFormatVersion) holding a JSON header — the
//! descriptors with their options and modalities, the bag-of-words vocabularies, the training
//! summary, the mop version — followed by the composite classifier. Written atomically; a
//! model from another format version or a file of another kind is rejected with an IoError
//! naming the file.

#include <string>
#include <vector>

#include "mop/classify/composite.hpp"
#include "mop/classify/feature_table.hpp"
#include "mop/features/bag_of_words.hpp"

namespace mop::classify {

inline constexpr std::uint32_t kModelFormatVersion =
    4;  // 2: SVM committees; 3: MLP bags; 4: calibration
inline constexpr const char* kModelMagic = "mop-model";

struct ModelFile {
  std::vector<DescriptorColumn> columns;           //!< bank order
  std::vector<features::Vocabulary> vocabularies;  //!< per column; empty for global columns
  CompositeClassifier classifier;
  Json training = Json::object();  //!< free-form: source, views, objects, options
  std::string mop_version;
};

void saveModel(const std::string& path, const ModelFile& model);
ModelFile loadModel(const std::string& path);
//! True when `path` starts with the model magic (for `mop info`).
bool looksLikeModel(const std::string& path);
//! `mop info MODEL --json` content: kind, version, classes, descriptors, modes, training.
Json modelInfo(const ModelFile& model);

//! Checks that a view's descriptor columns match the model's (names, dims, options): the
//! feature file must come from the same descriptor configuration. DataError naming the
//! column and the difference.
void requireCompatibleColumns(const std::vector<DescriptorColumn>& model,
                              const std::vector<DescriptorColumn>& features,
                              const std::string& where);

//! Classifies every view of a feature table (`mop classify`): each view's descriptor columns are
//! matched to the model's by name (bag-of-words columns through the model's vocabulary) and
//! fused in `mode`. One prediction per view of `table`, in its order. Throws what
//! requireCompatibleColumns throws (naming `where`) and InvalidArgument for an unknown mode.
std::vector<Prediction> classifyTable(const ModelFile& model, const FeatureTable& table,
                                      const std::string& mode, const std::string& where);

//! `mop classify MODEL FILES…`: every view of each feature file classified in `mode` ("" = the
//! model's largest): {"mode", "views": [{"view": "category/instance/index", "label",
//! "confidence", "scores": {class: score}}]}. InvalidArgument naming a mode not in the model;
//! what loadFeatureTable and classifyTable throw (naming the file).
Json classifyFeatureFiles(const ModelFile& model, const std::vector<std::string>& files,
                          const std::string& mode = "");

}  // namespace mop::classify
