#include "mop/classify/real_mosd.hpp"

#include <algorithm>
#include <filesystem>
#include <memory>
#include <set>
#include <sstream>

#include "mop/classify/peers.hpp"
#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/core/options.hpp"
#include "mop/core/rng.hpp"
#include "mop/features/extraction.hpp"
#include "mop/features/registry.hpp"
#include "mop/io/pcd.hpp"
#include "mop/scene/segmentation_eval.hpp"

namespace fs = std::filesystem;

namespace mop::classify {

std::map<std::string, std::vector<std::string>> parseRealClasses(const std::string& s) {
  std::map<std::string, std::vector<std::string>> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ';')) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
      throw InvalidArgument("--real-classes: '" + item + "' is not CLASS=CATEGORY[,CATEGORY...]");
    auto& cats = out[item.substr(0, eq)];
    for (const std::string& c : options::splitList(item.substr(eq + 1))) cats.push_back(c);
  }
  if (out.size() < 2)
    throw InvalidArgument("--real-classes: needs at least 2 classes, got '" + s + "'");
  return out;
}

void RealMosdOptions::validate() const {
  if (!fs::is_directory(dir)) throw IoError(dir, "not a directory (--real-mosd)");
  requireField(classes.size() >= 2, "RealMosdOptions.classes", classes.size(),
               "needs at least 2 real classes");
}

std::vector<RealView> readRealMosd(const std::string& dir,
                                   const std::vector<std::string>& classes) {
  std::vector<RealView> out;
  for (std::size_t c = 0; c < classes.size(); ++c) {
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(fs::path(dir) / classes[c]))
      if (e.path().extension() == ".pcd") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    if (files.empty()) throw IoError(dir + "/" + classes[c], "no .pcd clouds");
    for (const auto& f : files) {
      const io::LabelledCloud lc = io::readPcd(f);
      if (!lc.hasLabels()) throw IoError(f, "cloud has no 'label' field (expected an mOSD cloud)");
      const auto& cloud = *lc.cloud;
      if (cloud.height <= 1)
        throw IoError(f, "cloud is not organized (expected a 640 x 480 mOSD cloud)");
      const int w = static_cast<int>(cloud.width), h = static_cast<int>(cloud.height);
      cv::Mat color(h, w, CV_8UC3), points(h, w, CV_32FC3);
      cv::Mat object(h, w, CV_32S, cv::Scalar(0));
      std::set<int> ids;
      const std::vector<int> object_of = scene::mosdObjectIds(lc.labels);  // the one mOSD decoding
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const auto i = static_cast<std::size_t>(y * w + x);
          const auto& p = cloud[i];
          color.at<cv::Vec3b>(y, x) = cv::Vec3b(p.b, p.g, p.r);
          points.at<cv::Vec3f>(y, x) = cv::Vec3f(p.x, p.y, p.z);
          if (object_of[i] >= 1) {
            object.at<int>(y, x) = object_of[i];
            ids.insert(object_of[i]);
          }
        }
      for (int id : ids) {
        RealView rv;
        rv.key = classes[c] + "/" + fs::path(f).filename().string() + "#" + std::to_string(id);
        rv.label = static_cast<int>(c);
        rv.view.color = color;
        rv.view.points = points;
        rv.view.mask = object == id;
        rv.view.camera = PinholeCamera(Intrinsics{});  // the Kinect's 640 × 480 defaults
        rv.view.seed = stableHash(rv.key);
        out.push_back(std::move(rv));
      }
    }
  }
  return out;
}

namespace {

// The synthetic training set of the real classes: every view of a mapped category.
struct RealTraining {
  std::vector<int> views;  // table rows
  TrainingSet set;
  std::size_t objects = 0;
  int failed = 0;
};

RealTraining realTraining(const FeatureTable& table, const std::vector<std::string>& classes,
                          const std::map<std::string, int>& label_of_category) {
  RealTraining t;
  t.set.class_names = classes;
  std::map<std::string, int> object_id;
  for (std::size_t i = 0; i < table.views.size(); ++i) {
    const auto& v = table.views[i];
    const auto it = label_of_category.find(v.category);
    if (it == label_of_category.end()) continue;
    if (std::any_of(v.failed.begin(), v.failed.end(), [](bool f) { return f; })) {
      ++t.failed;
      continue;
    }
    t.views.push_back(static_cast<int>(i));
    t.set.labels.push_back(it->second);
    t.set.groups.push_back(
        object_id.emplace(v.category + "/" + v.instance, static_cast<int>(object_id.size()))
            .first->second);
  }
  for (const auto& entry : label_of_category) {
    const std::string& cat = entry.first;  // not a structured binding: lambdas capture it (C++17)
    if (std::none_of(table.views.begin(), table.views.end(),
                     [&](const auto& v) { return v.category == cat; }))
      throw DataError(table.source + ": no views of category '" + cat +
                      "' (needed by --real-classes)");
  }
  t.objects = object_id.size();
  return t;
}

// MMD² between the synthetic training vectors and the real segments' vectors of each
// descriptor (the layer-1 inputs), without labels.
void domainGap(const FeatureTable& table, const TrainingSet& ts,
               const std::vector<std::vector<std::vector<float>>>& real_rows, RealMosdResult& r) {
  for (std::size_t k = 0; k < table.columns.size(); ++k) {
    if (real_rows[k].size() < 2) continue;
    Eigen::MatrixXf rm(static_cast<Eigen::Index>(real_rows[k].size()),
                       static_cast<Eigen::Index>(real_rows[k][0].size()));
    for (std::size_t i = 0; i < real_rows[k].size(); ++i)
      for (std::size_t j = 0; j < real_rows[k][i].size(); ++j)
        rm(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = real_rows[k][i][j];
    const learn::Mmd m = learn::maximumMeanDiscrepancy(ts.features[k], rm);
    r.domain_gap[table.columns[k].name] = m;
    r.mean_mmd2 += m.mmd2 / static_cast<double>(table.columns.size());
  }
}

}  // namespace

RealMosdResult runRealMosd(const FeatureTable& table, const RealMosdOptions& options,
                           const ProtocolOptions& po, const FeatureTable* peers,
                           const ProgressOptions& progress_options) {
  options.validate();
  const std::string& dir = options.dir;
  std::vector<std::string> classes;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory()) classes.push_back(e.path().filename().string());
  std::sort(classes.begin(), classes.end());
  if (classes.size() < 2) throw IoError(dir, "needs at least 2 class folders DIR/<class>/*.pcd");
  std::map<std::string, int> label_of_category;
  for (std::size_t c = 0; c < classes.size(); ++c) {
    const auto it = options.classes.find(classes[c]);
    if (it == options.classes.end())
      throw InvalidArgument("--real-mosd: class folder '" + classes[c] +
                            "' has no synthetic categories in --real-classes");
    for (const auto& cat : it->second) label_of_category[cat] = static_cast<int>(c);
  }
  RealTraining training = realTraining(table, classes, label_of_category);
  TrainingSet& ts = training.set;
  const std::vector<int>& views = training.views;
  features::VocabularyOptions vo = po.vocabulary;
  vo.seed = po.seed;
  const auto vocab = buildVocabularies(table, views, vo);
  std::vector<std::string> names2d, names3d;
  for (const auto& c : table.columns) (c.modality == "2d" ? names2d : names3d).push_back(c.name);
  if (names3d.empty()) throw DataError(table.source + ": no 3D descriptors for --real-mosd");
  std::vector<std::string> all = names2d;
  all.insert(all.end(), names3d.begin(), names3d.end());
  std::map<std::string, std::vector<std::string>> modes = {{"3d", names3d}};
  if (!names2d.empty()) modes["2d+3d"] = all;
  const std::map<std::string, std::string> modality = setTableDescriptors(ts, table, views, vocab);
  Progress progress("categorization: real-mOSD SVMs", classes.size() * table.columns.size(),
                    progress_options);
  const CompositeClassifier cc =
      CompositeClassifier::train(ts, modality, modes, po.bank, po.fusion, &progress);
  progress.finish();
  // The ESF + SVM peer on the same synthetic views (when peer features are given).
  std::unique_ptr<SvmBank> esf_bank;
  std::vector<features::DescriptorInstance> esf_desc;
  if (peers && peers->columnIndex(kPeerEsf) >= 0) {
    PeerOptions peer_options;
    peer_options.svm = po.bank;
    esf_bank =
        std::make_unique<SvmBank>(trainEsfSvm(*peers, peerRows(table, *peers, views), ts.labels,
                                              ts.groups, classes, peer_options, po.seed));
    esf_desc.push_back(pclEsfDescriptor());
  }

  RealMosdResult r;
  r.classes = classes;
  r.training_categories = options.classes;
  r.mode = modes.count("2d+3d") ? "2d+3d" : "3d";
  r.training_views = views.size();
  r.training_objects = training.objects;
  r.excluded_failed_training_views = training.failed;
  const int n = static_cast<int>(classes.size());
  for (const auto& [m, names] : modes) r.modes.emplace(m, learn::ConfusionMatrix(n));
  for (const auto& c : table.columns) r.descriptors.emplace(c.name, learn::ConfusionMatrix(n));
  if (esf_bank) r.esf_svm.emplace(n);

  // The descriptors of the feature table's configuration, for the real views.
  const auto registry = features::builtinRegistry();
  std::vector<features::DescriptorInstance> desc;
  for (const auto& c : table.columns) desc.push_back(registry.create(c.name, c.options));
  const std::vector<RealView> real = readRealMosd(dir, classes);
  std::vector<std::vector<std::vector<float>>> real_rows(table.columns.size());  // for the gap
  Progress vp("categorization: real-mOSD views", real.size(), progress_options);
  for (const auto& rv : real) {
    const std::vector<cv::Mat> values = features::computeDescriptors(rv.view, desc);
    std::vector<std::vector<float>> vec(values.size());
    std::vector<const float*> raw;
    for (std::size_t k = 0; k < values.size(); ++k) {
      if (table.columns[k].bow)
        vec[k] = vocab[k].histogram(values[k]);
      else
        vec[k].assign(values[k].ptr<float>(0), values[k].ptr<float>(0) + values[k].cols);
      raw.push_back(vec[k].data());
      real_rows[k].push_back(vec[k]);
    }
    RealMosdPrediction pr;
    pr.view = rv.key;
    pr.truth = classes[static_cast<std::size_t>(rv.label)];
    const auto svm = cc.bankDecisions(raw);
    for (int d = 0; d < cc.bank().descriptors(); ++d) {
      const std::vector<double>& v = svm.full[static_cast<std::size_t>(d)];
      const auto best = std::max_element(v.begin(), v.end()) - v.begin();
      r.descriptors.at(cc.bank().descriptor(d).name).add(rv.label, static_cast<int>(best));
    }
    for (const auto& [m, names] : modes) {
      const Prediction p = cc.fuse(m, svm);
      r.modes.at(m).add(rv.label, p.label);
      pr.modes[m] = {classes[static_cast<std::size_t>(p.label)], p.confidence};
    }
    if (esf_bank) {
      const cv::Mat esf = features::computeDescriptors(rv.view, esf_desc).at(0);
      const int l = esfSvmPredict(*esf_bank, esf.ptr<float>(0));
      r.esf_svm->add(rv.label, l);
      pr.esf_svm = classes[static_cast<std::size_t>(l)];
    }
    r.predictions.push_back(std::move(pr));
    vp.advance();
  }
  vp.finish();
  domainGap(table, ts, real_rows, r);
  return r;
}

namespace {
// {"accuracy", "per_class": {class: accuracy}, "confusion"}.
Json confusionJson(const learn::ConfusionMatrix& c, const std::vector<std::string>& classes) {
  Json pc = Json::object();
  const auto acc = c.perClassAccuracy();
  for (std::size_t k = 0; k < classes.size(); ++k) pc[classes[k]] = acc[k];
  return {
      {"accuracy", c.normalizedAccuracy()}, {"per_class", pc}, {"confusion", c.toJson(classes)}};
}

// The derived "accuracy" and "per_class" of `j` agree with the confusion `c`.
void requireAccuracies(const Json& j, const learn::ConfusionMatrix& c,
                       const std::vector<std::string>& classes, const std::string& where) {
  requireDerivedNumber(j, "accuracy", c.normalizedAccuracy(), where);
  if (!j.contains("per_class") || !j.at("per_class").is_object())
    throw IoError(where, "field 'per_class': expected an object");
  const auto acc = c.perClassAccuracy();
  for (std::size_t k = 0; k < classes.size(); ++k)
    requireDerivedNumber(j.at("per_class"), classes[k], acc[k], where + ".per_class");
}

// confusionJson's document back.
learn::ConfusionMatrix confusionFromJson(const Json& j, const std::vector<std::string>& classes,
                                         const std::string& where) {
  if (!j.is_object() || !j.contains("confusion")) throw IoError(where, "missing field 'confusion'");
  const auto c = learn::ConfusionMatrix::fromJson(j.at("confusion"), classes, where + ".confusion");
  requireAccuracies(j, c, classes, where);
  return c;
}

const Json& objectField(const Json& j, const std::string& key, const std::string& where) {
  if (!j.is_object() || !j.contains(key) || !j.at(key).is_object())
    throw IoError(where, "field '" + key + "': expected an object");
  return j.at(key);
}

}  // namespace

RealMosdResult RealMosdResult::fromJson(const Json& j, const std::string& where) {
  RealMosdResult r;
  r.classes = requireJson<std::vector<std::string>>(j, "classes", where);
  r.training_categories =
      requireJson<std::map<std::string, std::vector<std::string>>>(j, "training_categories", where);
  r.mode = requireJson<std::string>(j, "mode", where);
  for (const auto& [m, v] : objectField(j, "modes", where).items())
    r.modes.emplace(m, confusionFromJson(v, r.classes, where + ".modes." + m));
  if (!r.modes.count(r.mode))
    throw IoError(where, "field 'mode': '" + r.mode + "' is not one of the modes");
  requireAccuracies(j, r.modes.at(r.mode), r.classes, where);
  if (j.contains("descriptors"))  // since 2026-12-25
    for (const auto& [d, v] : objectField(j, "descriptors", where).items())
      r.descriptors.emplace(d, confusionFromJson(v, r.classes, where + ".descriptors." + d));
  const Json& peers = objectField(j, "peers", where);
  rejectUnknownFields(peers, {"pcl_esf_svm"}, where + ".peers");
  if (peers.contains("pcl_esf_svm"))
    r.esf_svm = confusionFromJson(peers.at("pcl_esf_svm"), r.classes, where + ".peers.pcl_esf_svm");
  const Json& gap = objectField(j, "domain_gap", where);
  for (const auto& [name, g] : objectField(gap, "descriptors", where + ".domain_gap").items()) {
    const std::string w = where + ".domain_gap.descriptors." + name;
    learn::Mmd& m = r.domain_gap[name];
    m.mmd2 = requireNumberOrNull(g, "mmd2", w);
    m.sigma = requireNumberOrNull(g, "sigma", w);
  }
  r.mean_mmd2 = requireNumberOrNull(gap, "mean_mmd2", where + ".domain_gap");
  r.training_views = requireJson<std::size_t>(j, "training_views", where);
  r.training_objects = requireJson<std::size_t>(j, "training_objects", where);
  r.excluded_failed_training_views = requireJson<int>(j, "excluded_failed_training_views", where);
  if (!j.contains("predictions") || !j.at("predictions").is_array())
    throw IoError(where, "field 'predictions': expected an array");
  const Json& pj = j.at("predictions");
  for (std::size_t i = 0; i < pj.size(); ++i) {
    const std::string w = where + ".predictions[" + std::to_string(i) + "]";
    RealMosdPrediction p;
    p.view = requireJson<std::string>(pj[i], "view", w);
    p.truth = requireJson<std::string>(pj[i], "truth", w);
    for (const auto& [m, c] : r.modes) {
      const Json& lc = objectField(pj[i], m, w);
      p.modes[m] = {requireJson<std::string>(lc, "label", w + "." + m),
                    requireNumberOrNull(lc, "confidence", w + "." + m)};
    }
    if (pj[i].contains("pcl_esf_svm"))
      p.esf_svm = requireJson<std::string>(objectField(pj[i], "pcl_esf_svm", w), "label",
                                           w + ".pcl_esf_svm");
    r.predictions.push_back(std::move(p));
  }
  requireDerivedNumber(j, "views", static_cast<double>(r.predictions.size()), where);
  return r;
}

Json RealMosdResult::toJson() const {
  Json mj = Json::object();
  for (const auto& [m, c] : modes) mj[m] = confusionJson(c, classes);
  Json dj = Json::object();
  for (const auto& [d, c] : descriptors) dj[d] = confusionJson(c, classes);
  Json training = Json::object();
  for (const auto& [cls, cats] : training_categories) training[cls] = cats;
  Json gap = Json::object();
  for (const auto& [name, m] : domain_gap) gap[name] = {{"mmd2", m.mmd2}, {"sigma", m.sigma}};
  Json peer_json = Json::object();
  if (esf_svm) peer_json["pcl_esf_svm"] = confusionJson(*esf_svm, classes);
  Json pj = Json::array();
  for (const RealMosdPrediction& p : predictions) {
    Json j = {{"view", p.view}, {"truth", p.truth}};
    for (const auto& [m, lc] : p.modes) j[m] = {{"label", lc.first}, {"confidence", lc.second}};
    if (!p.esf_svm.empty()) j["pcl_esf_svm"] = {{"label", p.esf_svm}};
    pj.push_back(j);
  }
  return {{"accuracy", mj[mode]["accuracy"]},
          {"peers", peer_json},
          {"domain_gap", {{"descriptors", gap}, {"mean_mmd2", mean_mmd2}}},
          {"per_class", mj[mode]["per_class"]},
          {"views", predictions.size()},
          {"mode", mode},
          {"modes", mj},
          {"descriptors", dj},
          {"classes", classes},
          {"training_categories", training},
          {"training_views", training_views},
          {"training_objects", training_objects},
          {"excluded_failed_training_views", excluded_failed_training_views},
          {"predictions", pj}};
}

Json RealMosdResult::summaryJson() const {
  const Json real = toJson();
  Json s = {{"accuracy", real["accuracy"]}, {"per_class", real["per_class"]},
            {"views", real["views"]},       {"mode", real["mode"]},
            {"peers", real["peers"]},       {"domain_gap", real["domain_gap"]}};
  for (const auto& [m, mj] : real["modes"].items())
    s["modes"][m] = {{"accuracy", mj["accuracy"]}, {"per_class", mj["per_class"]}};
  s["descriptors"] = Json::object();
  for (const auto& [d, dj] : real["descriptors"].items())
    s["descriptors"][d] = {{"accuracy", dj["accuracy"]}, {"per_class", dj["per_class"]}};
  return s;
}

}  // namespace mop::classify
