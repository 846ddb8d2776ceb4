#include "mop/classify/feature_table.hpp"

#include "mop/core/error.hpp"
#include "mop/features/feature_file.hpp"

namespace mop::classify {

FeatureTable featureTableFromFile(const features::FeatureFile& file, const std::string& where) {
  FeatureTable t;
  t.source = where;
  for (const auto& c : file.header().columns)
    t.columns.push_back(
        DescriptorColumn{c.name, features::toString(c.modality), c.bow, c.dim, c.options});
  for (const auto& v : file.views()) {
    ViewFeatures vf;
    vf.category = v.category;
    vf.instance = v.instance;
    vf.view = v.index;
    if (v.values.size() != t.columns.size())
      throw IoError(where, "view " + v.key() + ": " + std::to_string(v.values.size()) +
                               " descriptor values for " + std::to_string(t.columns.size()) +
                               " columns");
    for (std::size_t c = 0; c < t.columns.size(); ++c) {
      const cv::Mat& m = v.values[c];
      if (t.columns[c].bow) {
        vf.global.emplace_back();
        vf.local.push_back(m);
      } else {
        if (m.rows != 1 || m.cols != t.columns[c].dim || m.type() != CV_32F)
          throw IoError(where, "view " + v.key() + ": descriptor '" + t.columns[c].name +
                                   "' is not 1 × " + std::to_string(t.columns[c].dim));
        vf.global.emplace_back(m.ptr<float>(0), m.ptr<float>(0) + m.cols);
        vf.local.emplace_back();
      }
      vf.failed.push_back(false);
    }
    t.views.push_back(std::move(vf));
  }
  t.validate();
  return t;
}

FeatureTable loadFeatureTable(const std::string& path) {
  return featureTableFromFile(features::FeatureFile::load(path), path);
}

}  // namespace mop::classify
