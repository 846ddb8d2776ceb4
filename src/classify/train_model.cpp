#include "mop/classify/train_model.hpp"

#include <map>

#include "mop/classify/protocol.hpp"
#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/core/version.hpp"

namespace mop::classify {

void TrainModelOptions::validate() const {
  if (words < 2) throw InvalidArgument("words: must be >= 2, got " + std::to_string(words));
  if (mlp_bags < 1)
    throw InvalidArgument("mlp_bags: must be >= 1, got " + std::to_string(mlp_bags));
  if (!(mlp_bag_fraction > 0 && mlp_bag_fraction <= 1))
    throw InvalidArgument("mlp_bag_fraction: must be in (0, 1], got " +
                          std::to_string(mlp_bag_fraction));
}

ModelFile trainModel(const FeatureTable& table, const TrainModelOptions& o,
                     const ProgressOptions& progress_options) {
  o.validate();
  table.validate();
  const ClassMapping mapping = o.thesis_classes ? ClassMapping::thesisMpiIpa() : ClassMapping{};
  std::vector<int> views;
  std::vector<std::string> names;
  std::map<std::string, int> label_of;
  for (std::size_t i = 0; i < table.views.size(); ++i) {
    const std::string c = mapping.apply(table.views[i].category);
    if (c.empty()) continue;
    label_of.emplace(c, 0);
    views.push_back(static_cast<int>(i));
  }
  for (auto& [c, l] : label_of) {
    l = static_cast<int>(names.size());
    names.push_back(c);
  }
  if (names.size() < 2) throw DataError(table.source + ": fewer than 2 classes to train on");
  features::VocabularyOptions vo;
  vo.seed = o.seed;
  vo.words = o.words;
  const auto vocab = buildVocabularies(table, views, vo);
  TrainingSet ts;
  ts.class_names = names;
  const std::map<std::string, std::string> modality = setTableDescriptors(ts, table, views, vocab);
  std::map<std::string, int> object_id;
  for (int v : views) {
    const auto& vf = table.views[static_cast<std::size_t>(v)];
    ts.labels.push_back(label_of.at(mapping.apply(vf.category)));
    ts.groups.push_back(
        object_id.emplace(vf.category + "/" + vf.instance, static_cast<int>(object_id.size()))
            .first->second);
  }
  SvmBankOptions bo = o.quick ? SvmBankOptions::quick() : SvmBankOptions();
  bo.seed = o.seed;
  FusionOptions fo;
  fo.seed = o.seed;
  fo.bags = o.mlp_bags;
  fo.bag_fraction = o.mlp_bag_fraction;
  Progress progress("train: SVMs", names.size() * table.columns.size(), progress_options);
  ModelFile m;
  m.columns = table.columns;
  m.vocabularies = vocab;
  m.classifier = CompositeClassifier::train(ts, modality, {}, bo, fo, &progress);
  progress.finish();
  m.training = {{"source", table.source},
                {"views", views.size()},
                {"objects", object_id.size()},
                {"quick", o.quick},
                {"mlp_bags", o.mlp_bags},
                {"mlp_bag_fraction", o.mlp_bag_fraction},
                {"seed", o.seed},
                {"thesis_classes", o.thesis_classes}};
  return m;
}

}  // namespace mop::classify
