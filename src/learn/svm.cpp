#include "mop/learn/svm.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>

#include "libsvm_util.hpp"
#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/learn/cross_validation.hpp"
#include "mop/learn/metrics.hpp"

namespace mop::learn {

namespace detail {

SvmNodes::SvmNodes(const FeatureMatrix& x) {
  start_.reserve(static_cast<std::size_t>(x.rows()));
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    start_.push_back(nodes_.size());
    for (Eigen::Index j = 0; j < x.cols(); ++j) {
      const float v = x(i, j);
      if (v != 0.0f) nodes_.push_back({static_cast<int>(j + 1), static_cast<double>(v)});
    }
    nodes_.push_back({-1, 0.0});
  }
}

svm_parameter makeParameter(const RbfSvmOptions& o, double positive_weight, int* weight_label,
                            double* weight) {
  svm_parameter p{};
  p.svm_type = C_SVC;
  p.kernel_type = RBF;
  p.degree = 3;
  p.gamma = o.gamma;
  p.coef0 = 0;
  p.cache_size = o.cache_mb;
  p.eps = o.eps;
  p.C = o.C;
  p.nu = 0.5;
  p.p = 0.1;
  p.shrinking = 1;
  p.probability = o.probability ? 1 : 0;
  *weight_label = 1;
  *weight = positive_weight;
  p.nr_weight = o.balance_classes ? 1 : 0;
  p.weight_label = o.balance_classes ? weight_label : nullptr;
  p.weight = o.balance_classes ? weight : nullptr;
  return p;
}

void silenceLibsvm() {
  static std::once_flag once;
  std::call_once(once, [] { svm_set_print_string_function([](const char*) {}); });
}

namespace {

//! libsvm C-SVC on the problem (x, y = ±1), the positive class weighted n− / n+ when balancing.
//! Null when one class is absent. The model references the rows of `x`.
SvmModelPtr trainProblem(std::vector<svm_node*>& x, std::vector<double>& y, const RbfSvmOptions& o,
                         int kernel_type) {
  silenceLibsvm();
  const auto npos = static_cast<std::size_t>(std::count(y.begin(), y.end(), 1.0));
  const std::size_t nneg = y.size() - npos;
  if (npos == 0 || nneg == 0) return nullptr;
  svm_problem prob{};
  prob.l = static_cast<int>(y.size());
  prob.y = y.data();
  prob.x = x.data();
  int wl;
  double w;
  svm_parameter param =
      makeParameter(o, static_cast<double>(nneg) / static_cast<double>(npos), &wl, &w);
  param.kernel_type = kernel_type;
  if (const char* err = svm_check_parameter(&prob, &param))
    throw InvalidArgument(std::string("libsvm rejected the parameters: ") + err);
  // svm_train copies the x pointers it needs into the model (SV pointers into the caller's rows).
  SvmModelPtr m(svm_train(&prob, &param));
  // The model's param points at our weight arrays; clear them so nothing dangles.
  m->param.weight_label = nullptr;
  m->param.weight = nullptr;
  m->param.nr_weight = 0;
  return m;
}

}  // namespace

SvmModelPtr trainSubset(const SvmNodes& nodes, const std::vector<bool>& positive,
                        const std::vector<int>& idx, const RbfSvmOptions& o) {
  std::vector<double> y;
  std::vector<svm_node*> x;
  for (int i : idx) {
    y.push_back(positive[static_cast<std::size_t>(i)] ? 1.0 : -1.0);
    x.push_back(nodes.row(i));
  }
  return trainProblem(x, y, o, RBF);
}

double orientedDecision(const svm_model* m, const svm_node* x) {
  double dec = 0;
  svm_predict_values(m, x, &dec);
  return m->label[0] == 1 ? dec : -dec;
}

//! One kernel matrix in libsvm's precomputed layout: row i is {0: i + 1} (the sample's serial
//! number), {j + 1: K(x_i, x_j)} for every j, then the −1 terminator.
struct PrecomputedKernel {
  Eigen::Index n = 0;
  std::vector<svm_node> nodes;
  svm_node* row(Eigen::Index i) const {
    return const_cast<svm_node*>(&nodes[static_cast<std::size_t>(i * (n + 2))]);
  }
  double k(Eigen::Index i, Eigen::Index j) const {
    return nodes[static_cast<std::size_t>(i * (n + 2) + 1 + j)].value;
  }
};

//! Trains on the samples `idx` of `K` with labels `positive[t]` for sample idx[t]. Returns null
//! when one class is absent. The model references `K`, which must outlive it.
SvmModelPtr trainPrecomputed(const PrecomputedKernel& K, const std::vector<int>& idx,
                             const std::vector<bool>& positive, const RbfSvmOptions& o) {
  std::vector<double> y;
  std::vector<svm_node*> x;
  for (std::size_t t = 0; t < idx.size(); ++t) {
    y.push_back(positive[t] ? 1.0 : -1.0);
    x.push_back(K.row(idx[t]));
  }
  return trainProblem(x, y, o, PRECOMPUTED);
}

}  // namespace detail

// --------------------------------------------------------------------------- RbfKernelCache

struct RbfKernelCache::Impl {
  FeatureMatrix x;
  Eigen::MatrixXd d2;  // pairwise squared distances (symmetric)
  double budget_bytes = 0;
  mutable std::mutex mutex;
  struct Entry {
    std::shared_ptr<const detail::PrecomputedKernel> kernel;
    std::uint64_t last_use = 0;
  };
  mutable std::map<double, Entry> entries;
  mutable std::uint64_t clock = 0;
  mutable std::size_t built = 0;

  double bytesPerKernel() const {
    const auto n = static_cast<double>(x.rows());
    return n * (n + 2) * static_cast<double>(sizeof(svm_node));
  }

  std::shared_ptr<const detail::PrecomputedKernel> kernel(double gamma) const {
    const std::lock_guard<std::mutex> lock(mutex);
    auto it = entries.find(gamma);
    if (it != entries.end()) {
      it->second.last_use = ++clock;
      return it->second.kernel;
    }
    // Evict the least recently used matrices beyond the budget (holders keep theirs alive).
    while (!entries.empty() &&
           static_cast<double>(entries.size() + 1) * bytesPerKernel() > budget_bytes) {
      auto lru = entries.begin();
      for (auto e = entries.begin(); e != entries.end(); ++e)
        if (e->second.last_use < lru->second.last_use) lru = e;
      entries.erase(lru);
    }
    auto k = std::make_shared<detail::PrecomputedKernel>();
    const Eigen::Index n = x.rows();
    k->n = n;
    k->nodes.resize(static_cast<std::size_t>(n * (n + 2)));
    for (Eigen::Index i = 0; i < n; ++i) {
      svm_node* r = k->row(i);
      r[0] = {0, static_cast<double>(i + 1)};
      for (Eigen::Index j = 0; j < n; ++j)
        r[j + 1] = {static_cast<int>(j + 1), std::exp(-gamma * d2(j, i))};
      r[n + 1] = {-1, 0.0};
    }
    ++built;
    entries[gamma] = {k, ++clock};
    return k;
  }
};

RbfKernelCache::RbfKernelCache(const FeatureMatrix& x, double budget_mb) : impl_(new Impl) {
  requireField(budget_mb > 0, "RbfKernelCache.budget_mb", budget_mb, "must be > 0");
  if (!x.allFinite()) throw DataError("RbfKernelCache: non-finite feature values");
  impl_->x = x;
  impl_->budget_bytes = budget_mb * 1024.0 * 1024.0;
  const Eigen::MatrixXd xd = x.cast<double>();
  const Eigen::VectorXd sq = xd.rowwise().squaredNorm();
  Eigen::MatrixXd d2 = -2.0 * (xd * xd.transpose());
  d2.colwise() += sq;
  d2.rowwise() += sq.transpose();
  d2 = d2.cwiseMax(0.0);
  d2.diagonal().setZero();
  impl_->d2 = std::move(d2);
}

RbfKernelCache::~RbfKernelCache() = default;

const FeatureMatrix& RbfKernelCache::samples() const { return impl_->x; }
Eigen::Index RbfKernelCache::rows() const { return impl_->x.rows(); }
double RbfKernelCache::value(double gamma, Eigen::Index i, Eigen::Index j) const {
  return impl_->kernel(gamma)->k(i, j);
}
std::size_t RbfKernelCache::built() const {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->built;
}

void RbfSvmOptions::validate() const {
  requireField(C > 0 && std::isfinite(C), "RbfSvmOptions.C", C, "must be > 0");
  requireField(gamma > 0 && std::isfinite(gamma), "RbfSvmOptions.gamma", gamma, "must be > 0");
  requireField(cache_mb > 0, "RbfSvmOptions.cache_mb", cache_mb, "must be > 0");
  requireField(eps > 0, "RbfSvmOptions.eps", eps, "must be > 0");
}

void GridSearchOptions::validate() const {
  requireField(log2c_min <= log2c_max, "GridSearchOptions.log2c_min", log2c_min,
               "must be <= log2c_max");
  requireField(log2g_min <= log2g_max, "GridSearchOptions.log2g_min", log2g_min,
               "must be <= log2g_max");
  requireField(log2c_step > 0, "GridSearchOptions.log2c_step", log2c_step, "must be > 0");
  requireField(log2g_step > 0, "GridSearchOptions.log2g_step", log2g_step, "must be > 0");
  requireField(!fine || fine_step > 0, "GridSearchOptions.fine_step", fine_step, "must be > 0");
  requireField(fine_radius >= 0, "GridSearchOptions.fine_radius", fine_radius, "must be >= 0");
  requireField(folds >= 2, "GridSearchOptions.folds", folds, "must be >= 2");
  requireField(threads >= 0, "GridSearchOptions.threads", threads, "must be >= 0");
  svm.validate();
}

BinarySvm BinarySvm::fromLibsvm(const svm_model* m, const FeatureMatrix& x,
                                const std::vector<int>* rows, const RbfSvmOptions& options) {
  BinarySvm s;
  const bool flip = m->label[0] != 1;
  s.c_ = options.C;
  s.gamma_ = options.gamma;
  s.rho_ = flip ? -m->rho[0] : m->rho[0];
  s.sv_.resize(m->l, x.cols());
  s.coef_.resize(static_cast<std::size_t>(m->l));
  s.sv_index_.resize(static_cast<std::size_t>(m->l));
  for (int i = 0; i < m->l; ++i) {
    const int t = m->sv_indices[i] - 1;  // libsvm: 1-based training index
    s.sv_index_[static_cast<std::size_t>(i)] = t;
    s.sv_.row(i) = x.row(rows ? (*rows)[static_cast<std::size_t>(t)] : t);
    s.coef_[static_cast<std::size_t>(i)] = flip ? -m->sv_coef[0][i] : m->sv_coef[0][i];
  }
  if (options.probability && m->probA && m->probB) {
    s.prob_a_ = m->probA[0];
    s.prob_b_ = flip ? -m->probB[0] : m->probB[0];
  }
  return s;
}

BinarySvm BinarySvm::train(const FeatureMatrix& x, const std::vector<bool>& positive,
                           const RbfSvmOptions& options) {
  options.validate();
  if (static_cast<std::size_t>(x.rows()) != positive.size())
    throw DataError("BinarySvm::train: " + std::to_string(x.rows()) + " samples but " +
                    std::to_string(positive.size()) + " labels");
  if (!x.allFinite()) throw DataError("BinarySvm::train: non-finite feature values");
  const detail::SvmNodes nodes(x);
  std::vector<int> all(static_cast<std::size_t>(x.rows()));
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  detail::SvmModelPtr m = detail::trainSubset(nodes, positive, all, options);
  if (!m) throw DataError("BinarySvm::train: needs both positive and negative samples");
  return fromLibsvm(m.get(), x, nullptr, options);
}

BinarySvm BinarySvm::train(const RbfKernelCache& kernels, const std::vector<int>& rows,
                           const std::vector<bool>& positive, const RbfSvmOptions& options) {
  options.validate();
  if (rows.size() != positive.size())
    throw DataError("BinarySvm::train: " + std::to_string(rows.size()) + " rows but " +
                    std::to_string(positive.size()) + " labels");
  for (int r : rows)
    if (r < 0 || r >= kernels.rows())
      throw DataError("BinarySvm::train: row " + std::to_string(r) + " outside the " +
                      std::to_string(kernels.rows()) + " cached samples");
  const auto K = kernels.impl().kernel(options.gamma);
  detail::SvmModelPtr m = detail::trainPrecomputed(*K, rows, positive, options);
  if (!m) throw DataError("BinarySvm::train: needs both positive and negative samples");
  return fromLibsvm(m.get(), kernels.samples(), &rows, options);
}

double BinarySvm::decision(const float* x) const {
  if (sv_.rows() == 0) return -rho_;
  const Eigen::Map<const Eigen::RowVectorXf> v(x, sv_.cols());
  const Eigen::VectorXf d2 = (sv_.rowwise() - v).rowwise().squaredNorm();
  double f = 0;
  for (Eigen::Index i = 0; i < d2.size(); ++i)
    f += coef_[static_cast<std::size_t>(i)] * std::exp(-gamma_ * static_cast<double>(d2[i]));
  return f - rho_;
}

std::vector<double> BinarySvm::decision(const FeatureMatrix& x) const {
  if (x.cols() != sv_.cols() && sv_.rows() > 0)
    throw DataError("BinarySvm: " + std::to_string(x.cols()) + "-dimensional input, model has " +
                    std::to_string(sv_.cols()));
  std::vector<double> out(static_cast<std::size_t>(x.rows()));
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    out[static_cast<std::size_t>(i)] = decision(x.row(i).data());
  return out;
}

double BinarySvm::probabilityOfDecision(double f) const {
  if (!hasProbability()) throw DataError("BinarySvm: trained without probability estimates");
  // libsvm's sigmoid_predict, written in the numerically stable form.
  const double fApB = f * *prob_a_ + *prob_b_;
  return fApB >= 0 ? std::exp(-fApB) / (1.0 + std::exp(-fApB)) : 1.0 / (1.0 + std::exp(fApB));
}

double BinarySvm::probability(const float* x) const { return probabilityOfDecision(decision(x)); }

double BinarySvm::libsvmDecision(const float* x) const {
  svm_model m{};
  m.param.svm_type = C_SVC;
  m.param.kernel_type = RBF;
  m.param.gamma = gamma_;
  m.nr_class = 2;
  m.l = supportVectorCount();
  FeatureMatrix one = Eigen::Map<const Eigen::RowVectorXf>(x, sv_.cols());
  const detail::SvmNodes sv_nodes(sv_), x_nodes(one);
  std::vector<svm_node*> svp(static_cast<std::size_t>(m.l));
  for (int i = 0; i < m.l; ++i) svp[static_cast<std::size_t>(i)] = sv_nodes.row(i);
  std::vector<double> coef = coef_;
  double* coefp = coef.data();
  double rho = rho_;
  int label[2] = {1, -1};
  int nsv[2] = {m.l, 0};
  m.SV = svp.data();
  m.sv_coef = &coefp;
  m.rho = &rho;
  m.label = label;
  m.nSV = nsv;
  double dec = 0;
  svm_predict_values(&m, x_nodes.row(0), &dec);
  return dec;
}

void BinarySvm::save(ArchiveWriter& w) const {
  w.tag("binary_svm");
  w.f64(c_);
  w.f64(gamma_);
  w.f64(rho_);
  w.u64(static_cast<std::uint64_t>(sv_.rows()));
  w.u64(static_cast<std::uint64_t>(sv_.cols()));
  w.floats(sv_.data(), static_cast<std::size_t>(sv_.size()));
  w.doubles(coef_);
  w.ints(sv_index_);
  w.u32(hasProbability() ? 1 : 0);
  if (hasProbability()) {
    w.f64(*prob_a_);
    w.f64(*prob_b_);
  }
}

BinarySvm BinarySvm::load(ArchiveReader& r) {
  r.expect("binary_svm");
  BinarySvm s;
  s.c_ = r.f64();
  s.gamma_ = r.f64();
  s.rho_ = r.f64();
  const auto rows = r.u64(), cols = r.u64();
  const std::vector<float> sv = r.floats();
  if (sv.size() != rows * cols) r.fail("binary_svm: support-vector block has the wrong size");
  s.sv_ = Eigen::Map<const FeatureMatrix>(sv.data(), static_cast<Eigen::Index>(rows),
                                          static_cast<Eigen::Index>(cols));
  s.coef_ = r.doubles();
  s.sv_index_ = r.ints();
  if (s.coef_.size() != rows || s.sv_index_.size() != rows)
    r.fail("binary_svm: coefficient count differs from support-vector count");
  if (r.u32() == 1) {
    s.prob_a_ = r.f64();
    s.prob_b_ = r.f64();
  }
  return s;
}

namespace {

std::vector<int> makeFolds(const std::vector<bool>& positive, const std::vector<int>& groups, int k,
                           std::uint64_t seed) {
  std::vector<int> labels(positive.size());
  for (std::size_t i = 0; i < positive.size(); ++i) labels[i] = positive[i] ? 1 : 0;
  if (groups.empty()) return stratifiedKFold(labels, k, seed);
  if (groups.size() != positive.size())
    throw DataError("grid search: " + std::to_string(groups.size()) + " group ids for " +
                    std::to_string(positive.size()) + " samples");
  return stratifiedGroupKFold(labels, groups, k, seed);
}

//! Held-out decision values; NaN where no SVM could be trained for the sample's fold.
std::vector<double> heldOut(const detail::SvmNodes& nodes, const std::vector<bool>& positive,
                            const std::vector<int>& folds, int k, const RbfSvmOptions& o) {
  std::vector<double> out(positive.size(), std::nan(""));
  for (int f = 0; f < k; ++f) {
    const std::vector<int> test = foldMembers(folds, f, true);
    if (test.empty()) continue;
    const auto m = detail::trainSubset(nodes, positive, foldMembers(folds, f, false), o);
    if (!m) continue;
    for (int i : test)
      out[static_cast<std::size_t>(i)] = detail::orientedDecision(m.get(), nodes.row(i));
  }
  return out;
}

//! heldOut on a precomputed kernel: the held-out values come from the cached K(i, sv).
std::vector<double> heldOutPrecomputed(const detail::PrecomputedKernel& K,
                                       const std::vector<bool>& positive,
                                       const std::vector<int>& folds, int k,
                                       const RbfSvmOptions& o) {
  std::vector<double> out(positive.size(), std::nan(""));
  for (int f = 0; f < k; ++f) {
    const std::vector<int> test = foldMembers(folds, f, true);
    if (test.empty()) continue;
    const std::vector<int> train = foldMembers(folds, f, false);
    const auto m = detail::trainPrecomputed(K, train, selectElements(positive, train), o);
    if (!m) continue;
    const double sign = m->label[0] == 1 ? 1.0 : -1.0;
    for (int i : test) {
      double v = -m->rho[0];
      for (int s = 0; s < m->l; ++s)
        v += m->sv_coef[0][s] * K.k(i, train[static_cast<std::size_t>(m->sv_indices[s] - 1)]);
      out[static_cast<std::size_t>(i)] = sign * v;
    }
  }
  return out;
}

void score(const std::vector<double>& dec, const std::vector<bool>& positive, GridPoint& p) {
  double tp = 0, pos = 0, tn = 0, neg = 0;
  std::vector<double> s;
  std::vector<bool> t;
  for (std::size_t i = 0; i < dec.size(); ++i) {
    if (std::isnan(dec[i])) continue;
    s.push_back(dec[i]);
    t.push_back(positive[i]);
    if (positive[i]) {
      ++pos;
      tp += dec[i] > 0 ? 1 : 0;
    } else {
      ++neg;
      tn += dec[i] <= 0 ? 1 : 0;
    }
  }
  p.balanced_accuracy = (pos > 0 && neg > 0) ? 0.5 * (tp / pos + tn / neg) : 0.0;
  p.auc = (pos > 0 && neg > 0) ? rocCurve(s, t).auc : 0.0;
}

bool better(const GridPoint& a, const GridPoint& b) {
  const double tol = 1e-12;
  if (a.balanced_accuracy > b.balanced_accuracy + tol) return true;
  if (a.balanced_accuracy < b.balanced_accuracy - tol) return false;
  if (a.auc > b.auc + tol) return true;
  if (a.auc < b.auc - tol) return false;
  if (a.log2c != b.log2c) return a.log2c < b.log2c;
  return a.log2g < b.log2g;
}

std::vector<double> range(double lo, double hi, double step) {
  std::vector<double> v;
  for (int i = 0;; ++i) {
    const double x = lo + i * step;
    if (x > hi + 1e-9) break;
    v.push_back(x);
  }
  return v;
}

}  // namespace

GridSearchResult gridSearchRbf(const FeatureMatrix& x, const std::vector<bool>& positive,
                               const std::vector<int>& groups, const GridSearchOptions& options) {
  options.validate();
  if (static_cast<std::size_t>(x.rows()) != positive.size())
    throw DataError("grid search: " + std::to_string(x.rows()) + " samples but " +
                    std::to_string(positive.size()) + " labels");
  if (!x.allFinite()) throw DataError("grid search: non-finite feature values");
  const RbfKernelCache kernels(x);
  return gridSearchRbf(kernels, positive, groups, options);
}

GridSearchResult gridSearchRbf(const RbfKernelCache& kernels, const std::vector<bool>& positive,
                               const std::vector<int>& groups, const GridSearchOptions& options) {
  options.validate();
  if (static_cast<std::size_t>(kernels.rows()) != positive.size())
    throw DataError("grid search: " + std::to_string(kernels.rows()) + " samples but " +
                    std::to_string(positive.size()) + " labels");
  const std::size_t npos =
      static_cast<std::size_t>(std::count(positive.begin(), positive.end(), true));
  if (npos == 0 || npos == positive.size())
    throw DataError("grid search: needs both positive and negative samples");
  const std::vector<int> folds = makeFolds(positive, groups, options.folds, options.seed);

  GridSearchResult result;
  std::vector<std::vector<double>> decisions;
  auto evaluate = [&](const std::vector<std::pair<double, double>>& grid) {
    const std::size_t base = result.evaluated.size();
    result.evaluated.resize(base + grid.size());
    decisions.resize(base + grid.size());
    const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic) num_threads(threads) if (!omp_in_parallel())
    for (std::size_t g = 0; g < grid.size(); ++g) {
      RbfSvmOptions o = options.svm;
      o.C = std::exp2(grid[g].first);
      o.gamma = std::exp2(grid[g].second);
      GridPoint p;
      p.log2c = grid[g].first;
      p.log2g = grid[g].second;
      std::vector<double> dec =
          heldOutPrecomputed(*kernels.impl().kernel(o.gamma), positive, folds, options.folds, o);
      score(dec, positive, p);
      result.evaluated[base + g] = p;
      decisions[base + g] = std::move(dec);
    }
  };

  std::vector<std::pair<double, double>> coarse;
  for (double c : range(options.log2c_min, options.log2c_max, options.log2c_step))
    for (double g : range(options.log2g_min, options.log2g_max, options.log2g_step))
      coarse.push_back({c, g});
  evaluate(coarse);
  auto bestIndex = [&] {
    std::size_t b = 0;
    for (std::size_t i = 1; i < result.evaluated.size(); ++i)
      if (better(result.evaluated[i], result.evaluated[b])) b = i;
    return b;
  };
  if (options.fine && options.fine_radius > 0) {
    const GridPoint c = result.evaluated[bestIndex()];
    std::vector<std::pair<double, double>> fine;
    for (double dc : range(-options.fine_radius, options.fine_radius, options.fine_step))
      for (double dg : range(-options.fine_radius, options.fine_radius, options.fine_step)) {
        if (std::abs(dc) < 1e-9 && std::abs(dg) < 1e-9) continue;
        fine.push_back({c.log2c + dc, c.log2g + dg});
      }
    evaluate(fine);
  }
  const std::size_t b = bestIndex();
  result.best = result.evaluated[b];
  result.C = std::exp2(result.best.log2c);
  result.gamma = std::exp2(result.best.log2g);
  result.heldout_decision = std::move(decisions[b]);
  for (double& d : result.heldout_decision)
    if (std::isnan(d)) d = 0.0;
  return result;
}

std::vector<double> crossValidatedDecision(const FeatureMatrix& x,
                                           const std::vector<bool>& positive,
                                           const std::vector<int>& groups,
                                           const RbfSvmOptions& options, int folds,
                                           std::uint64_t seed) {
  options.validate();
  requireField(folds >= 2, "crossValidatedDecision.folds", folds, "must be >= 2");
  if (static_cast<std::size_t>(x.rows()) != positive.size())
    throw DataError("cross-validation: sample and label counts differ");
  const detail::SvmNodes nodes(x);
  const std::vector<int> f = makeFolds(positive, groups, folds, seed);
  std::vector<double> dec = heldOut(nodes, positive, f, folds, options);
  for (double& d : dec)
    if (std::isnan(d)) d = 0.0;
  return dec;
}

}  // namespace mop::learn
