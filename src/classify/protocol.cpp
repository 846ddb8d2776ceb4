#include "mop/classify/protocol.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <map>

#include "mop/classify/peers.hpp"
#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/core/rng.hpp"

namespace mop::classify {

namespace {
//! FNV-1a: a hash of a name that is the same on every platform (seeds per class).
std::uint64_t nameHash(const std::string& s) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}
}  // namespace

// ----------------------------------------------------------------------------- FeatureTable

void FeatureTable::validate() const {
  if (columns.empty()) throw DataError(source + ": no descriptors");
  for (const auto& v : views) {
    const std::string where =
        source + ": view " + v.category + "/" + v.instance + "/" + std::to_string(v.view);
    if (v.global.size() != columns.size() || v.local.size() != columns.size() ||
        v.failed.size() != columns.size())
      throw DataError(where + ": descriptor count differs from the table's " +
                      std::to_string(columns.size()));
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (v.failed[c]) continue;
      const auto& col = columns[c];
      if (col.bow) {
        if (!v.local[c].empty() && (v.local[c].type() != CV_32F || v.local[c].cols != col.dim))
          throw DataError(where + ": local '" + col.name + "' descriptors are not n × " +
                          std::to_string(col.dim) + " floats");
        if (!v.local[c].empty() && !cv::checkRange(v.local[c]))
          throw DataError(where + ": local '" + col.name + "' descriptors not finite");
      } else {
        if (static_cast<int>(v.global[c].size()) != col.dim)
          throw DataError(where + ": '" + col.name + "' has " + std::to_string(v.global[c].size()) +
                          " values, the table declares " + std::to_string(col.dim));
        for (float x : v.global[c])
          if (!std::isfinite(x))
            throw DataError(where + ": '" + col.name + "' has non-finite values");
      }
    }
  }
}

int FeatureTable::columnIndex(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i].name == name) return static_cast<int>(i);
  return -1;
}

// ----------------------------------------------------------------------------------- splits

ClassMapping ClassMapping::thesisMpiIpa() {
  ClassMapping m;
  m.exclude = {"perforators", "phones"};
  m.merge = {{"forks", "silverware"}, {"knives", "silverware"}, {"spoons", "silverware"}};
  return m;
}

std::string ClassMapping::apply(const std::string& category) const {
  if (exclude.count(category)) return {};
  const auto it = merge.find(category);
  return it == merge.end() ? category : it->second;
}

void SplitOptions::validate() const {
  requireField(train_objects >= 1, "SplitOptions.train_objects", train_objects, "must be >= 1");
  requireField(min_test_objects >= 1, "SplitOptions.min_test_objects", min_test_objects,
               "must be >= 1 (at least one object is always tested)");
  requireField(train_views >= 0, "SplitOptions.train_views", train_views, "must be >= 0");
  requireField(min_objects >= 0, "SplitOptions.min_objects", min_objects, "must be >= 0");
}

ProtocolOptions withModelOptions(ProtocolOptions po, const TrainModelOptions& m) {
  po.seed = m.seed;
  po.vocabulary.words = m.words;
  po.fusion.bags = m.mlp_bags;
  po.fusion.bag_fraction = m.mlp_bag_fraction;
  if (m.thesis_classes) po.mapping = ClassMapping::thesisMpiIpa();
  if (m.quick) {
    po.bank = SvmBankOptions::quick();
    po.fusion.candidates = {{4}, {8}};
    po.fusion.mlp.max_iterations = 200;
  }
  return po;
}

void ProtocolOptions::validate() const {
  split.validate();
  requireField(splits >= 1, "ProtocolOptions.splits", splits, "must be >= 1");
  bank.validate();
  fusion.validate();
  vocabulary.validate();
  peer_knn.validate();
}

Split makeSplit(const FeatureTable& table, const ClassMapping& mapping, const SplitOptions& options,
                std::uint64_t seed) {
  options.validate();
  Split s;
  const std::size_t V = table.views.size();
  s.view_label.assign(V, -1);
  s.view_object.assign(V, -1);
  // class → object key → views (sorted by view index later)
  std::map<std::string, std::map<std::string, std::vector<int>>> objects;
  for (std::size_t i = 0; i < V; ++i) {
    const auto& v = table.views[i];
    const std::string cls = mapping.apply(v.category);
    if (cls.empty()) continue;
    if (std::any_of(v.failed.begin(), v.failed.end(), [](bool f) { return f; })) {
      ++s.excluded_failed_views;
      continue;
    }
    objects[cls][v.category + "/" + v.instance].push_back(static_cast<int>(i));
  }
  std::map<std::string, int> object_id;
  for (auto& [cls, objs] : objects) {
    const int n = static_cast<int>(objs.size());
    const int n_train = std::min(options.train_objects, n - options.min_test_objects);
    if (n < options.min_objects) {
      s.excluded_classes.push_back(cls + ": " + std::to_string(n) + " objects, fewer than the " +
                                   std::to_string(options.min_objects) + " required");
      continue;
    }
    if (n_train < 1 || (n_train < options.train_objects && !options.allow_fewer)) {
      s.excluded_classes.push_back(
          cls + ": " + std::to_string(n) + " objects, needs at least " +
          std::to_string((options.allow_fewer ? 1 : options.train_objects) +
                         options.min_test_objects));
      continue;
    }
    const int label = static_cast<int>(s.class_names.size());
    s.class_names.push_back(cls);
    std::vector<std::string> keys;
    for (auto& [k, views] : objs) keys.push_back(k);
    Rng rng(deriveSeed(seed, nameHash(cls)));
    std::shuffle(keys.begin(), keys.end(), rng.engine());
    for (int o = 0; o < n; ++o) {
      const std::string& key = keys[static_cast<std::size_t>(o)];
      const bool train = o < n_train;
      (train ? s.train_objects : s.test_objects).insert(key);
      const int id = object_id.emplace(key, static_cast<int>(object_id.size())).first->second;
      std::vector<int> views = objs[key];
      std::sort(views.begin(), views.end(), [&](int a, int b) {
        return table.views[static_cast<std::size_t>(a)].view <
               table.views[static_cast<std::size_t>(b)].view;
      });
      // Alternate turntable steps: even positions train, odd positions test (one every 20°
      // each when the object has 36 views 10° apart).
      std::vector<int> side;
      for (std::size_t p = train ? 0 : 1; p < views.size(); p += 2) side.push_back(views[p]);
      if (train && options.train_views > 0 && options.train_views < static_cast<int>(side.size())) {
        std::vector<int> sub;
        const int m = static_cast<int>(side.size());
        for (int k = 0; k < options.train_views; ++k)
          sub.push_back(side[static_cast<std::size_t>(k * m / options.train_views)]);
        side = sub;
      }
      for (int v : side) {
        s.view_label[static_cast<std::size_t>(v)] = label;
        s.view_object[static_cast<std::size_t>(v)] = id;
        (train ? s.train_views : s.test_views).push_back(v);
      }
    }
  }
  if (s.class_names.size() < 2)
    throw DataError(table.source + ": fewer than 2 classes left for the split (" +
                    std::to_string(s.excluded_classes.size()) + " excluded for too few objects)");
  return s;
}

// ------------------------------------------------------------------------ bag of words etc.

std::vector<features::Vocabulary> buildVocabularies(const FeatureTable& table,
                                                    const std::vector<int>& train_views,
                                                    const features::VocabularyOptions& options) {
  std::vector<features::Vocabulary> vocab(table.columns.size());
  std::vector<std::size_t> bow;
  for (std::size_t c = 0; c < table.columns.size(); ++c)
    if (table.columns[c].bow) bow.push_back(c);
  // One vocabulary per thread: cv::kmeans runs on one core and draws from the calling thread's
  // cv::theRNG(), which Vocabulary::build seeds, so the result does not depend on the threads.
  std::vector<std::exception_ptr> errors(bow.size());
  const int n = static_cast<int>(bow.size());
  const int threads = std::max(1, std::min(n, omp_get_max_threads()));
#pragma omp parallel for schedule(dynamic) num_threads(threads)
  for (int i = 0; i < n; ++i) {
    const std::size_t c = bow[static_cast<std::size_t>(i)];
    try {
      std::vector<cv::Mat> sets;
      for (int v : train_views) sets.push_back(table.views[static_cast<std::size_t>(v)].local[c]);
      vocab[c] = features::Vocabulary::build(sets, options, table.columns[c].name,
                                             table.columns[c].options);
    } catch (...) {
      errors[static_cast<std::size_t>(i)] = std::current_exception();
    }
  }
  for (const auto& e : errors)  // the first failing column, as the serial loop would report it
    if (e) std::rethrow_exception(e);
  return vocab;
}

std::vector<FeatureMatrix> descriptorMatrices(const FeatureTable& table,
                                              const std::vector<int>& views,
                                              const std::vector<features::Vocabulary>& vocab) {
  std::vector<FeatureMatrix> out(table.columns.size());
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    const bool bow = table.columns[c].bow;
    if (bow && (c >= vocab.size() || vocab[c].empty()))
      throw DataError("descriptor '" + table.columns[c].name + "': no vocabulary");
    const int dim = bow ? vocab[c].size() : table.columns[c].dim;
    out[c].resize(static_cast<Eigen::Index>(views.size()), dim);
    for (std::size_t i = 0; i < views.size(); ++i) {
      const auto& v = table.views[static_cast<std::size_t>(views[i])];
      const std::vector<float> h = bow ? vocab[c].histogram(v.local[c]) : v.global[c];
      for (int j = 0; j < dim; ++j)
        out[c](static_cast<Eigen::Index>(i), j) = h[static_cast<std::size_t>(j)];
    }
  }
  return out;
}

// -------------------------------------------------------------------------------- one split

std::map<std::string, std::string> setTableDescriptors(
    TrainingSet& ts, const FeatureTable& table, const std::vector<int>& views,
    const std::vector<features::Vocabulary>& vocabularies) {
  std::map<std::string, std::string> modality;
  ts.descriptor_names.clear();
  for (const auto& c : table.columns) {
    ts.descriptor_names.push_back(c.name);
    modality[c.name] = c.modality;
  }
  ts.features = descriptorMatrices(table, views, vocabularies);
  return modality;
}

TrainingSet splitTrainingSet(const FeatureTable& table, const Split& split,
                             const std::vector<features::Vocabulary>& vocabularies,
                             std::map<std::string, std::string>* modality) {
  TrainingSet ts;
  ts.class_names = split.class_names;
  auto m = setTableDescriptors(ts, table, split.train_views, vocabularies);
  if (modality) *modality = std::move(m);
  for (int v : split.train_views) {
    ts.labels.push_back(split.view_label[static_cast<std::size_t>(v)]);
    ts.groups.push_back(split.view_object[static_cast<std::size_t>(v)]);
  }
  return ts;
}

SplitResult runSplit(const FeatureTable& table, const Split& split, const ProtocolOptions& options,
                     std::uint64_t seed, Progress* progress) {
  options.validate();
  const auto t0 = std::chrono::steady_clock::now();
  features::VocabularyOptions vo = options.vocabulary;
  vo.seed = deriveSeed(seed, 77);
  const auto vocab = buildVocabularies(table, split.train_views, vo);
  std::map<std::string, std::string> modality;
  const TrainingSet ts = splitTrainingSet(table, split, vocab, &modality);
  SvmBankOptions bo = options.bank;
  bo.seed = deriveSeed(seed, 1);
  FusionOptions fo = options.fusion;
  fo.seed = deriveSeed(seed, 2);
  const CompositeClassifier cc = CompositeClassifier::train(ts, modality, {}, bo, fo, progress);
  SplitResult r;
  r.split = split;
  r.train_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const std::vector<FeatureMatrix> test = descriptorMatrices(table, split.test_views, vocab);
  const int n = static_cast<int>(split.class_names.size());
  for (const auto& c : table.columns) r.descriptor.emplace(c.name, learn::ConfusionMatrix(n));
  for (const auto& [m, f] : cc.modes()) {
    r.mode.emplace(m, learn::ConfusionMatrix(n));
    r.mode_scores[m] = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(split.test_views.size()), n);
  }
  for (std::size_t i = 0; i < split.test_views.size(); ++i) {
    const int truth = split.view_label[static_cast<std::size_t>(split.test_views[i])];
    r.test_labels.push_back(truth);
    std::vector<const float*> raw;
    for (const auto& m : test) raw.push_back(m.row(static_cast<Eigen::Index>(i)).data());
    const auto svm = cc.bankDecisions(raw);
    for (std::size_t k = 0; k < table.columns.size(); ++k) {
      // Single descriptor (Fig. 17): the class whose SVM answers most strongly.
      const auto& dk = svm.full[k];
      const int pred = static_cast<int>(std::max_element(dk.begin(), dk.end()) - dk.begin());
      r.descriptor.at(table.columns[k].name).add(truth, pred);
    }
    for (const auto& [m, f] : cc.modes()) {
      const Prediction p = cc.fuse(m, svm);
      r.mode.at(m).add(truth, p.label);
      for (int c = 0; c < n; ++c)
        r.mode_scores[m](static_cast<Eigen::Index>(i), c) = p.scores[static_cast<std::size_t>(c)];
    }
  }
  return r;
}

// ------------------------------------------------------------------------------- aggregate

namespace {

//! Per-split accuracies of named confusion matrices, collected into mean ± std.
struct AccuracyCollector {
  std::map<std::string, std::vector<double>> overall;
  std::map<std::string, std::map<std::string, std::vector<double>>> per_class;
  std::map<std::string, learn::ConfusionMatrix> pooled;

  void add(const std::map<std::string, learn::ConfusionMatrix>& cms,
           const std::vector<std::string>& class_names) {
    for (const auto& [name, cm] : cms) {
      overall[name].push_back(cm.normalizedAccuracy());
      const auto pc = cm.perClassAccuracy();
      for (std::size_t c = 0; c < pc.size(); ++c)
        if (!std::isnan(pc[c])) per_class[name][class_names[c]].push_back(pc[c]);
      auto it = pooled.find(name);
      if (it == pooled.end())
        pooled.emplace(name, cm);
      else
        it->second.merge(cm);
    }
  }
  void finish(std::map<std::string, learn::MeanStd>& acc,
              std::map<std::string, std::map<std::string, learn::MeanStd>>& pc,
              std::map<std::string, learn::ConfusionMatrix>* confusion) const {
    for (const auto& [n, v] : overall) acc[n] = learn::meanStd(v);
    for (const auto& [n, classes] : per_class)
      for (const auto& [c, v] : classes) pc[n][c] = learn::meanStd(v);
    if (confusion) *confusion = pooled;
  }
};

Json meanStdJson(const learn::MeanStd& m) {
  return {{"accuracy", m.mean}, {"std", m.std}, {"n", m.n}};
}

Json perClassJson(const std::map<std::string, learn::MeanStd>& pc) {
  Json j = Json::object();
  for (const auto& [c, m] : pc) j[c] = {{"accuracy", m.mean}, {"std", m.std}, {"n", m.n}};
  return j;
}

learn::MeanStd meanStdFromJson(const Json& j, const std::string& where) {
  learn::MeanStd m;
  m.mean = requireNumberOrNull(j, "accuracy", where);
  m.std = requireNumberOrNull(j, "std", where);
  m.n = requireJson<int>(j, "n", where);
  return m;
}

std::map<std::string, learn::MeanStd> perClassFromJson(const Json& j, const std::string& where) {
  if (!j.is_object()) throw IoError(where, "expected an object of classes");
  std::map<std::string, learn::MeanStd> pc;
  for (const auto& [c, v] : j.items()) {
    learn::MeanStd& m = pc[c];
    m.mean = requireNumberOrNull(v, "accuracy", where + "." + c);
    m.std = requireNumberOrNull(v, "std", where + "." + c);
    if (v.contains("n")) m.n = requireJson<int>(v, "n", where + "." + c);  // since 2026-12-25
  }
  return pc;
}

// obj[key]: name → mean ± std with an optional "per_class" (meanStdJson + perClassJson);
// `prefix` + key + "." + name names a malformed entry.
void namedFromJson(const Json& obj, const std::string& key, const std::string& prefix,
                   std::map<std::string, learn::MeanStd>& acc,
                   std::map<std::string, std::map<std::string, learn::MeanStd>>& pcs) {
  if (!obj.is_object() || !obj.contains(key) || !obj.at(key).is_object())
    throw IoError(prefix + key, "expected an object");
  for (const auto& [name, v] : obj.at(key).items()) {
    const std::string w = prefix + key + "." + name;
    acc[name] = meanStdFromJson(v, w);
    if (v.contains("per_class")) pcs[name] = perClassFromJson(v.at("per_class"), w + ".per_class");
  }
}

}  // namespace

ProtocolReport runProtocol(const FeatureTable& table, const ProtocolOptions& options,
                           Progress* progress, const FeatureTable* peers) {
  options.validate();
  table.validate();
  if (peers) peers->validate();
  ProtocolReport rep;
  AccuracyCollector modes, descs, peer_acc;
  std::map<std::string, std::vector<Eigen::MatrixXd>> scores;
  std::vector<int> all_labels;
  double train_s = 0;
  for (int s = 0; s < options.splits; ++s) {
    const std::uint64_t seed = deriveSeed(options.seed, static_cast<std::uint64_t>(s));
    const Split split = makeSplit(table, options.mapping, options.split, seed);
    if (s == 0) {
      rep.class_names = split.class_names;
      rep.excluded_classes = split.excluded_classes;
      rep.excluded_failed_views = split.excluded_failed_views;
    } else if (split.class_names != rep.class_names) {
      throw DataError(table.source + ": splits disagree on the classes");
    }
    const SplitResult r = runSplit(table, split, options, seed, progress);
    train_s += r.train_seconds;
    modes.add(r.mode, rep.class_names);
    descs.add(r.descriptor, rep.class_names);
    for (const auto& [m, sc] : r.mode_scores) scores[m].push_back(sc);
    all_labels.insert(all_labels.end(), r.test_labels.begin(), r.test_labels.end());
    if (peers) {
      PeerOptions po;
      po.svm = options.bank;
      po.knn = options.peer_knn;
      peer_acc.add(runPeerSplit(table, *peers, split, po, seed).peer, rep.class_names);
    }
  }
  rep.splits = options.splits;
  rep.train_seconds_mean = train_s / options.splits;
  modes.finish(rep.mode_accuracy, rep.mode_per_class, &rep.mode_confusion);
  descs.finish(rep.descriptor_accuracy, rep.descriptor_per_class, &rep.descriptor_confusion);
  peer_acc.finish(rep.peer_accuracy, rep.peer_per_class, &rep.peer_confusion);
  for (auto& [m, list] : scores) {
    Eigen::Index rows = 0;
    for (const auto& sc : list) rows += sc.rows();
    Eigen::MatrixXd all(rows, static_cast<Eigen::Index>(rep.class_names.size()));
    Eigen::Index at = 0;
    for (const auto& sc : list) {
      all.middleRows(at, sc.rows()) = sc;
      at += sc.rows();
    }
    rep.mode_roc[m] = learn::pooledOneVsRestRoc(all, all_labels);
  }
  return rep;
}

Json ProtocolReport::toJson() const {
  Json j;
  Json modes = Json::object();
  for (const auto& [m, a] : mode_accuracy) {
    Json mj = meanStdJson(a);
    const auto roc = mode_roc.find(m);
    if (roc != mode_roc.end()) {
      mj["eer"] = roc->second.eer;
      mj["auc"] = roc->second.auc;
    }
    const auto pc = mode_per_class.find(m);
    if (pc != mode_per_class.end()) mj["per_class"] = perClassJson(pc->second);
    modes[m] = mj;
  }
  j["modes"] = modes;
  auto named = [](const std::map<std::string, learn::MeanStd>& acc,
                  const std::map<std::string, std::map<std::string, learn::MeanStd>>& pcs) {
    Json out = Json::object();
    for (const auto& [d, a] : acc) {
      Json dj = meanStdJson(a);
      const auto pc = pcs.find(d);
      if (pc != pcs.end()) dj["per_class"] = perClassJson(pc->second);
      out[d] = dj;
    }
    return out;
  };
  j["descriptors"] = named(descriptor_accuracy, descriptor_per_class);
  j["peers"] = named(peer_accuracy, peer_per_class);
  j["classes"] = class_names;
  j["splits"] = splits;
  j["excluded_classes"] = excluded_classes;
  j["excluded_failed_views"] = excluded_failed_views;
  j["train_seconds_per_split"] = train_seconds_mean;
  return j;
}

ProtocolReport ProtocolReport::fromJson(const Json& j, const std::string& where) {
  if (!j.is_object()) throw IoError(where, "expected a JSON object");
  ProtocolReport r;
  r.class_names = requireJson<std::vector<std::string>>(j, "classes", where);
  const std::string prefix = where + ": ";
  namedFromJson(j, "modes", prefix, r.mode_accuracy, r.mode_per_class);
  for (const auto& [m, v] : j.at("modes").items()) {
    if (!v.contains("eer") && !v.contains("auc")) continue;  // a mode without its ROC
    learn::RocCurve& roc = r.mode_roc[m];
    roc.eer = requireNumberOrNull(v, "eer", prefix + "modes." + m);
    roc.auc = requireNumberOrNull(v, "auc", prefix + "modes." + m);
  }
  namedFromJson(j, "descriptors", prefix, r.descriptor_accuracy, r.descriptor_per_class);
  namedFromJson(j, "peers", prefix, r.peer_accuracy, r.peer_per_class);
  r.splits = requireJson<int>(j, "splits", where);
  r.excluded_classes = requireJson<std::vector<std::string>>(j, "excluded_classes", where);
  r.excluded_failed_views = requireJson<int>(j, "excluded_failed_views", where);
  r.train_seconds_mean = requireJson<double>(j, "train_seconds_per_split", where);
  return r;
}

ProtocolConfusions ProtocolReport::confusions() const {
  return {class_names, mode_confusion, descriptor_confusion, peer_confusion};
}

namespace {
const char* const kConfusionKinds[] = {"modes", "descriptors", "peers"};
}  // namespace

Json ProtocolConfusions::toJson() const {
  Json j = Json::object();
  const std::map<std::string, learn::ConfusionMatrix>* kinds[] = {&modes, &descriptors, &peers};
  for (int k = 0; k < 3; ++k)
    for (const auto& [n, cm] : *kinds[k]) j[kConfusionKinds[k]][n] = cm.toJson(class_names);
  return j;
}

ProtocolConfusions ProtocolConfusions::fromJson(const Json& j, const std::string& where) {
  if (!j.is_object()) throw IoError(where, "expected a JSON object");
  ProtocolConfusions c;
  std::map<std::string, learn::ConfusionMatrix>* kinds[] = {&c.modes, &c.descriptors, &c.peers};
  bool first = true;
  for (int k = 0; k < 3; ++k) {
    const std::string kind = kConfusionKinds[k];
    if (!j.contains(kind)) continue;
    if (!j.at(kind).is_object()) throw IoError(where, "field '" + kind + "': expected an object");
    for (const auto& [name, v] : j.at(kind).items()) {
      const std::string w = where + ": " + kind + "." + name;
      if (first) {
        c.class_names = requireJson<std::vector<std::string>>(v, "classes", w);
        if (c.class_names.empty()) throw IoError(w, "field 'classes': empty");
        first = false;
      }
      kinds[k]->emplace(name, learn::ConfusionMatrix::fromJson(v, c.class_names, w));
    }
  }
  return c;
}

Json ProtocolReport::rocJson() const {
  Json roc = Json::object();
  for (const auto& [m, rc] : mode_roc) roc[m] = rc.toJson();
  return roc;
}

std::map<std::string, learn::RocCurve> ProtocolReport::rocFromJson(const Json& j,
                                                                   const std::string& where) {
  if (!j.is_object() || j.empty())
    throw IoError(where, "expected a JSON object with one ROC per mode");
  std::map<std::string, learn::RocCurve> out;
  for (const auto& [m, v] : j.items()) out[m] = learn::RocCurve::fromJson(v, where + ": " + m);
  return out;
}

std::string ProtocolReport::accuracyCsv() const {
  std::string out = "kind,name,accuracy,std";
  for (const auto& c : class_names) out += "," + c;
  out += "\n";
  auto rows = [&](const char* kind, const std::map<std::string, learn::MeanStd>& acc,
                  const std::map<std::string, std::map<std::string, learn::MeanStd>>& pcs) {
    for (const auto& [n, a] : acc) {
      out +=
          std::string(kind) + "," + n + "," + std::to_string(a.mean) + "," + std::to_string(a.std);
      const auto pc = pcs.find(n);
      for (const auto& c : class_names) {
        out += ",";
        if (pc != pcs.end() && pc->second.count(c)) out += std::to_string(pc->second.at(c).mean);
      }
      out += "\n";
    }
  };
  rows("mode", mode_accuracy, mode_per_class);
  rows("descriptor", descriptor_accuracy, descriptor_per_class);
  rows("peer", peer_accuracy, peer_per_class);
  return out;
}

// ------------------------------------------------------------------------- learning curves

std::string LearningCurve::parameterName() const {
  return parameter == Parameter::kTrainObjects ? "train_objects" : "train_views";
}

Json LearningCurve::toJson() const {
  Json pts = Json::array();
  for (const auto& p : points) {
    Json modes = Json::object();
    for (const auto& [m, a] : p.mode_accuracy) {
      Json mj = meanStdJson(a);
      const auto pc = p.mode_per_class.find(m);
      if (pc != p.mode_per_class.end()) mj["per_class"] = perClassJson(pc->second);
      modes[m] = mj;
    }
    pts.push_back({{"value", p.value}, {"repetitions", p.repetitions}, {"modes", modes}});
  }
  return {{"parameter", parameterName()}, {"classes", class_names}, {"points", pts}};
}

LearningCurve LearningCurve::fromJson(const Json& j, const std::string& where) {
  LearningCurve c;
  const auto parameter = requireJson<std::string>(j, "parameter", where);
  if (parameter == "train_objects")
    c.parameter = Parameter::kTrainObjects;
  else if (parameter == "train_views")
    c.parameter = Parameter::kTrainViews;
  else
    throw IoError(where,
                  "field 'parameter': '" + parameter + "', expected train_objects or train_views");
  c.class_names = requireJson<std::vector<std::string>>(j, "classes", where);
  if (!j.contains("points") || !j.at("points").is_array())
    throw IoError(where, "field 'points': expected an array");
  const Json& pts = j.at("points");
  if (pts.empty()) throw IoError(where, "field 'points': empty");
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const std::string w = where + ": points[" + std::to_string(i) + "]";
    Point p;
    p.value = requireJson<int>(pts[i], "value", w);
    p.repetitions = requireJson<int>(pts[i], "repetitions", w);
    namedFromJson(pts[i], "modes", w + ".", p.mode_accuracy, p.mode_per_class);
    c.points.push_back(std::move(p));
  }
  return c;
}

std::string LearningCurve::toCsv() const {
  std::string out = parameterName() + ",mode,class,accuracy,std,n\n";
  for (const auto& p : points)
    for (const auto& [m, a] : p.mode_accuracy) {
      out += std::to_string(p.value) + "," + m + ",all," + std::to_string(a.mean) + "," +
             std::to_string(a.std) + "," + std::to_string(a.n) + "\n";
      const auto pc = p.mode_per_class.find(m);
      if (pc == p.mode_per_class.end()) continue;
      for (const auto& [c, cm] : pc->second)
        out += std::to_string(p.value) + "," + m + "," + c + "," + std::to_string(cm.mean) + "," +
               std::to_string(cm.std) + "," + std::to_string(cm.n) + "\n";
    }
  return out;
}

LearningCurve runLearningCurve(const FeatureTable& table, const ProtocolOptions& options,
                               LearningCurve::Parameter parameter, const std::vector<int>& values,
                               int repetitions, Progress* progress,
                               const LearningCurveResume& resume) {
  options.validate();
  table.validate();
  requireField(!values.empty(), "LearningCurve.values.size", 0, "must be >= 1");
  requireField(repetitions >= 1, "LearningCurve.repetitions", repetitions, "must be >= 1");
  LearningCurve curve;
  curve.parameter = parameter;
  for (int value : values) {
    requireField(value >= 1, "LearningCurve.value", value, "must be >= 1");
    if (resume.kept && resume.kept->parameter == parameter) {
      const auto& kp = resume.kept->points;
      const auto it = std::find_if(kp.begin(), kp.end(), [&](const LearningCurve::Point& p) {
        return p.value == value && p.repetitions == repetitions;
      });
      if (it != kp.end()) {
        if (curve.class_names.empty())
          curve.class_names = resume.kept->class_names;
        else if (resume.kept->class_names != curve.class_names)
          throw DataError(table.source + ": a kept learning-curve point disagrees on the classes");
        curve.points.push_back(*it);
        if (progress) {
          // The fits the point stands for: one per split, class and column.
          progress->advance(static_cast<std::size_t>(repetitions) * curve.class_names.size() *
                            table.columns.size());
        }
        continue;  // already saved: after_point is for new points
      }
    }
    ProtocolOptions o = options;
    if (parameter == LearningCurve::Parameter::kTrainObjects)
      o.split.train_objects = value;
    else
      o.split.train_views = value;
    AccuracyCollector acc;
    for (int r = 0; r < repetitions; ++r) {
      // Seeds differ from the main protocol's and between values and repetitions.
      const std::uint64_t seed = deriveSeed(
          options.seed,
          0x10000ULL * (parameter == LearningCurve::Parameter::kTrainObjects ? 1 : 2) +
              0x100ULL * static_cast<std::uint64_t>(value) + static_cast<std::uint64_t>(r));
      const Split split = makeSplit(table, o.mapping, o.split, seed);
      if (curve.class_names.empty())
        curve.class_names = split.class_names;
      else if (split.class_names != curve.class_names)
        throw DataError(table.source + ": learning-curve splits disagree on the classes");
      acc.add(runSplit(table, split, o, seed, progress).mode, curve.class_names);
    }
    LearningCurve::Point p;
    p.value = value;
    p.repetitions = repetitions;
    acc.finish(p.mode_accuracy, p.mode_per_class, nullptr);
    curve.points.push_back(std::move(p));
    if (resume.after_point) resume.after_point(curve);
  }
  return curve;
}

}  // namespace mop::classify
