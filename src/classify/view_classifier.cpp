#include "mop/classify/view_classifier.hpp"

#include "mop/core/error.hpp"
#include "mop/features/extraction.hpp"

namespace mop::classify {

ViewClassifier::ViewClassifier(const std::string& model_path, const std::string& mode)
    : model_(loadModel(model_path)) {
  mode_ = mode.empty() ? model_.classifier.defaultMode() : mode;
  if (!model_.classifier.hasMode(mode_))
    throw InvalidArgument("mode " + mode_ + ": not in the model " + model_path);
  used_ = model_.classifier.modes().at(mode_).descriptors();
  const features::DescriptorRegistry registry = features::builtinRegistry();
  for (int k : used_) {
    const auto& col = model_.columns.at(static_cast<std::size_t>(k));
    descriptors_.push_back(registry.create(col.name, col.options));
  }
}

Prediction ViewClassifier::classify(const features::ObjectView& view) const {
  const std::vector<cv::Mat> values = features::computeDescriptors(view, descriptors_);
  std::vector<std::vector<float>> vec(model_.columns.size());
  std::vector<const float*> raw(model_.columns.size(), nullptr);
  for (std::size_t j = 0; j < used_.size(); ++j) {
    const auto k = static_cast<std::size_t>(used_[j]);
    if (model_.columns[k].bow) {
      vec[k] = model_.vocabularies[k].histogram(values[j]);
    } else {
      const cv::Mat row = values[j].reshape(1, 1);
      vec[k].assign(row.ptr<float>(0), row.ptr<float>(0) + row.cols);
    }
    raw[k] = vec[k].data();
  }
  return model_.classifier.predict(mode_, raw);
}

features::ObjectView toObjectView(const scene::CandidateView& v, std::uint64_t seed) {
  features::ObjectView ov;
  ov.color = v.frame.color;
  ov.mask = v.frame.mask;
  ov.points = v.points;
  ov.camera = v.frame.camera;
  ov.seed = seed;
  return ov;
}

Prediction ViewClassifier::classify(const scene::CandidateView& v, std::uint64_t seed) const {
  return classify(toObjectView(v, seed));
}

const std::string& ViewClassifier::className(int label) const {
  return model_.classifier.bank().classNames().at(static_cast<std::size_t>(label));
}

std::vector<std::string> ViewClassifier::classNames() const {
  return model_.classifier.bank().classNames();
}

}  // namespace mop::classify
