#include "mop/features/bag_of_words.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <opencv2/core.hpp>
#include <opencv2/core/hal/intrin.hpp>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/core/rng.hpp"
#include "mop/features/options_json.hpp"

namespace mop::features {

void VocabularyOptions::validate() const {
  requireField(words >= 1, "VocabularyOptions.words", words, "must be >= 1");
  requireField(max_samples >= words, "VocabularyOptions.max_samples", max_samples,
               "must be >= words (" + std::to_string(words) + ")");
  requireField(max_iterations >= 1, "VocabularyOptions.max_iterations", max_iterations,
               "must be >= 1");
  requireField(epsilon >= 0 && std::isfinite(epsilon), "VocabularyOptions.epsilon", epsilon,
               "must be finite and >= 0");
  requireField(attempts >= 1, "VocabularyOptions.attempts", attempts, "must be >= 1");
}

Json VocabularyOptions::toJson() const {
  return {{"words", words},     {"max_samples", max_samples}, {"max_iterations", max_iterations},
          {"epsilon", epsilon}, {"attempts", attempts},       {"seed", seed}};
}

VocabularyOptions VocabularyOptions::fromJson(const Json& j, const std::string& where) {
  rejectUnknownOptions(j, {"words", "max_samples", "max_iterations", "epsilon", "attempts", "seed"},
                       where);
  VocabularyOptions o;
  readOption(j, "words", o.words, where);
  readOption(j, "max_samples", o.max_samples, where);
  readOption(j, "max_iterations", o.max_iterations, where);
  readOption(j, "epsilon", o.epsilon, where);
  readOption(j, "attempts", o.attempts, where);
  readOption(j, "seed", o.seed, where);
  o.validate();
  return o;
}

Vocabulary::Vocabulary(const cv::Mat& words, std::string descriptor, Json descriptor_options)
    : descriptor_(std::move(descriptor)), descriptor_options_(std::move(descriptor_options)) {
  if (words.empty() || words.type() != CV_32FC1 || words.rows < 1)
    throw InvalidArgument("Vocabulary words: expected a non-empty k x d CV_32F matrix");
  if (!cv::checkRange(words)) throw InvalidArgument("Vocabulary words: non-finite values");
  words_ = words.clone();
  norms2_.resize(words_.rows);
  for (int k = 0; k < words_.rows; ++k)
    norms2_[k] = static_cast<float>(words_.row(k).dot(words_.row(k)));
  // Blocks of 4 words interleaved by dimension (zero words pad the last block).
  const int d = words_.cols, blocks = (words_.rows + 3) / 4;
  interleaved_.assign(static_cast<std::size_t>(blocks) * d * 4, 0.f);
  for (int k = 0; k < words_.rows; ++k)
    for (int i = 0; i < d; ++i)
      interleaved_[(static_cast<std::size_t>(k / 4) * d + i) * 4 + k % 4] = words_.at<float>(k, i);
}

Vocabulary Vocabulary::build(const std::vector<cv::Mat>& local_sets,
                             const VocabularyOptions& options, const std::string& descriptor,
                             const Json& descriptor_options) {
  options.validate();
  int dim = -1;
  std::vector<std::pair<int, int>> rows;  // (set, row) of every local descriptor
  for (std::size_t s = 0; s < local_sets.size(); ++s) {
    const cv::Mat& m = local_sets[s];
    if (m.rows == 0) continue;
    if (m.type() != CV_32FC1)
      throw DataError("vocabulary '" + descriptor + "': local descriptors of view " +
                      std::to_string(s) + " are not CV_32F");
    if (dim < 0) dim = m.cols;
    if (m.cols != dim)
      throw DataError("vocabulary '" + descriptor + "': view " + std::to_string(s) + " has " +
                      std::to_string(m.cols) + "-dim local descriptors, earlier views " +
                      std::to_string(dim));
    for (int r = 0; r < m.rows; ++r) rows.emplace_back(static_cast<int>(s), r);
  }
  if (static_cast<long>(rows.size()) < options.words)
    throw DataError("vocabulary '" + descriptor + "': " + std::to_string(rows.size()) +
                    " local descriptors in the training views, need at least words = " +
                    std::to_string(options.words));
  // Seeded uniform sample without replacement (partial Fisher-Yates), kept in input order.
  Rng rng(deriveSeed(options.seed, 0x626f77));
  const std::size_t n = std::min<std::size_t>(rows.size(), options.max_samples);
  if (n < rows.size()) {
    for (std::size_t i = 0; i < n; ++i)
      std::swap(rows[i],
                rows[i + static_cast<std::size_t>(rng.uniformInt(0, rows.size() - 1 - i))]);
    rows.resize(n);
    std::sort(rows.begin(), rows.end());
  }
  cv::Mat data(static_cast<int>(n), dim, CV_32F);
  for (std::size_t i = 0; i < n; ++i) {
    const cv::Mat& m = local_sets[rows[i].first];
    std::copy_n(m.ptr<float>(rows[i].second), dim, data.ptr<float>(static_cast<int>(i)));
  }
  if (!cv::checkRange(data))
    throw DataError("vocabulary '" + descriptor + "': non-finite local descriptor values");

  // cv::kmeans draws from the calling thread's cv::theRNG(): seed it, restore it afterwards.
  cv::RNG& global_rng = cv::theRNG();
  const cv::RNG saved = global_rng;
  global_rng = cv::RNG(mixSeed(options.seed) | 1u);
  cv::Mat labels, centers;
  try {
    cv::kmeans(data, options.words, labels,
               cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS,
                                options.max_iterations, options.epsilon),
               options.attempts, cv::KMEANS_PP_CENTERS, centers);
  } catch (...) {
    global_rng = saved;
    throw;
  }
  global_rng = saved;
  return Vocabulary(centers, descriptor, descriptor_options);
}

int Vocabulary::nearest(const float* x) const {
  // argmin_k |x - w_k|² = argmin_k (|w_k|² - 2 w_k·x). Four words per vector lane group: each
  // lane sums its word's products in dimension order with a separate multiply and add, so every
  // dot product is rounded exactly as the one-word-at-a-time loop rounds it. Two groups at a
  // time, so two independent sums are in flight (one alone waited on its own additions).
  const int d = words_.cols, k_max = words_.rows, groups = (k_max + 3) / 4;
  int best = 0;
  float best_v = std::numeric_limits<float>::infinity();
  float dots[8];
  const auto consider = [&](int k0, const float* dot, int count) {
    for (int j = 0; j < count && k0 + j < k_max; ++j) {
      const float v = norms2_[k0 + j] - 2.f * dot[j];
      if (v < best_v) {
        best_v = v;
        best = k0 + j;
      }
    }
  };
  int g = 0;
  for (; g + 2 <= groups; g += 2) {
    const float* w0 = &interleaved_[static_cast<std::size_t>(g) * d * 4];
    const float* w1 = w0 + static_cast<std::size_t>(d) * 4;
    cv::v_float32x4 acc0 = cv::v_setzero_f32(), acc1 = acc0;
    for (int i = 0; i < d; ++i) {
      const cv::v_float32x4 xi = cv::v_setall_f32(x[i]);
      acc0 = acc0 + cv::v_load(w0 + 4 * i) * xi;
      acc1 = acc1 + cv::v_load(w1 + 4 * i) * xi;
    }
    cv::v_store(dots, acc0);
    cv::v_store(dots + 4, acc1);
    consider(4 * g, dots, 8);
  }
  if (g < groups) {
    const float* w = &interleaved_[static_cast<std::size_t>(g) * d * 4];
    cv::v_float32x4 acc = cv::v_setzero_f32();
    for (int i = 0; i < d; ++i) acc = acc + cv::v_load(w + 4 * i) * cv::v_setall_f32(x[i]);
    cv::v_store(dots, acc);
    consider(4 * g, dots, 4);
  }
  return best;
}

std::vector<int> Vocabulary::assign(const cv::Mat& locals) const {
  if (empty()) throw DataError("vocabulary '" + descriptor_ + "' is empty");
  if (locals.rows == 0) return {};
  if (locals.type() != CV_32FC1 || locals.cols != dim())
    throw DataError("vocabulary '" + descriptor_ + "': local descriptors are " +
                    std::to_string(locals.cols) + "-dim (type " + std::to_string(locals.type()) +
                    "), vocabulary words are " + std::to_string(dim()) + "-dim CV_32F");
  std::vector<int> a(locals.rows);
  for (int r = 0; r < locals.rows; ++r) a[r] = nearest(locals.ptr<float>(r));
  return a;
}

std::vector<float> Vocabulary::histogram(const cv::Mat& locals) const {
  const std::vector<int> a = assign(locals);
  std::vector<float> h(size(), 0.f);
  if (a.empty()) return h;
  const float w = 1.f / static_cast<float>(a.size());
  for (int k : a) h[k] += w;
  return h;
}

Json Vocabulary::toJson() const {
  Json w = Json::array();
  for (int k = 0; k < words_.rows; ++k) {
    const float* p = words_.ptr<float>(k);
    w.push_back(std::vector<float>(p, p + words_.cols));
  }
  return {{"format", "mop-vocabulary"},
          {"version", kFormatVersion},
          {"descriptor", descriptor_},
          {"descriptor_options", descriptor_options_},
          {"words", words_.rows},
          {"dim", words_.cols},
          {"data", w}};
}

Vocabulary Vocabulary::fromJson(const Json& j, const std::string& where) {
  if (!j.is_object()) throw IoError(where, "vocabulary: expected a JSON object");
  if (requireJson<std::string>(j, "format", where) != "mop-vocabulary")
    throw IoError(where, "not a mop vocabulary (format = " + j.at("format").dump() + ")");
  const int version = requireJson<int>(j, "version", where);
  if (version != kFormatVersion)
    throw IoError(where, "vocabulary format version " + std::to_string(version) +
                             " (this build reads version " + std::to_string(kFormatVersion) + ")");
  rejectUnknownFields(
      j, {"format", "version", "descriptor", "descriptor_options", "words", "dim", "data"}, where);
  const auto descriptor = requireJson<std::string>(j, "descriptor", where);
  const int k = requireJson<int>(j, "words", where);
  const int d = requireJson<int>(j, "dim", where);
  if (k < 1 || d < 1) throw IoError(where, "vocabulary words and dim must be >= 1");
  const auto data = requireJson<std::vector<std::vector<float>>>(j, "data", where);
  if (static_cast<int>(data.size()) != k)
    throw IoError(where, "vocabulary has " + std::to_string(data.size()) + " rows, header says " +
                             std::to_string(k));
  cv::Mat w(k, d, CV_32F);
  for (int r = 0; r < k; ++r) {
    if (static_cast<int>(data[r].size()) != d)
      throw IoError(where, "vocabulary row " + std::to_string(r) + " has " +
                               std::to_string(data[r].size()) + " values, expected " +
                               std::to_string(d));
    for (int c = 0; c < d; ++c) {
      if (!std::isfinite(data[r][c])) throw IoError(where, "vocabulary has non-finite values");
      w.at<float>(r, c) = data[r][c];
    }
  }
  Json opts = j.contains("descriptor_options") ? j.at("descriptor_options") : Json::object();
  return Vocabulary(w, descriptor, opts);
}

void Vocabulary::save(const std::string& path) const {
  if (empty()) throw InvalidArgument("Vocabulary::save(" + path + "): empty vocabulary");
  writeJsonFile(path, toJson());
}

Vocabulary Vocabulary::load(const std::string& path) { return fromJson(readJsonFile(path), path); }

BowDescriptor::BowDescriptor(std::shared_ptr<const LocalDescriptor> local, Vocabulary vocabulary)
    : local_(std::move(local)), vocabulary_(std::move(vocabulary)) {
  if (!local_) throw InvalidArgument("BowDescriptor: null local descriptor");
  if (vocabulary_.empty())
    throw InvalidArgument("BowDescriptor(" + local_->name() + "): empty vocabulary");
  if (vocabulary_.dim() != local_->localDim())
    throw InvalidArgument("BowDescriptor(" + local_->name() +
                          "): vocabulary dim = " + std::to_string(vocabulary_.dim()) +
                          ", local descriptor dim " + std::to_string(local_->localDim()));
  if (!vocabulary_.descriptor().empty() && vocabulary_.descriptor() != local_->name())
    throw InvalidArgument("BowDescriptor(" + local_->name() + "): vocabulary descriptor = '" +
                          vocabulary_.descriptor() + "'");
}

std::vector<float> BowDescriptor::compute(const ObjectView& view) const {
  return vocabulary_.histogram(local_->computeLocal(view));
}

}  // namespace mop::features
