#include "mop/classify/view_classifier.hpp"

#include <chrono>

#include "mop/core/error.hpp"

namespace mop::classify {

ViewClassifier::ViewClassifier(const std::string& model_path, const std::string& mode)
    : model_(loadModel(model_path)), mode_(mode) {
  init(model_path);
}

ViewClassifier::ViewClassifier(ModelFile model, const std::string& mode)
    : model_(std::move(model)), mode_(mode) {
  init("the model");
}

void ViewClassifier::init(const std::string& where) {
  if (mode_.empty()) mode_ = model_.classifier.defaultMode();
  if (!model_.classifier.hasMode(mode_))
    throw InvalidArgument("mode " + mode_ + ": not in " +
                          (where == "the model" ? where : "the model " + where));
  used_ = model_.classifier.modes().at(mode_).descriptors();
  const features::DescriptorRegistry registry = features::builtinRegistry();
  for (int k : used_) {
    const auto& col = model_.columns.at(static_cast<std::size_t>(k));
    descriptors_.push_back(registry.create(col.name, col.options));
  }
}

Prediction ViewClassifier::classify(const features::ObjectView& view, Timing* timing) const {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<double> each_ms;
  const std::vector<cv::Mat> values =
      features::computeDescriptors(view, descriptors_, timing ? &each_ms : nullptr);
  const auto t1 = std::chrono::steady_clock::now();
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
  Prediction p = model_.classifier.predict(mode_, raw);
  if (timing) {
    timing->descriptors_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    timing->descriptor_ms.clear();
    for (std::size_t j = 0; j < each_ms.size(); ++j)
      timing->descriptor_ms[descriptors_[j].name] = each_ms[j];
    timing->classify_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
  }
  return p;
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

Prediction ViewClassifier::classify(const scene::CandidateView& v, std::uint64_t seed,
                                    Timing* timing) const {
  return classify(toObjectView(v, seed), timing);
}

const std::string& ViewClassifier::className(int label) const {
  return classNames().at(static_cast<std::size_t>(label));
}

const std::vector<std::string>& ViewClassifier::classNames() const {
  return model_.classifier.bank().classNames();
}

}  // namespace mop::classify
