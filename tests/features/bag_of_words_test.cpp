#include "mop/features/bag_of_words.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <opencv2/core.hpp>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/core/rng.hpp"

using namespace mop;
using namespace mop::features;

namespace {

// Views whose local descriptors come from `clusters` well separated Gaussian blobs in R^d.
std::vector<cv::Mat> clusteredViews(int views, int per_view, int clusters, int d,
                                    std::uint64_t seed, cv::Mat* centres_out = nullptr) {
  Rng rng(seed);
  cv::Mat centres(clusters, d, CV_32F);
  for (int c = 0; c < clusters; ++c)
    for (int i = 0; i < d; ++i) centres.at<float>(c, i) = static_cast<float>(rng.uniform(-10, 10));
  std::vector<cv::Mat> out;
  for (int v = 0; v < views; ++v) {
    cv::Mat m(per_view, d, CV_32F);
    for (int r = 0; r < per_view; ++r) {
      const int c = static_cast<int>(rng.uniformInt(0, clusters - 1));
      for (int i = 0; i < d; ++i)
        m.at<float>(r, i) = centres.at<float>(c, i) + static_cast<float>(rng.normal(0, 0.1));
    }
    out.push_back(m);
  }
  if (centres_out) *centres_out = centres;
  return out;
}

}  // namespace

TEST(Vocabulary, RecoversClusterCentres) {
  cv::Mat centres;
  const auto views = clusteredViews(20, 30, 4, 8, 7, &centres);
  VocabularyOptions o;
  o.words = 4;
  const Vocabulary v = Vocabulary::build(views, o, "test");
  ASSERT_EQ(v.size(), 4);
  ASSERT_EQ(v.dim(), 8);
  for (int c = 0; c < 4; ++c) {
    double best = 1e9;
    for (int k = 0; k < 4; ++k) best = std::min(best, cv::norm(v.words().row(k), centres.row(c)));
    EXPECT_LT(best, 0.1) << "centre " << c;
  }
}

TEST(Vocabulary, SameSeedSameVocabularyAndGlobalRngRestored) {
  const auto views = clusteredViews(10, 50, 12, 16, 3);
  VocabularyOptions o;
  o.words = 10;
  o.max_samples = 200;  // exercises the seeded sample
  const std::uint64_t before = cv::theRNG().state;
  const Vocabulary a = Vocabulary::build(views, o, "test");
  EXPECT_EQ(cv::theRNG().state, before);
  const Vocabulary b = Vocabulary::build(views, o, "test");
  EXPECT_EQ(cv::norm(a.words(), b.words(), cv::NORM_INF), 0.0);
  o.seed = 99;
  const Vocabulary c = Vocabulary::build(views, o, "test");
  EXPECT_GT(cv::norm(a.words(), c.words(), cv::NORM_INF), 0.0);
}

TEST(Vocabulary, NearestMatchesBruteForcePeer) {
  const auto views = clusteredViews(5, 40, 50, 64, 11);
  VocabularyOptions o;
  const Vocabulary v = Vocabulary::build(views, o, "test");
  Rng rng(5);
  cv::Mat q(500, 64, CV_32F);
  cv::randu(q, -12, 12);
  cv::Mat dist, idx;
  cv::batchDistance(q, v.words(), dist, CV_32F, idx, cv::NORM_L2, 1);  // OpenCV as the peer
  const auto a = v.assign(q);
  int agree = 0;
  for (int r = 0; r < q.rows; ++r) {
    if (a[r] == idx.at<int>(r)) {
      ++agree;
    } else {  // only an exact tie (to float rounding) may differ
      EXPECT_NEAR(cv::norm(q.row(r), v.words().row(a[r])), dist.at<float>(r), 1e-3);
    }
  }
  EXPECT_GE(agree, 499);
}

TEST(Vocabulary, HistogramIsNormalisedAndEmptyIsZero) {
  cv::Mat centres;
  const auto views = clusteredViews(10, 30, 3, 4, 21, &centres);
  VocabularyOptions o;
  o.words = 3;
  const Vocabulary v = Vocabulary::build(views, o, "test");
  cv::Mat q(4, 4, CV_32F);
  for (int r = 0; r < 3; ++r) centres.row(0).copyTo(q.row(r));
  centres.row(2).copyTo(q.row(3));
  const auto h = v.histogram(q);
  ASSERT_EQ(h.size(), 3u);
  float sum = 0, mx = 0;
  for (float x : h) sum += x, mx = std::max(mx, x);
  EXPECT_NEAR(sum, 1.0f, 1e-6);
  EXPECT_NEAR(mx, 0.75f, 1e-6);
  const auto z = v.histogram(cv::Mat(0, 4, CV_32F));
  for (float x : z) EXPECT_EQ(x, 0.f);
  EXPECT_THROW(v.histogram(cv::Mat(2, 5, CV_32F, cv::Scalar(0))), DataError);
}

TEST(Vocabulary, BadTrainingDataIsRejected) {
  VocabularyOptions o;
  o.words = 50;
  EXPECT_THROW(Vocabulary::build(clusteredViews(1, 10, 2, 4, 1), o, "test"), DataError);
  std::vector<cv::Mat> mixed = {cv::Mat(60, 4, CV_32F, cv::Scalar(1)),
                                cv::Mat(60, 5, CV_32F, cv::Scalar(1))};
  EXPECT_THROW(Vocabulary::build(mixed, o, "test"), DataError);
  o.words = 0;
  EXPECT_THROW(o.validate(), InvalidArgument);
  try {
    o.validate();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("VocabularyOptions.words = 0"), std::string::npos);
  }
}

TEST(Vocabulary, SaveLoadRoundTripAndBadFiles) {
  const auto views = clusteredViews(10, 30, 6, 8, 4);
  VocabularyOptions o;
  o.words = 6;
  const Vocabulary v = Vocabulary::build(views, o, "surf", {{"upright", false}});
  TempDir dir("vocab");
  const std::string path = dir.path() + "/surf.vocab.json";
  v.save(path);
  const Vocabulary w = Vocabulary::load(path);
  EXPECT_EQ(cv::norm(v.words(), w.words(), cv::NORM_INF), 0.0);
  EXPECT_EQ(w.descriptor(), "surf");
  EXPECT_EQ(w.descriptorOptions(), Json({{"upright", false}}));

  auto expectIo = [&](const std::string& text, const std::string& needle) {
    const std::string p = dir.path() + "/bad.json";
    writeTextAtomic(p, text);
    try {
      Vocabulary::load(p);
      ADD_FAILURE() << "no error for " << needle;
    } catch (const IoError& e) {
      EXPECT_EQ(e.path(), p);
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  Json j = v.toJson();
  j["version"] = 99;
  expectIo(j.dump(), "version 99");
  j = v.toJson();
  j["data"].erase(j["data"].begin());
  expectIo(j.dump(), "rows");
  j = v.toJson();
  j["format"] = "something";
  expectIo(j.dump(), "not a mop vocabulary");
  const std::string full = v.toJson().dump();
  expectIo(full.substr(0, full.size() / 2), "invalid JSON");
  EXPECT_THROW(Vocabulary::load(dir.path() + "/missing.json"), IoError);
}

namespace {
class ConstantLocal : public LocalDescriptor {
 public:
  std::string name() const override { return "const"; }
  Modality modality() const override { return Modality::k2D; }
  int localDim() const override { return 2; }
  cv::Mat computeLocal(const ObjectView&) const override {
    return (cv::Mat_<float>(3, 2) << 0, 0, 0, 0, 10, 10);
  }
};
}  // namespace

TEST(BowDescriptor, AdaptsLocalDescriptorAndChecksDims) {
  const cv::Mat words = (cv::Mat_<float>(2, 2) << 0, 0, 10, 10);
  BowDescriptor bow(std::make_shared<ConstantLocal>(), Vocabulary(words, "const"));
  EXPECT_EQ(bow.dim(), 2);
  EXPECT_TRUE(bow.isBagOfWords());
  const auto h = bow.compute(ObjectView{});
  EXPECT_NEAR(h[0], 2.f / 3.f, 1e-6);
  EXPECT_NEAR(h[1], 1.f / 3.f, 1e-6);
  EXPECT_THROW(BowDescriptor(std::make_shared<ConstantLocal>(),
                             Vocabulary(cv::Mat(2, 3, CV_32F, cv::Scalar(0)), "const")),
               InvalidArgument);
  EXPECT_THROW(BowDescriptor(std::make_shared<ConstantLocal>(), Vocabulary(words, "other")),
               InvalidArgument);
}

TEST(Vocabulary, NearestEqualsTheOneWordAtATimeLoop) {
  // The blocked nearest-word search against the straightforward loop over the words (the same
  // formula |w|² − 2 w·x, one product sum per word in dimension order): the same index on
  // seeded random words and queries, for vocabulary sizes that do and do not fill the blocks
  // of four and the pairs of blocks, and for duplicate words (ties go to the lower index).
  Rng rng(18);
  for (const auto& [k, d] :
       {std::pair{1, 64}, {3, 64}, {4, 91}, {7, 91}, {8, 64}, {12, 50}, {50, 64}, {201, 91}}) {
    cv::Mat words(k, d, CV_32F);
    for (int r = 0; r < k; ++r)
      for (int i = 0; i < d; ++i) words.at<float>(r, i) = static_cast<float>(rng.uniform(-1, 1));
    if (k > 2) words.row(0).copyTo(words.row(k - 1));  // a tie with the first word
    const Vocabulary v(words, "test");
    for (int q = 0; q < 200; ++q) {
      std::vector<float> x(d);
      for (float& e : x) e = static_cast<float>(rng.uniform(-1, 1));
      if (q == 0) words.row(0).copyTo(cv::Mat(1, d, CV_32F, x.data()));
      int best = 0;
      float best_v = std::numeric_limits<float>::infinity();
      for (int r = 0; r < k; ++r) {
        const float* w = words.ptr<float>(r);
        float dot = 0.f;
        for (int i = 0; i < d; ++i) dot += w[i] * x[i];
        const float value = static_cast<float>(words.row(r).dot(words.row(r))) - 2.f * dot;
        if (value < best_v) {
          best_v = value;
          best = r;
        }
      }
      EXPECT_EQ(v.nearest(x.data()), best) << "k = " << k << ", d = " << d << ", query " << q;
    }
  }
}
