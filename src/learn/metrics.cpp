#include "mop/learn/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"

namespace mop::learn {

ConfusionMatrix::ConfusionMatrix(int classes) {
  requireField(classes >= 0, "ConfusionMatrix.classes", classes, "must be >= 0");
  counts_ = Eigen::MatrixXd::Zero(classes, classes);
}

void ConfusionMatrix::add(int truth, int predicted, double weight) {
  if (truth < 0 || truth >= classes() || predicted < 0 || predicted >= classes())
    throw InvalidArgument("ConfusionMatrix::add: class index out of range (truth " +
                          std::to_string(truth) + ", predicted " + std::to_string(predicted) +
                          ", " + std::to_string(classes()) + " classes)");
  counts_(truth, predicted) += weight;
}

void ConfusionMatrix::merge(const ConfusionMatrix& other) {
  if (other.classes() != classes())
    throw InvalidArgument("ConfusionMatrix::merge: different class counts");
  counts_ += other.counts_;
}

double ConfusionMatrix::support(int truth) const { return counts_.row(truth).sum(); }
double ConfusionMatrix::total() const { return counts_.sum(); }

std::vector<double> ConfusionMatrix::perClassAccuracy() const {
  std::vector<double> r(static_cast<std::size_t>(classes()));
  for (int c = 0; c < classes(); ++c) {
    const double s = support(c);
    r[static_cast<std::size_t>(c)] = s > 0 ? counts_(c, c) / s : std::nan("");
  }
  return r;
}

double ConfusionMatrix::normalizedAccuracy() const {
  double sum = 0;
  int n = 0;
  for (double a : perClassAccuracy())
    if (!std::isnan(a)) {
      sum += a;
      ++n;
    }
  return n > 0 ? sum / n : std::nan("");
}

double ConfusionMatrix::overallAccuracy() const {
  const double t = total();
  return t > 0 ? counts_.trace() / t : std::nan("");
}

Eigen::MatrixXd ConfusionMatrix::rowNormalized() const {
  Eigen::MatrixXd r = counts_;
  for (int c = 0; c < classes(); ++c) {
    const double s = support(c);
    if (s > 0) r.row(c) /= s;
  }
  return r;
}

Json ConfusionMatrix::toJson(const std::vector<std::string>& names) const {
  if (static_cast<int>(names.size()) != classes())
    throw InvalidArgument("ConfusionMatrix::toJson: " + std::to_string(names.size()) +
                          " names for " + std::to_string(classes()) + " classes");
  Json j;
  j["classes"] = names;
  Json rows = Json::array();
  for (int i = 0; i < classes(); ++i) {
    Json row = Json::array();
    for (int k = 0; k < classes(); ++k) row.push_back(counts_(i, k));
    rows.push_back(row);
  }
  j["counts"] = rows;
  Json acc = Json::object();
  const auto pc = perClassAccuracy();
  for (int i = 0; i < classes(); ++i)
    acc[names[static_cast<std::size_t>(i)]] = std::isnan(pc[static_cast<std::size_t>(i)])
                                                  ? Json(nullptr)
                                                  : Json(pc[static_cast<std::size_t>(i)]);
  j["per_class_accuracy"] = acc;
  const double na = normalizedAccuracy();
  j["normalized_accuracy"] = std::isnan(na) ? Json(nullptr) : Json(na);
  return j;
}

ConfusionMatrix ConfusionMatrix::fromJson(const Json& j, const std::vector<std::string>& names,
                                          const std::string& where) {
  const auto classes = requireJson<std::vector<std::string>>(j, "classes", where);
  if (classes != names)
    throw IoError(where,
                  "field 'classes': " + Json(classes).dump() + ", expected " + Json(names).dump());
  const auto n = static_cast<Eigen::Index>(names.size());
  if (!j.contains("counts") || !j.at("counts").is_array() ||
      static_cast<Eigen::Index>(j.at("counts").size()) != n)
    throw IoError(where, "field 'counts': expected " + std::to_string(n) + " rows");
  ConfusionMatrix cm(static_cast<int>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    const Json& row = j.at("counts")[static_cast<std::size_t>(i)];
    const std::string w = where + ".counts[" + std::to_string(i) + "]";
    if (!row.is_array() || static_cast<Eigen::Index>(row.size()) != n)
      throw IoError(w, "expected " + std::to_string(n) + " counts");
    for (Eigen::Index k = 0; k < n; ++k) {
      const Json& v = row[static_cast<std::size_t>(k)];
      if (!v.is_number() || !(v.get<double>() >= 0))
        throw IoError(w, "expected non-negative counts, got " + v.dump());
      cm.counts_(i, k) = v.get<double>();
    }
  }
  if (!j.contains("per_class_accuracy") || !j.at("per_class_accuracy").is_object())
    throw IoError(where, "field 'per_class_accuracy': expected an object");
  const auto pc = cm.perClassAccuracy();
  for (std::size_t c = 0; c < names.size(); ++c)
    requireDerivedNumber(j.at("per_class_accuracy"), names[c], pc[c],
                         where + ".per_class_accuracy");
  requireDerivedNumber(j, "normalized_accuracy", cm.normalizedAccuracy(), where);
  return cm;
}

std::string ConfusionMatrix::toCsv(const std::vector<std::string>& names) const {
  std::ostringstream s;
  s << "true\\predicted";
  for (const auto& n : names) s << "," << n;
  s << "\n";
  for (int i = 0; i < classes(); ++i) {
    s << names[static_cast<std::size_t>(i)];
    for (int k = 0; k < classes(); ++k) s << "," << counts_(i, k);
    s << "\n";
  }
  return s.str();
}

double equalErrorRate(const std::vector<RocPoint>& pts) {
  if (pts.empty()) return std::nan("");
  // d = FNR − FPR falls from 1 at (0,0) to −1 at (1,1); interpolate where it crosses 0.
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const double d0 = (1.0 - pts[i].tpr) - pts[i].fpr;
    const double d1 = (1.0 - pts[i + 1].tpr) - pts[i + 1].fpr;
    if (d0 >= 0 && d1 <= 0) {
      const double t = (d0 - d1) > 0 ? d0 / (d0 - d1) : 0.0;
      return pts[i].fpr + t * (pts[i + 1].fpr - pts[i].fpr);
    }
  }
  return std::nan("");
}

RocCurve rocCurve(const std::vector<double>& scores, const std::vector<bool>& positive) {
  if (scores.size() != positive.size())
    throw DataError("rocCurve: " + std::to_string(scores.size()) + " scores for " +
                    std::to_string(positive.size()) + " labels");
  double P = 0, N = 0;
  for (std::size_t i = 0; i < scores.size(); ++i) {
    if (!std::isfinite(scores[i])) throw DataError("rocCurve: non-finite score");
    (positive[i] ? P : N) += 1;
  }
  if (P == 0 || N == 0) throw DataError("rocCurve: needs both positive and negative samples");
  std::vector<std::size_t> order(scores.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return scores[a] > scores[b]; });
  RocCurve roc;
  roc.points.push_back({std::numeric_limits<double>::infinity(), 0.0, 0.0});
  double tp = 0, fp = 0;
  for (std::size_t i = 0; i < order.size();) {
    const double s = scores[order[i]];
    // all samples with the same score enter together (one threshold)
    while (i < order.size() && scores[order[i]] == s) {
      (positive[order[i]] ? tp : fp) += 1;
      ++i;
    }
    roc.points.push_back({s, fp / N, tp / P});
  }
  for (std::size_t i = 1; i < roc.points.size(); ++i)
    roc.auc += (roc.points[i].fpr - roc.points[i - 1].fpr) * 0.5 *
               (roc.points[i].tpr + roc.points[i - 1].tpr);
  roc.eer = equalErrorRate(roc.points);
  return roc;
}

RocCurve pooledOneVsRestRoc(const Eigen::MatrixXd& scores, const std::vector<int>& labels) {
  if (static_cast<std::size_t>(scores.rows()) != labels.size())
    throw DataError("pooledOneVsRestRoc: score rows and labels differ in number");
  std::vector<double> s;
  std::vector<bool> t;
  s.reserve(static_cast<std::size_t>(scores.size()));
  t.reserve(static_cast<std::size_t>(scores.size()));
  for (Eigen::Index i = 0; i < scores.rows(); ++i)
    for (Eigen::Index c = 0; c < scores.cols(); ++c) {
      s.push_back(scores(i, c));
      t.push_back(labels[static_cast<std::size_t>(i)] == c);
    }
  return rocCurve(s, t);
}

Json RocCurve::toJson() const {
  Json j;
  Json fpr = Json::array(), tpr = Json::array();
  for (const auto& p : points) {
    fpr.push_back(p.fpr);
    tpr.push_back(p.tpr);
  }
  j["fpr"] = fpr;
  j["tpr"] = tpr;
  j["auc"] = auc;
  j["eer"] = std::isnan(eer) ? Json(nullptr) : Json(eer);
  return j;
}

RocCurve RocCurve::fromJson(const Json& j, const std::string& where) {
  const auto fpr = requireJson<std::vector<double>>(j, "fpr", where);
  const auto tpr = requireJson<std::vector<double>>(j, "tpr", where);
  if (fpr.size() != tpr.size() || fpr.empty())
    throw IoError(where, "fpr and tpr must be non-empty and of equal length (" +
                             std::to_string(fpr.size()) + " vs " + std::to_string(tpr.size()) +
                             ")");
  RocCurve roc;
  for (std::size_t i = 0; i < fpr.size(); ++i) {
    if (!(fpr[i] >= 0 && fpr[i] <= 1 && tpr[i] >= 0 && tpr[i] <= 1))
      throw IoError(where, "ROC point " + std::to_string(i) + " outside [0, 1]");
    roc.points.push_back({std::nan(""), fpr[i], tpr[i]});
  }
  roc.auc = requireNumberOrNull(j, "auc", where);
  roc.eer = requireNumberOrNull(j, "eer", where);
  return roc;
}

std::string RocCurve::toCsv() const {
  std::ostringstream s;
  s.precision(10);
  s << "threshold,fpr,tpr\n";
  for (const auto& p : points) s << p.threshold << "," << p.fpr << "," << p.tpr << "\n";
  return s.str();
}

MeanStd meanStd(const std::vector<double>& v) {
  MeanStd r;
  r.n = static_cast<int>(v.size());
  if (v.empty()) {
    r.mean = std::nan("");
    return r;
  }
  r.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  if (v.size() > 1) {
    double ss = 0;
    for (double x : v) ss += (x - r.mean) * (x - r.mean);
    r.std = std::sqrt(ss / static_cast<double>(v.size() - 1));
  }
  return r;
}

Mmd maximumMeanDiscrepancy(const Eigen::MatrixXf& a, const Eigen::MatrixXf& b, int max_rows) {
  if (a.rows() < 2 || b.rows() < 2 || a.cols() != b.cols() || a.cols() == 0)
    throw InvalidArgument("maximumMeanDiscrepancy: needs >= 2 rows each and the same columns");
  const auto pick = [&](const Eigen::MatrixXf& m) {
    const Eigen::Index n = std::min<Eigen::Index>(m.rows(), std::max(2, max_rows));
    Eigen::MatrixXd out(n, m.cols());
    for (Eigen::Index i = 0; i < n; ++i) out.row(i) = m.row(i * m.rows() / n).cast<double>();
    return out;
  };
  const Eigen::MatrixXd x = pick(a), y = pick(b);
  const Eigen::Index nx = x.rows(), ny = y.rows();
  const auto sq = [](const Eigen::MatrixXd& p, Eigen::Index i, const Eigen::MatrixXd& q,
                     Eigen::Index j) { return (p.row(i) - q.row(j)).squaredNorm(); };
  std::vector<double> d;
  d.reserve(static_cast<std::size_t>((nx + ny) * (nx + ny - 1) / 2));
  Eigen::MatrixXd pooled(nx + ny, x.cols());
  pooled << x, y;
  for (Eigen::Index i = 0; i < pooled.rows(); ++i)
    for (Eigen::Index j = i + 1; j < pooled.rows(); ++j)
      d.push_back(std::sqrt(sq(pooled, i, pooled, j)));
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  Mmd r;
  r.sigma = std::max(1e-12, d[d.size() / 2]);
  r.rows_a = static_cast<int>(nx);
  r.rows_b = static_cast<int>(ny);
  const double g = 1.0 / (2 * r.sigma * r.sigma);
  double kxx = 0, kyy = 0, kxy = 0;
  for (Eigen::Index i = 0; i < nx; ++i)
    for (Eigen::Index j = 0; j < nx; ++j)
      if (i != j) kxx += std::exp(-g * sq(x, i, x, j));
  for (Eigen::Index i = 0; i < ny; ++i)
    for (Eigen::Index j = 0; j < ny; ++j)
      if (i != j) kyy += std::exp(-g * sq(y, i, y, j));
  for (Eigen::Index i = 0; i < nx; ++i)
    for (Eigen::Index j = 0; j < ny; ++j) kxy += std::exp(-g * sq(x, i, y, j));
  r.mmd2 = kxx / static_cast<double>(nx * (nx - 1)) + kyy / static_cast<double>(ny * (ny - 1)) -
           2 * kxy / static_cast<double>(nx * ny);
  return r;
}

}  // namespace mop::learn
