#pragma once
//! \file bag_of_words.hpp
//! Bag of words (sec. 2.4): local descriptors sampled from training views of all classes are
//! clustered by k-means into a vocabulary (k = 50 words, "Vocabulary size was kept at 50
//! throughout all experiments"); a view then becomes the normalised histogram of its local
//! descriptors' nearest words. The vocabulary must be built from training objects only.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mop/core/json.hpp"
#include "mop/features/descriptor.hpp"

namespace mop::features {

struct VocabularyOptions {
  int words = 50;            //!< k, the vocabulary size (sec. 2.4)
  int max_samples = 40000;   //!< cap on the local descriptors clustered (uniform sample)
  int max_iterations = 100;  //!< k-means iterations per attempt
  double epsilon = 1e-4;     //!< k-means stops when centres move less than this
  int attempts = 3;          //!< k-means restarts (k-means++ seeding); best compactness wins
  std::uint64_t seed = 1;    //!< seeds the sample and k-means (same seed → same vocabulary)
  void validate() const;     //!< InvalidArgument naming the field
  Json toJson() const;
  static VocabularyOptions fromJson(const Json& j, const std::string& where = "VocabularyOptions");
};

//! k words of dimension d (a k × d CV_32F matrix), plus the name and options of the local
//! descriptor they quantise, so a mismatch is caught when a model is loaded.
class Vocabulary {
 public:
  Vocabulary() = default;
  //! `words` is k × d CV_32F (copied), k ≥ 1, all finite.
  Vocabulary(const cv::Mat& words, std::string descriptor,
             Json descriptor_options = Json::object());

  //! k-means over (a seeded sample of at most max_samples of) the rows of every matrix in
  //! `local_sets` (one matrix per training view, n_i × d CV_32F, n_i may be 0). Throws DataError
  //! when there are fewer rows than words or the dimensions differ. OpenCV's global RNG, which
  //! cv::kmeans draws from, is seeded from options.seed and restored afterwards.
  static Vocabulary build(const std::vector<cv::Mat>& local_sets, const VocabularyOptions& options,
                          const std::string& descriptor,
                          const Json& descriptor_options = Json::object());

  int size() const { return words_.rows; }  //!< k
  int dim() const { return words_.cols; }   //!< d
  bool empty() const { return words_.empty(); }
  const cv::Mat& words() const { return words_; }
  const std::string& descriptor() const { return descriptor_; }
  const Json& descriptorOptions() const { return descriptor_options_; }

  //! Index of the word nearest (Euclidean) to the d floats at `x`; ties → lowest index.
  int nearest(const float* x) const;
  //! Nearest word of each row of `locals` (n × d CV_32F).
  std::vector<int> assign(const cv::Mat& locals) const;
  //! The view's bag of words: counts of nearest words divided by n (sums to 1); all zeros
  //! when `locals` has no rows. DataError when the column count is not dim().
  std::vector<float> histogram(const cv::Mat& locals) const;

  //! JSON form {"format": "mop-vocabulary", "version": 1, ...} (see docs/formats.md).
  Json toJson() const;
  //! Validates format, version, sizes and finiteness; IoError(where, problem).
  static Vocabulary fromJson(const Json& j, const std::string& where);
  void save(const std::string& path) const;  //!< atomic
  static Vocabulary load(const std::string& path);

  static constexpr int kFormatVersion = 1;

 private:
  cv::Mat words_;              // k × d CV_32F, continuous
  std::vector<float> norms2_;  // |w|² per word
  // words_ in blocks of 4 words, dimension-major within a block: [block][dim][word % 4]
  std::vector<float> interleaved_;
  std::string descriptor_;
  Json descriptor_options_ = Json::object();
};

//! A LocalDescriptor plus a Vocabulary as a global Descriptor (Table 2's "BoW" rows):
//! dim() = vocabulary size, compute() = vocabulary.histogram(local.computeLocal(view)).
class BowDescriptor : public Descriptor {
 public:
  //! InvalidArgument when the vocabulary's dimension differs from local->localDim() or its
  //! descriptor name differs from local->name().
  BowDescriptor(std::shared_ptr<const LocalDescriptor> local, Vocabulary vocabulary);
  std::string name() const override { return local_->name(); }
  Modality modality() const override { return local_->modality(); }
  int dim() const override { return vocabulary_.size(); }
  bool isBagOfWords() const override { return true; }
  std::vector<float> compute(const ObjectView& view) const override;
  const Vocabulary& vocabulary() const { return vocabulary_; }
  const LocalDescriptor& local() const { return *local_; }

 private:
  std::shared_ptr<const LocalDescriptor> local_;
  Vocabulary vocabulary_;
};

}  // namespace mop::features
