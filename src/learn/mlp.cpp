#include "mop/learn/mlp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/learn/cross_validation.hpp"

namespace mop::learn {

struct Mlp::Impl {
  cv::Ptr<cv::ml::ANN_MLP> net;
  // The trained network in plain form for predicting one row without OpenCV's per-call
  // allocations (about 2 µs per call, which a bag of MLPs per class multiplies): input
  // standardisation, per layer (inputs + 1 bias row) × nodes, output scale, and the symmetric
  // sigmoid's α, β (f(u) = β (1 − e^{−αu}) / (1 + e^{−αu}), applied on every layer).
  Eigen::VectorXd in_scale, in_shift, out_scale, out_shift;
  std::vector<Eigen::MatrixXd> layers;
  double alpha = 1, beta = 1;

  void cache(double a, double b) {
    alpha = a;
    beta = b;
    const cv::Mat sizes = net->getLayerSizes();
    const int count = static_cast<int>(sizes.total());
    auto pairs = [](const cv::Mat& w, Eigen::VectorXd& scale, Eigen::VectorXd& shift) {
      const int n = static_cast<int>(w.total()) / 2;
      scale.resize(n);
      shift.resize(n);
      for (int j = 0; j < n; ++j) {
        scale(j) = w.at<double>(2 * j);
        shift(j) = w.at<double>(2 * j + 1);
      }
    };
    pairs(net->getWeights(0), in_scale, in_shift);
    pairs(net->getWeights(count), out_scale, out_shift);
    layers.clear();
    for (int l = 1; l < count; ++l) {
      const cv::Mat w = net->getWeights(l);
      Eigen::MatrixXd m(w.rows, w.cols);
      for (int r = 0; r < w.rows; ++r)
        for (int c = 0; c < w.cols; ++c) m(r, c) = w.at<double>(r, c);
      layers.push_back(std::move(m));
    }
  }

  void forward(const float* x, float* out) const {
    Eigen::VectorXd a(in_scale.size());
    for (Eigen::Index j = 0; j < a.size(); ++j)
      a(j) = static_cast<double>(x[j]) * in_scale(j) + in_shift(j);
    for (const auto& w : layers) {
      const Eigen::Index n = w.rows() - 1;
      Eigen::VectorXd u = w.topRows(n).transpose() * a + w.row(n).transpose();
      for (Eigen::Index j = 0; j < u.size(); ++j) {
        const double e = std::exp(-alpha * u(j));
        u(j) = std::isinf(e) ? -beta : beta * (1.0 - e) / (1.0 + e);
      }
      a = std::move(u);
    }
    for (Eigen::Index j = 0; j < a.size(); ++j)
      out[j] = static_cast<float>(a(j) * out_scale(j) + out_shift(j));
  }
};

Mlp::Mlp() : impl_(std::make_unique<Impl>()) {}
Mlp::~Mlp() = default;
Mlp::Mlp(Mlp&&) noexcept = default;
Mlp& Mlp::operator=(Mlp&&) noexcept = default;
Mlp::Mlp(const Mlp& o) : impl_(std::make_unique<Impl>()), hidden_(o.hidden_) {
  // ANN_MLP has no clone; a serialised copy is exact (weights are written with 17 digits).
  if (!o.empty()) {
    ArchiveWriter w;
    o.save(w);
    ArchiveReader r(w.bytes(), "Mlp copy");
    *this = load(r);
  }
}
Mlp& Mlp::operator=(const Mlp& o) {
  if (this != &o) *this = Mlp(o);
  return *this;
}

void MlpOptions::validate() const {
  for (std::size_t i = 0; i < hidden.size(); ++i)
    requireField(hidden[i] >= 1, "MlpOptions.hidden[" + std::to_string(i) + "]", hidden[i],
                 "must be >= 1");
  requireField(max_iterations >= 1, "MlpOptions.max_iterations", max_iterations, "must be >= 1");
  requireField(epsilon >= 0, "MlpOptions.epsilon", epsilon, "must be >= 0");
}

namespace {

constexpr double kAlpha = 1.0, kBeta = 1.0;  // SIGMOID_SYM parameters (outputs in (−1, 1))

cv::Mat asMat(const FeatureMatrix& x) {
  // FeatureMatrix is row-major float: wrap without copying (callers keep x alive), then clone.
  return cv::Mat(static_cast<int>(x.rows()), static_cast<int>(x.cols()), CV_32F,
                 const_cast<float*>(x.data()))
      .clone();
}

//! Per-sample weights making positives and negatives of output 0 weigh the same in total.
cv::Mat balancedWeights(const FeatureMatrix& y) {
  double pos = 0, neg = 0;
  for (Eigen::Index i = 0; i < y.rows(); ++i) (y(i, 0) > 0 ? pos : neg) += 1;
  cv::Mat w(static_cast<int>(y.rows()), 1, CV_32F);
  for (Eigen::Index i = 0; i < y.rows(); ++i) {
    const bool p = y(i, 0) > 0;
    const double n = p ? pos : neg;
    w.at<float>(static_cast<int>(i)) =
        static_cast<float>(static_cast<double>(y.rows()) / (2.0 * std::max(1.0, n)));
  }
  return w;
}

//! Samples per chunk of OpenCV's RPROP loop (ann_mlp.cpp: 65536 / (2 · Σ layer sizes)).
//! OpenCV 4.6 reads the weight of sample i of chunk k as sw[k + i] instead of sw[k · chunk + i]
//! (RPropLoop), so sample weights are only applied correctly when all samples fit one chunk.
int rpropChunk(const std::vector<int>& layers) {
  int total = 0;
  for (int l : layers) total += l;
  return std::max(1, 65536 / (2 * total));
}

//! Class balance by replication instead of weights: the rows of the smaller class of output 0
//! repeated round(larger / smaller) times, the others once.
std::vector<int> replicatedRows(const FeatureMatrix& y) {
  std::vector<int> pos, neg;
  for (Eigen::Index i = 0; i < y.rows(); ++i)
    (y(i, 0) > 0 ? pos : neg).push_back(static_cast<int>(i));
  const bool pos_small = pos.size() < neg.size();
  const auto& small = pos_small ? pos : neg;
  const auto& large = pos_small ? neg : pos;
  const int k = small.empty()
                    ? 1
                    : std::max(1, static_cast<int>(std::lround(static_cast<double>(large.size()) /
                                                               static_cast<double>(small.size()))));
  std::vector<int> rows(large);
  for (int r = 0; r < k; ++r) rows.insert(rows.end(), small.begin(), small.end());
  std::sort(rows.begin(), rows.end());
  return rows;
}

}  // namespace

Mlp Mlp::train(const FeatureMatrix& x, const FeatureMatrix& y, const MlpOptions& options) {
  options.validate();
  if (x.rows() == 0 || x.cols() == 0 || y.cols() == 0)
    throw DataError("Mlp::train: empty training data");
  if (x.rows() != y.rows())
    throw DataError("Mlp::train: " + std::to_string(x.rows()) + " inputs but " +
                    std::to_string(y.rows()) + " targets");
  if (!x.allFinite() || !y.allFinite()) throw DataError("Mlp::train: non-finite values");
  if (y.maxCoeff() > 1.0f || y.minCoeff() < -1.0f)
    throw DataError("Mlp::train: targets must lie in [-1, 1]");
  Mlp m;
  m.hidden_ = options.hidden;
  auto net = cv::ml::ANN_MLP::create();
  std::vector<int> layers;
  layers.push_back(static_cast<int>(x.cols()));
  for (int h : options.hidden) layers.push_back(h);
  layers.push_back(static_cast<int>(y.cols()));
  net->setLayerSizes(cv::Mat(layers, true));
  net->setActivationFunction(cv::ml::ANN_MLP::SIGMOID_SYM, kAlpha, kBeta);  // outputs in (−1, 1)
  net->setTrainMethod(cv::ml::ANN_MLP::RPROP);
  net->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS,
                                        options.max_iterations, options.epsilon));
  cv::Ptr<cv::ml::TrainData> data;
  if (options.balance_classes && x.rows() > rpropChunk(layers)) {
    // Too many samples for OpenCV's weighted RPROP (see rpropChunk): balance by replication.
    const std::vector<int> rows = replicatedRows(y);
    data = cv::ml::TrainData::create(asMat(selectRows(x, rows)), cv::ml::ROW_SAMPLE,
                                     asMat(selectRows(y, rows)));
  } else {
    const cv::Mat weights = options.balance_classes ? balancedWeights(y) : cv::Mat();
    data = cv::ml::TrainData::create(asMat(x), cv::ml::ROW_SAMPLE, asMat(y), cv::noArray(),
                                     cv::noArray(), weights);
  }
  if (!net->train(data, cv::ml::ANN_MLP::NO_OUTPUT_SCALE))
    throw DataError("Mlp::train: OpenCV ANN_MLP training failed");
  m.impl_->net = net;
  m.impl_->cache(kAlpha, kBeta);
  return m;
}

bool Mlp::empty() const { return !impl_ || !impl_->net || !impl_->net->isTrained(); }

int Mlp::inputs() const {
  if (empty()) return 0;
  return impl_->net->getLayerSizes().at<int>(0);
}
int Mlp::outputs() const {
  if (empty()) return 0;
  const cv::Mat l = impl_->net->getLayerSizes();
  return l.at<int>(static_cast<int>(l.total()) - 1);
}

std::vector<float> Mlp::predict(const float* x) const {
  if (empty()) throw DataError("Mlp::predict: untrained network");
  std::vector<float> out(static_cast<std::size_t>(impl_->out_scale.size()));
  impl_->forward(x, out.data());
  return out;
}

FeatureMatrix Mlp::predict(const FeatureMatrix& x) const {
  if (empty()) throw DataError("Mlp::predict: untrained network");
  if (x.cols() != inputs())
    throw DataError("Mlp::predict: " + std::to_string(x.cols()) + " inputs, network has " +
                    std::to_string(inputs()));
  cv::Mat out;
  impl_->net->predict(asMat(x), out);
  FeatureMatrix y(out.rows, out.cols);
  for (int i = 0; i < out.rows; ++i)
    for (int j = 0; j < out.cols; ++j) y(i, j) = out.at<float>(i, j);
  return y;
}

void Mlp::save(ArchiveWriter& w) const {
  w.tag("mlp");
  w.ints(hidden_);
  if (empty()) {
    w.str("");
    return;
  }
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << "ann_mlp"
     << "{";
  impl_->net->write(fs);
  fs << "}";
  w.str(fs.releaseAndGetString());
}

Mlp Mlp::load(ArchiveReader& r) {
  r.expect("mlp");
  Mlp m;
  m.hidden_ = r.ints();
  const std::string text = r.str();
  if (text.empty()) return m;
  try {
    cv::FileStorage fs(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
    const cv::FileNode node = fs["ann_mlp"];
    if (static_cast<std::string>(node["activation_function"]) != "SIGMOID_SYM")
      r.fail("mlp: stored network is not a symmetric-sigmoid ANN_MLP");
    auto net = cv::ml::ANN_MLP::create();
    net->read(node);
    if (!net->isTrained()) r.fail("mlp: stored network has no weights");
    m.impl_->net = net;
    m.impl_->cache(static_cast<double>(node["f_param1"]), static_cast<double>(node["f_param2"]));
  } catch (const mop::Error&) {
    throw;
  } catch (const std::exception& e) {
    // cv::Exception, and std::length_error from OpenCV's FileStorage parser on a corrupt text
    // (fuzz/regressions/model/).
    r.fail(std::string("mlp: cannot read the stored network: ") + e.what());
  }
  return m;
}

std::vector<std::vector<int>> defaultMlpCandidates() {
  return {{2}, {4}, {8}, {16}, {4, 4}, {8, 4}};
}

MlpSelection selectMlpStructure(const FeatureMatrix& x, const FeatureMatrix& y,
                                const std::vector<int>& groups,
                                const std::vector<std::vector<int>>& candidates,
                                const MlpOptions& base, int folds, std::uint64_t seed) {
  requireField(!candidates.empty(), "selectMlpStructure.candidates.size", 0, "must be >= 1");
  requireField(folds >= 2, "selectMlpStructure.folds", folds, "must be >= 2");
  if (x.rows() != y.rows() || x.rows() == 0)
    throw DataError("selectMlpStructure: empty or mismatched training data");
  std::vector<int> labels(static_cast<std::size_t>(y.rows()));
  for (Eigen::Index i = 0; i < y.rows(); ++i)
    labels[static_cast<std::size_t>(i)] = y(i, 0) > 0 ? 1 : 0;
  const std::vector<int> f = groups.empty() ? stratifiedKFold(labels, folds, seed)
                                            : stratifiedGroupKFold(labels, groups, folds, seed);
  const cv::Mat w = balancedWeights(y);
  MlpSelection sel;
  sel.candidates = candidates;
  sel.cv_error.assign(candidates.size(), 0.0);
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    MlpOptions o = base;
    o.hidden = candidates[c];
    double err = 0, wsum = 0;
    for (int k = 0; k < folds; ++k) {
      const auto test = foldMembers(f, k, true);
      const auto train = foldMembers(f, k, false);
      if (test.empty() || train.empty()) continue;
      const Mlp m = Mlp::train(selectRows(x, train), selectRows(y, train), o);
      const FeatureMatrix yt = selectRows(y, test);
      const FeatureMatrix pred = m.predict(selectRows(x, test));
      for (Eigen::Index i = 0; i < yt.rows(); ++i) {
        const double wi =
            base.balance_classes ? w.at<float>(test[static_cast<std::size_t>(i)]) : 1.0;
        err += wi * static_cast<double>((pred.row(i) - yt.row(i)).squaredNorm()) /
               static_cast<double>(yt.cols());
        wsum += wi;
      }
    }
    sel.cv_error[c] = wsum > 0 ? err / wsum : std::numeric_limits<double>::infinity();
  }
  auto size = [](const std::vector<int>& h) {
    int s = 0;
    for (int v : h) s += v;
    return s;
  };
  std::size_t best = 0;
  for (std::size_t c = 1; c < candidates.size(); ++c) {
    const double d = sel.cv_error[c] - sel.cv_error[best];
    if (d < -1e-12 || (std::abs(d) <= 1e-12 && size(candidates[c]) < size(candidates[best])))
      best = c;
  }
  sel.hidden = candidates[best];
  return sel;
}

}  // namespace mop::learn
