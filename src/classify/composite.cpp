#include "mop/classify/composite.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <set>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/core/rng.hpp"
#include "mop/learn/cross_validation.hpp"

namespace mop::classify {

void TrainingSet::validate() const {
  if (class_names.empty()) throw DataError("training set: no classes");
  if (descriptor_names.empty() || descriptor_names.size() != features.size())
    throw DataError("training set: " + std::to_string(descriptor_names.size()) +
                    " descriptor names for " + std::to_string(features.size()) + " matrices");
  if (labels.size() != groups.size())
    throw DataError("training set: " + std::to_string(labels.size()) + " labels but " +
                    std::to_string(groups.size()) + " object ids");
  for (std::size_t d = 0; d < features.size(); ++d) {
    if (static_cast<std::size_t>(features[d].rows()) != labels.size())
      throw DataError("training set: descriptor '" + descriptor_names[d] + "' has " +
                      std::to_string(features[d].rows()) + " rows for " +
                      std::to_string(labels.size()) + " samples");
    if (features[d].cols() == 0)
      throw DataError("training set: descriptor '" + descriptor_names[d] + "' has dimension 0");
    if (!features[d].allFinite())
      throw DataError("training set: descriptor '" + descriptor_names[d] +
                      "' has non-finite values");
  }
  std::vector<int> count(class_names.size(), 0);
  for (int l : labels) {
    if (l < 0 || l >= static_cast<int>(class_names.size()))
      throw DataError("training set: label " + std::to_string(l) + " out of range");
    ++count[static_cast<std::size_t>(l)];
  }
  for (std::size_t c = 0; c < count.size(); ++c)
    if (count[c] == 0)
      throw DataError("training set: class '" + class_names[c] + "' has no samples");
  if (class_names.size() < 2) throw DataError("training set: needs at least 2 classes");
}

void SvmBankOptions::validate() const {
  grid.validate();
  requireField(oof_folds >= 2, "SvmBankOptions.oof_folds", oof_folds, "must be >= 2");
  requireField(threads >= 0, "SvmBankOptions.threads", threads, "must be >= 0");
}

SvmBankOptions SvmBankOptions::quick() {
  SvmBankOptions o;
  o.grid.log2c_step = o.grid.log2g_step = 4;
  o.grid.fine = false;
  o.grid.folds = 3;
  o.oof_folds = 5;  // the committee (layer 2 inputs): cheap next to the grid
  return o;
}

void FusionOptions::validate() const {
  requireField(!candidates.empty(), "FusionOptions.candidates.size", 0, "must be >= 1");
  requireField(folds >= 2, "FusionOptions.folds", folds, "must be >= 2");
  requireField(threads >= 0, "FusionOptions.threads", threads, "must be >= 0");
  requireField(bags >= 1, "FusionOptions.bags", bags, "must be >= 1");
  requireField(bag_fraction > 0 && bag_fraction <= 1, "FusionOptions.bag_fraction", bag_fraction,
               "must lie in (0, 1]");
  mlp.validate();
}

// ---------------------------------------------------------------------------------- SvmBank

namespace {

// A committee (one per descriptor and class): coefficient per training row (summed over its
// members), the members' ρ summed, and how many members it has.
struct Committee {
  std::vector<double> coef_by_row;
  double rho_sum = 0;
  int members = 0;
};

// The out-of-fold committee of one one-vs-rest SVM: member f is trained with `o` on the rows
// outside fold f and writes its decision values on fold f into column `c` of `oof`. A fold
// without both classes on its training side trains no member; its held-out samples keep the
// out-of-fold value 0 (never an SVM that saw them).
Committee trainCommittee(const learn::RbfKernelCache& kc, const std::vector<bool>& positive,
                         const std::vector<int>& folds, int n_folds, const learn::RbfSvmOptions& o,
                         int c, Eigen::MatrixXd& oof) {
  Committee cm;
  cm.coef_by_row.assign(positive.size(), 0.0);
  for (int f = 0; f < n_folds; ++f) {
    const std::vector<int> held = learn::foldMembers(folds, f, true);
    const std::vector<int> train = learn::foldMembers(folds, f, false);
    if (held.empty() || train.empty()) continue;
    std::vector<bool> pos;
    bool has_pos = false, has_neg = false;
    for (int r : train) {
      pos.push_back(positive[static_cast<std::size_t>(r)]);
      (pos.back() ? has_pos : has_neg) = true;
    }
    if (!has_pos || !has_neg) continue;
    const learn::BinarySvm m = learn::BinarySvm::train(kc, train, pos, o);
    const std::vector<double> h = m.decision(learn::selectRows(kc.samples(), held));
    for (std::size_t i = 0; i < held.size(); ++i) oof(held[i], c) = h[i];
    const auto& sv = m.supportIndices();
    for (std::size_t j = 0; j < sv.size(); ++j)
      cm.coef_by_row[static_cast<std::size_t>(train[static_cast<std::size_t>(sv[j])])] +=
          m.coefficients()[j];
    cm.rho_sum += m.rho();
    ++cm.members;
  }
  return cm;
}

// Fills descriptor `ds`'s class SVMs from the full SVMs `svms[c]` and (when not empty) the
// committees, pooling their support vectors: they are rows of the same scaled matrix `scaled`.
void poolSupportVectors(SvmBank::DescriptorSvms& ds, const learn::BinarySvm* svms,
                        const Committee* committees, const FeatureMatrix& scaled) {
  const auto N = static_cast<std::size_t>(scaled.rows());
  std::vector<int> row_to_pool(N, -1);
  std::vector<int> pool_rows;
  auto pooled = [&](int r) {
    if (row_to_pool[static_cast<std::size_t>(r)] < 0) {
      row_to_pool[static_cast<std::size_t>(r)] = static_cast<int>(pool_rows.size());
      pool_rows.push_back(r);
    }
    return row_to_pool[static_cast<std::size_t>(r)];
  };
  for (std::size_t c = 0; c < ds.classes.size(); ++c) {
    const auto& s = svms[c];
    auto& cs = ds.classes[c];
    cs.coef = s.coefficients();
    cs.rho = s.rho();
    cs.C = s.C();
    cs.gamma = s.gamma();
    cs.pool_index.clear();
    for (int r : s.supportIndices()) cs.pool_index.push_back(pooled(r));
    cs.committee_pool_index.clear();
    cs.committee_coef.clear();
    if (!committees) continue;
    const Committee& cm = committees[c];
    for (std::size_t r = 0; r < N; ++r)
      if (cm.coef_by_row[r] != 0.0) {
        cs.committee_pool_index.push_back(pooled(static_cast<int>(r)));
        cs.committee_coef.push_back(cm.coef_by_row[r] / cm.members);
      }
    cs.committee_rho = cm.rho_sum / cm.members;
    cs.committee_members = cm.members;
  }
  ds.pool = learn::selectRows(scaled, pool_rows);
}

}  // namespace

SvmBank SvmBank::train(const TrainingSet& data, const SvmBankOptions& options,
                       std::vector<Eigen::MatrixXd>* oof, Progress* progress) {
  data.validate();
  options.validate();
  const int n = static_cast<int>(data.class_names.size());
  const int d = static_cast<int>(data.features.size());
  const auto N = static_cast<Eigen::Index>(data.samples());
  SvmBank bank;
  bank.class_names_ = data.class_names;
  bank.descriptors_.resize(static_cast<std::size_t>(d));
  std::vector<FeatureMatrix> scaled(static_cast<std::size_t>(d));
  for (int k = 0; k < d; ++k) {
    auto& ds = bank.descriptors_[static_cast<std::size_t>(k)];
    ds.name = data.descriptor_names[static_cast<std::size_t>(k)];
    ds.scaler = learn::FeatureScaler::fit(data.features[static_cast<std::size_t>(k)]);
    scaled[static_cast<std::size_t>(k)] =
        ds.scaler.transform(data.features[static_cast<std::size_t>(k)]);
    ds.classes.resize(static_cast<std::size_t>(n));
  }
  if (oof) oof->assign(static_cast<std::size_t>(d), Eigen::MatrixXd::Zero(N, n));

  // One object-wise fold assignment (stratified by class) for every SVM of the bank, so that a
  // sample's out-of-fold outputs of all classes and descriptors come from SVMs that did not see
  // its object, and fold f's SVMs form committee member f.
  std::vector<int> folds;
  if (oof)
    folds = learn::stratifiedGroupKFold(data.labels, data.groups, options.oof_folds,
                                        deriveSeed(options.seed, 1000003ULL));

  std::vector<learn::BinarySvm> svms(static_cast<std::size_t>(n * d));
  std::vector<Committee> committees(oof ? static_cast<std::size_t>(n * d) : 0);
  const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
  // Kernel matrices per descriptor, shared by its n one-vs-rest SVMs (grid, committee, final);
  // built by the first job of the descriptor and freed after its last one.
  std::vector<std::unique_ptr<learn::RbfKernelCache>> kernels(static_cast<std::size_t>(d));
  std::vector<std::once_flag> kernels_built(static_cast<std::size_t>(d));
  std::vector<int> jobs_left(static_cast<std::size_t>(d), n);
  std::string error;
#pragma omp parallel for schedule(dynamic) num_threads(threads)
  for (int job = 0; job < n * d; ++job) {
    const int k = job / n, c = job % n;
    try {
      std::call_once(kernels_built[static_cast<std::size_t>(k)], [&] {
        kernels[static_cast<std::size_t>(k)] =
            std::make_unique<learn::RbfKernelCache>(scaled[static_cast<std::size_t>(k)]);
      });
      const learn::RbfKernelCache& kc = *kernels[static_cast<std::size_t>(k)];
      std::vector<bool> positive(data.labels.size());
      for (std::size_t i = 0; i < positive.size(); ++i) positive[i] = data.labels[i] == c;
      learn::GridSearchOptions g = options.grid;
      g.seed = deriveSeed(options.seed, static_cast<std::uint64_t>(job));
      const learn::GridSearchResult gs = learn::gridSearchRbf(kc, positive, data.groups, g);
      learn::RbfSvmOptions o = options.grid.svm;
      o.C = gs.C;
      o.gamma = gs.gamma;
      if (oof) {
        committees[static_cast<std::size_t>(job)] = trainCommittee(
            kc, positive, folds, options.oof_folds, o, c, (*oof)[static_cast<std::size_t>(k)]);
        if (committees[static_cast<std::size_t>(job)].members == 0)
          throw DataError("descriptor '" + data.descriptor_names[static_cast<std::size_t>(k)] +
                          "', class '" + data.class_names[static_cast<std::size_t>(c)] +
                          "': no out-of-fold SVM could be trained (too few objects)");
      }
      std::vector<int> all(positive.size());
      for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
      svms[static_cast<std::size_t>(job)] = learn::BinarySvm::train(kc, all, positive, o);
      bank.descriptors_[static_cast<std::size_t>(k)]
          .classes[static_cast<std::size_t>(c)]
          .cv_balanced_accuracy = gs.best.balanced_accuracy;
      if (progress) progress->advance();
    } catch (const std::exception& e) {
#pragma omp critical(mop_bank_error)
      if (error.empty()) error = e.what();
    }
    bool last = false;
#pragma omp critical(mop_bank_kernels)
    last = --jobs_left[static_cast<std::size_t>(k)] == 0;
    if (last) kernels[static_cast<std::size_t>(k)].reset();
  }
  if (!error.empty()) throw DataError("training the SVM bank: " + error);

  for (int k = 0; k < d; ++k)
    poolSupportVectors(bank.descriptors_[static_cast<std::size_t>(k)],
                       &svms[static_cast<std::size_t>(k * n)],
                       oof ? &committees[static_cast<std::size_t>(k * n)] : nullptr,
                       scaled[static_cast<std::size_t>(k)]);
  return bank;
}

bool SvmBank::hasCommittees() const {
  for (const auto& ds : descriptors_)
    for (const auto& cs : ds.classes)
      if (cs.committee_members == 0) return false;
  return !descriptors_.empty();
}

void SvmBank::evaluate(int d, const float* raw, std::vector<double>* full,
                       std::vector<double>* committee) const {
  const auto& ds = descriptors_.at(static_cast<std::size_t>(d));
  Eigen::RowVectorXf x(ds.scaler.dim());
  ds.scaler.transformRow(raw, x.data());
  // Committee outputs only when every SVM of this descriptor has one (trained with `oof`).
  const bool with_committee =
      committee && std::all_of(ds.classes.begin(), ds.classes.end(),
                               [](const ClassSvm& cs) { return cs.committee_members > 0; });
  if (full) full->assign(ds.classes.size(), 0.0);
  if (committee) committee->assign(with_committee ? ds.classes.size() : 0, 0.0);
  if (!full && !with_committee) return;
  // ‖x − s‖² for every pooled support vector, shared by the classes' kernels. One row at a
  // time: each row's reduction is vectorised (6x faster than Eigen's rowwise() over the whole
  // pool), and the difference form keeps float's precision (‖s‖² + ‖x‖² − 2 s·x would not).
  Eigen::ArrayXd d2(ds.pool.rows());
  for (Eigen::Index i = 0; i < ds.pool.rows(); ++i) d2[i] = (ds.pool.row(i) - x).squaredNorm();
  // exp(−γ‖x − s‖²) over the pool once per distinct γ (the grid has few values), then per class
  // f(x) = Σ α_i y_i K(s_i, x) − ρ over its own support vectors.
  std::vector<std::pair<double, Eigen::ArrayXd>> kernels;
  kernels.reserve(ds.classes.size());  // never reallocates: the references below stay valid
  const auto kernel = [&](double gamma) -> const Eigen::ArrayXd& {
    for (const auto& k : kernels)
      if (k.first == gamma) return k.second;
    kernels.emplace_back(gamma, (-gamma * d2).exp());
    return kernels.back().second;
  };
  const auto sum = [](const Eigen::ArrayXd& K, const std::vector<int>& index,
                      const std::vector<double>& coef) {
    double f = 0;
    for (std::size_t i = 0; i < index.size(); ++i) f += coef[i] * K[index[i]];
    return f;
  };
  for (std::size_t c = 0; c < ds.classes.size(); ++c) {
    const auto& cs = ds.classes[c];
    const Eigen::ArrayXd& K = kernel(cs.gamma);
    if (full) (*full)[c] = sum(K, cs.pool_index, cs.coef) - cs.rho;
    if (with_committee)  // mean of the members' f(x)
      (*committee)[c] = sum(K, cs.committee_pool_index, cs.committee_coef) - cs.committee_rho;
  }
}

std::vector<double> SvmBank::decisions(int d, const float* raw) const {
  std::vector<double> out;
  evaluate(d, raw, &out, nullptr);
  return out;
}

Eigen::MatrixXd SvmBank::decisions(int d, const FeatureMatrix& raw) const {
  const auto& ds = descriptors_.at(static_cast<std::size_t>(d));
  if (raw.cols() != ds.scaler.dim())
    throw DataError("descriptor '" + ds.name + "': " + std::to_string(raw.cols()) +
                    " values per view, the model was trained on " +
                    std::to_string(ds.scaler.dim()));
  Eigen::MatrixXd out(raw.rows(), classes());
  for (Eigen::Index i = 0; i < raw.rows(); ++i) {
    const auto v = decisions(d, raw.row(i).data());
    for (int c = 0; c < classes(); ++c) out(i, c) = v[static_cast<std::size_t>(c)];
  }
  return out;
}

int SvmBank::descriptorIndex(const std::string& name) const {
  for (std::size_t i = 0; i < descriptors_.size(); ++i)
    if (descriptors_[i].name == name) return static_cast<int>(i);
  return -1;
}

Json SvmBank::summary() const {
  Json j = Json::object();
  for (const auto& ds : descriptors_) {
    Json dj;
    dj["dim"] = ds.scaler.dim();
    dj["pooled_support_vectors"] = ds.pool.rows();
    Json cls = Json::object();
    for (std::size_t c = 0; c < ds.classes.size(); ++c) {
      const auto& cs = ds.classes[c];
      cls[class_names_[c]] = {{"log2_C", std::log2(cs.C)},
                              {"log2_gamma", std::log2(cs.gamma)},
                              {"support_vectors", cs.coef.size()},
                              {"committee_members", cs.committee_members},
                              {"committee_support_vectors", cs.committee_coef.size()},
                              {"cv_balanced_accuracy", cs.cv_balanced_accuracy}};
    }
    dj["classes"] = cls;
    j[ds.name] = dj;
  }
  return j;
}

void SvmBank::save(learn::ArchiveWriter& w) const {
  w.tag("svm_bank");
  w.u64(class_names_.size());
  for (const auto& c : class_names_) w.str(c);
  w.u64(descriptors_.size());
  for (const auto& ds : descriptors_) {
    w.str(ds.name);
    ds.scaler.save(w);
    w.u64(static_cast<std::uint64_t>(ds.pool.rows()));
    w.u64(static_cast<std::uint64_t>(ds.pool.cols()));
    w.floats(ds.pool.data(), static_cast<std::size_t>(ds.pool.size()));
    for (const auto& cs : ds.classes) {
      w.ints(cs.pool_index);
      w.doubles(cs.coef);
      w.f64(cs.rho);
      w.f64(cs.C);
      w.f64(cs.gamma);
      w.f64(cs.cv_balanced_accuracy);
      w.ints(cs.committee_pool_index);
      w.doubles(cs.committee_coef);
      w.f64(cs.committee_rho);
      w.u64(static_cast<std::uint64_t>(cs.committee_members));
    }
  }
}

SvmBank SvmBank::load(learn::ArchiveReader& r) {
  r.expect("svm_bank");
  SvmBank b;
  const auto n = r.u64();
  if (n > 100000) r.fail("svm_bank: implausible class count");
  for (std::uint64_t i = 0; i < n; ++i) b.class_names_.push_back(r.str());
  const auto d = r.u64();
  if (d > 1000) r.fail("svm_bank: implausible descriptor count");
  for (std::uint64_t k = 0; k < d; ++k) {
    DescriptorSvms ds;
    ds.name = r.str();
    ds.scaler = learn::FeatureScaler::load(r);
    const auto rows = r.u64(), cols = r.u64();
    const auto pool = r.floats();
    if (pool.size() != rows * cols ||
        (rows > 0 && cols != static_cast<std::uint64_t>(ds.scaler.dim())))
      r.fail("svm_bank: support-vector pool of descriptor '" + ds.name + "' has the wrong size");
    ds.pool = Eigen::Map<const FeatureMatrix>(pool.data(), static_cast<Eigen::Index>(rows),
                                              static_cast<Eigen::Index>(cols));
    ds.classes.resize(n);
    for (auto& cs : ds.classes) {
      cs.pool_index = r.ints();
      cs.coef = r.doubles();
      cs.rho = r.f64();
      cs.C = r.f64();
      cs.gamma = r.f64();
      cs.cv_balanced_accuracy = r.f64();
      cs.committee_pool_index = r.ints();
      cs.committee_coef = r.doubles();
      cs.committee_rho = r.f64();
      const auto members = r.u64();
      if (members > 1000) r.fail("svm_bank: implausible committee size");
      cs.committee_members = static_cast<int>(members);
      if (cs.pool_index.size() != cs.coef.size() ||
          cs.committee_pool_index.size() != cs.committee_coef.size())
        r.fail("svm_bank: index/coefficient mismatch");
      for (const auto* idx : {&cs.pool_index, &cs.committee_pool_index})
        for (int p : *idx)
          if (p < 0 || static_cast<std::uint64_t>(p) >= rows)
            r.fail("svm_bank: pool index out of range");
    }
    b.descriptors_.push_back(std::move(ds));
  }
  return b;
}

// ------------------------------------------------------------------------------ FusionLayer

std::vector<int> fusionBagRows(const std::vector<int>& labels, const std::vector<int>& groups,
                               int c, double fraction, std::uint64_t seed) {
  std::map<int, bool> objects;  // object -> belongs to class c (sorted: deterministic)
  for (std::size_t i = 0; i < labels.size(); ++i) objects[groups[i]] = labels[i] == c;
  Rng rng(seed);
  std::set<int> keep;
  std::vector<int> pos, neg;
  for (const auto& [o, p] : objects) {
    (p ? pos : neg).push_back(o);
    if (rng.uniform() < fraction) keep.insert(o);
  }
  auto ensure = [&](const std::vector<int>& of) {
    if (of.empty()) return;
    for (int o : of)
      if (keep.count(o)) return;
    keep.insert(
        of[static_cast<std::size_t>(rng.uniformInt(0, static_cast<std::int64_t>(of.size()) - 1))]);
  };
  ensure(pos);
  ensure(neg);
  std::vector<int> rows;
  for (std::size_t i = 0; i < groups.size(); ++i)
    if (keep.count(groups[i])) rows.push_back(static_cast<int>(i));
  return rows;
}

namespace {
//! Mean negative log-likelihood of `labels` under softmax(scores / t) (log-sum-exp, exact).
double softmaxNll(const Eigen::MatrixXd& scores, const std::vector<int>& labels, double t) {
  double sum = 0;
  for (Eigen::Index i = 0; i < scores.rows(); ++i) {
    const double m = scores.row(i).maxCoeff() / t;
    double z = 0;
    for (Eigen::Index c = 0; c < scores.cols(); ++c) z += std::exp(scores(i, c) / t - m);
    sum += m + std::log(z) - scores(i, labels[static_cast<std::size_t>(i)]) / t;
  }
  return sum / static_cast<double>(scores.rows());
}
}  // namespace

double fitSoftmaxTemperature(const Eigen::MatrixXd& scores, const std::vector<int>& labels) {
  if (scores.rows() == 0 || scores.cols() < 2 ||
      static_cast<std::size_t>(scores.rows()) != labels.size())
    throw InvalidArgument(
        "fitSoftmaxTemperature: needs samples x (>= 2) classes and one label each");
  for (int l : labels)
    if (l < 0 || l >= scores.cols())
      throw InvalidArgument("fitSoftmaxTemperature: label " + std::to_string(l) + " out of range");
  const auto nll = [&](double log_t) { return softmaxNll(scores, labels, std::exp(log_t)); };
  // The NLL is convex in 1/T; a golden-section search on log T over a wide bracket.
  double a = std::log(0.005), b = std::log(20.0);
  const double r = (std::sqrt(5.0) - 1) / 2;
  double x1 = b - r * (b - a), x2 = a + r * (b - a), f1 = nll(x1), f2 = nll(x2);
  for (int it = 0; it < 80 && b - a > 1e-6; ++it) {
    if (f1 < f2) {
      b = x2, x2 = x1, f2 = f1, x1 = b - r * (b - a), f1 = nll(x1);
    } else {
      a = x1, x1 = x2, f1 = f2, x2 = a + r * (b - a), f2 = nll(x2);
    }
  }
  return std::exp((a + b) / 2);
}

std::vector<float> softmaxProbabilities(const std::vector<float>& scores, double t) {
  std::vector<float> p(scores.size());
  if (scores.empty()) return p;
  const float m = *std::max_element(scores.begin(), scores.end());
  double z = 0;
  for (std::size_t c = 0; c < scores.size(); ++c) z += std::exp((scores[c] - m) / t);
  for (std::size_t c = 0; c < scores.size(); ++c)
    p[c] = static_cast<float>(std::exp((scores[c] - m) / t) / z);
  return p;
}

Json FusionLayer::calibration() const {
  return {{"method", calibration_method_},
          {"temperature", temperature_},
          {"samples", calibration_samples_},
          {"nll_at_unit_temperature", nll_unit_},
          {"nll_at_fitted_temperature", nll_fitted_}};
}

FusionLayer FusionLayer::train(const std::vector<Eigen::MatrixXd>& oof,
                               const std::vector<int>& labels, const std::vector<int>& groups,
                               const std::vector<int>& descriptors, int classes,
                               const FusionOptions& options) {
  options.validate();
  if (descriptors.empty()) throw InvalidArgument("FusionLayer: no descriptors in the mode");
  for (int k : descriptors)
    if (k < 0 || k >= static_cast<int>(oof.size()))
      throw InvalidArgument("FusionLayer: descriptor index " + std::to_string(k) + " out of range");
  const auto N = static_cast<Eigen::Index>(labels.size());
  FusionLayer f;
  f.descriptors_ = descriptors;
  f.mlps_.resize(static_cast<std::size_t>(classes));
  const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
  std::string error;
  // Scores of every training sample for calibration: out of bag where the bag allows it.
  Eigen::MatrixXd held_out(N, classes);
  bool all_out_of_bag = options.bags > 1;
#pragma omp parallel for schedule(dynamic) num_threads(threads)
  for (int c = 0; c < classes; ++c) {
    try {
      FeatureMatrix x(N, static_cast<Eigen::Index>(descriptors.size()));
      FeatureMatrix y(N, 1);
      for (Eigen::Index i = 0; i < N; ++i) {
        for (std::size_t k = 0; k < descriptors.size(); ++k)
          x(i, static_cast<Eigen::Index>(k)) =
              static_cast<float>(oof[static_cast<std::size_t>(descriptors[k])](i, c));
        y(i, 0) = labels[static_cast<std::size_t>(i)] == c ? 1.0f : -1.0f;
      }
      const learn::MlpSelection sel =
          learn::selectMlpStructure(x, y, groups, options.candidates, options.mlp, options.folds,
                                    deriveSeed(options.seed, static_cast<std::uint64_t>(c)));
      learn::MlpOptions o = options.mlp;
      o.hidden = sel.hidden;
      auto& bag = f.mlps_[static_cast<std::size_t>(c)];
      std::vector<double> sum_out(static_cast<std::size_t>(N), 0.0),
          sum_all(static_cast<std::size_t>(N), 0.0);
      std::vector<int> count_out(static_cast<std::size_t>(N), 0);
      if (options.bags == 1) {
        bag.push_back(learn::Mlp::train(x, y, o));
        for (Eigen::Index i = 0; i < N; ++i)
          sum_all[static_cast<std::size_t>(i)] = bag.back().predict(x.row(i).data())[0];
      } else {
        for (int b = 0; b < options.bags; ++b) {
          const std::vector<int> rows =
              fusionBagRows(labels, groups, c, options.bag_fraction,
                            deriveSeed(deriveSeed(options.seed, static_cast<std::uint64_t>(c)),
                                       static_cast<std::uint64_t>(b) + 1));
          bag.push_back(
              learn::Mlp::train(learn::selectRows(x, rows), learn::selectRows(y, rows), o));
          std::vector<char> in_bag(static_cast<std::size_t>(N), 0);
          for (int r : rows) in_bag[static_cast<std::size_t>(r)] = 1;
          for (Eigen::Index i = 0; i < N; ++i) {
            const float s = bag.back().predict(x.row(i).data())[0];
            sum_all[static_cast<std::size_t>(i)] += s;
            if (!in_bag[static_cast<std::size_t>(i)]) {
              sum_out[static_cast<std::size_t>(i)] += s;
              ++count_out[static_cast<std::size_t>(i)];
            }
          }
        }
      }
      for (Eigen::Index i = 0; i < N; ++i) {
        const auto k = static_cast<std::size_t>(i);
        if (count_out[k] > 0) {
          held_out(i, c) = sum_out[k] / count_out[k];
        } else {
          held_out(i, c) = sum_all[k] / static_cast<double>(bag.size());
          if (options.bags > 1) {
#pragma omp atomic write
            all_out_of_bag = false;
          }
        }
      }
    } catch (const std::exception& e) {
#pragma omp critical(mop_fusion_error)
      if (error.empty()) error = e.what();
    }
  }
  if (!error.empty()) throw DataError("training the fusion MLPs: " + error);
  if (classes >= 2 && N > 0) {
    f.temperature_ = fitSoftmaxTemperature(held_out, labels);
    f.calibration_method_ = options.bags == 1 ? "in-sample"
                            : all_out_of_bag
                                ? "out-of-bag"
                                : "out-of-bag (in-bag where a sample was in every bag)";
    f.calibration_samples_ = static_cast<int>(N);
    f.nll_unit_ = softmaxNll(held_out, labels, 1.0);
    f.nll_fitted_ = softmaxNll(held_out, labels, f.temperature_);
  }
  return f;
}

std::vector<float> FusionLayer::scores(const std::vector<std::vector<double>>& svm) const {
  std::vector<float> out(mlps_.size());
  std::vector<float> in(descriptors_.size());
  for (std::size_t c = 0; c < mlps_.size(); ++c) {
    for (std::size_t k = 0; k < descriptors_.size(); ++k)
      in[k] = static_cast<float>(svm.at(static_cast<std::size_t>(descriptors_[k])).at(c));
    float sum = 0;
    for (const auto& m : mlps_[c]) sum += m.predict(in.data())[0];
    out[c] = sum / static_cast<float>(mlps_[c].size());
  }
  return out;
}

std::vector<std::vector<int>> FusionLayer::structures() const {
  std::vector<std::vector<int>> s;
  for (const auto& bag : mlps_) s.push_back(bag.front().hidden());
  return s;
}

void FusionLayer::save(learn::ArchiveWriter& w) const {
  w.tag("fusion_layer");
  w.ints(descriptors_);
  w.u64(mlps_.size());
  for (const auto& bag : mlps_) {
    w.u64(bag.size());
    for (const auto& m : bag) m.save(w);
  }
  w.tag("fusion_calibration");
  w.f64(temperature_);
  w.str(calibration_method_);
  w.u64(static_cast<std::uint64_t>(calibration_samples_));
  w.f64(nll_unit_);
  w.f64(nll_fitted_);
}

FusionLayer FusionLayer::load(learn::ArchiveReader& r) {
  r.expect("fusion_layer");
  FusionLayer f;
  f.descriptors_ = r.ints();
  const auto n = r.u64();
  if (n > 100000) r.fail("fusion_layer: implausible class count");
  for (std::uint64_t c = 0; c < n; ++c) {
    const auto b = r.u64();
    if (b < 1 || b > 10000) r.fail("fusion_layer: implausible MLP count per class");
    std::vector<learn::Mlp> bag;
    for (std::uint64_t i = 0; i < b; ++i) bag.push_back(learn::Mlp::load(r));
    f.mlps_.push_back(std::move(bag));
  }
  r.expect("fusion_calibration");
  f.temperature_ = r.f64();
  if (!(f.temperature_ > 0) || !std::isfinite(f.temperature_))
    r.fail("fusion_calibration: temperature must be positive");
  f.calibration_method_ = r.str();
  f.calibration_samples_ = static_cast<int>(r.u64());
  f.nll_unit_ = r.f64();
  f.nll_fitted_ = r.f64();
  return f;
}

// ----------------------------------------------------------------------- CompositeClassifier

std::map<std::string, std::vector<std::string>> CompositeClassifier::standardModes(
    const std::vector<std::string>& names, const std::map<std::string, std::string>& modality) {
  std::map<std::string, std::vector<std::string>> modes;
  std::vector<std::string> d2, d3;
  for (const auto& n : names) {
    const auto it = modality.find(n);
    if (it == modality.end()) throw InvalidArgument("descriptor '" + n + "': modality unknown");
    (it->second == "2d" ? d2 : d3).push_back(n);
  }
  if (!d2.empty()) modes["2d"] = d2;
  if (!d3.empty()) modes["3d"] = d3;
  if (!d2.empty() && !d3.empty()) modes["2d+3d"] = names;
  return modes;
}

CompositeClassifier CompositeClassifier::train(
    const TrainingSet& data, const std::map<std::string, std::string>& modality,
    std::map<std::string, std::vector<std::string>> modes, const SvmBankOptions& bank_options,
    const FusionOptions& fusion_options, Progress* progress) {
  if (modes.empty()) modes = standardModes(data.descriptor_names, modality);
  CompositeClassifier cc;
  std::vector<Eigen::MatrixXd> oof;
  cc.bank_ = SvmBank::train(data, bank_options, &oof, progress);
  for (const auto& [mode, names] : modes) {
    std::vector<int> idx;
    for (const auto& n : names) {
      const int k = cc.bank_.descriptorIndex(n);
      if (k < 0)
        throw InvalidArgument("mode '" + mode + "': descriptor '" + n +
                              "' not in the training set");
      idx.push_back(k);
    }
    FusionOptions fo = fusion_options;
    fo.seed = deriveSeed(fusion_options.seed, stableHash(mode));
    cc.modes_.emplace(mode, FusionLayer::train(oof, data.labels, data.groups, idx,
                                               static_cast<int>(data.class_names.size()), fo));
  }
  return cc;
}

namespace {

// The bank's outputs for the descriptors whose `raw` is not null: the committees, and the full
// SVMs when `with_full`.
CompositeClassifier::BankDecisions evaluateBank(const SvmBank& bank,
                                                const std::vector<const float*>& raw,
                                                bool with_full) {
  if (static_cast<int>(raw.size()) != bank.descriptors())
    throw DataError(std::to_string(raw.size()) + " descriptor vectors, the model has " +
                    std::to_string(bank.descriptors()));
  CompositeClassifier::BankDecisions out;
  out.full.resize(raw.size());
  out.committee.resize(raw.size());
  for (std::size_t k = 0; k < raw.size(); ++k)
    if (raw[k])
      bank.evaluate(static_cast<int>(k), raw[k], with_full ? &out.full[k] : nullptr,
                    &out.committee[k]);
  return out;
}

}  // namespace

CompositeClassifier::BankDecisions CompositeClassifier::bankDecisions(
    const std::vector<const float*>& raw) const {
  return evaluateBank(bank_, raw, true);
}

Prediction CompositeClassifier::fuse(const std::string& mode, const BankDecisions& svm) const {
  const auto it = modes_.find(mode);
  if (it == modes_.end()) throw InvalidArgument("mode '" + mode + "' is not in the model");
  for (int k : it->second.descriptors())
    if (svm.committee.at(static_cast<std::size_t>(k)).empty())
      throw DataError("mode '" + mode + "' needs descriptor '" + bank_.descriptor(k).name +
                      "' (and a bank trained with its out-of-fold committees)");
  Prediction p;
  p.scores = it->second.scores(svm.committee);
  p.label = static_cast<int>(std::max_element(p.scores.begin(), p.scores.end()) - p.scores.begin());
  p.confidence = p.scores[static_cast<std::size_t>(p.label)];
  p.probabilities = it->second.probabilities(p.scores);
  return p;
}

Prediction CompositeClassifier::predict(const std::string& mode,
                                        const std::vector<const float*>& raw) const {
  const auto it = modes_.find(mode);
  if (it == modes_.end()) throw InvalidArgument("mode '" + mode + "' is not in the model");
  std::vector<const float*> needed(raw.size(), nullptr);
  for (int k : it->second.descriptors())
    if (static_cast<std::size_t>(k) < raw.size())
      needed[static_cast<std::size_t>(k)] = raw[static_cast<std::size_t>(k)];
  // Layer 2 reads the committees only: the full SVMs are not evaluated (a wrong count throws).
  return fuse(mode, evaluateBank(bank_, needed, false));
}

std::string CompositeClassifier::defaultMode() const {
  if (modes_.count("2d+3d")) return "2d+3d";
  std::string best;
  std::size_t most = 0;
  for (const auto& [m, f] : modes_)
    if (f.descriptors().size() > most) {
      most = f.descriptors().size();
      best = m;
    }
  return best;
}

Json CompositeClassifier::summary() const {
  Json j;
  j["classes"] = bank_.classNames();
  Json names = Json::array();
  for (int k = 0; k < bank_.descriptors(); ++k) names.push_back(bank_.descriptor(k).name);
  j["descriptors"] = names;
  Json modes = Json::object();
  for (const auto& [m, f] : modes_) {
    Json mj;
    Json dn = Json::array();
    for (int k : f.descriptors()) dn.push_back(bank_.descriptor(k).name);
    mj["descriptors"] = dn;
    Json st = Json::object();
    const auto s = f.structures();
    for (std::size_t c = 0; c < s.size(); ++c) st[bank_.classNames()[c]] = s[c];
    mj["mlp_hidden"] = st;
    mj["mlp_bags"] = f.bags();
    mj["calibration"] = f.calibration();
    modes[m] = mj;
  }
  j["modes"] = modes;
  j["svm"] = bank_.summary();
  return j;
}

void CompositeClassifier::save(learn::ArchiveWriter& w) const {
  w.tag("composite_classifier");
  bank_.save(w);
  w.u64(modes_.size());
  for (const auto& [m, f] : modes_) {
    w.str(m);
    f.save(w);
  }
}

CompositeClassifier CompositeClassifier::load(learn::ArchiveReader& r) {
  r.expect("composite_classifier");
  CompositeClassifier cc;
  cc.bank_ = SvmBank::load(r);
  const auto n = r.u64();
  if (n > 1000) r.fail("composite_classifier: implausible mode count");
  for (std::uint64_t i = 0; i < n; ++i) {
    std::string m = r.str();
    FusionLayer f = FusionLayer::load(r);
    for (int k : f.descriptors())
      if (k < 0 || k >= cc.bank_.descriptors())
        r.fail("mode '" + m + "': descriptor index out of range");
    cc.modes_.emplace(std::move(m), std::move(f));
  }
  return cc;
}

}  // namespace mop::classify
