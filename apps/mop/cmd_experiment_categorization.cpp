// mop experiment categorization: the evaluation protocol of sec. 2.6.1-2.6.3 on a feature file
// (mop features) or a dataset (features extracted first), the PCL peers on the same splits,
// learning curves, and optionally real mOSD segments classified by a model trained on the
// synthetic views (--real-mosd).

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>

#include "cli.hpp"
#include "dataset_views.hpp"
#include "mop/classify/peers.hpp"
#include "mop/classify/protocol.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/core/rng.hpp"
#include "mop/features/extraction.hpp"
#include "mop/features/registry.hpp"
#include "mop/io/pcd.hpp"
#include "mop/scene/segmentation_eval.hpp"

namespace fs = std::filesystem;

namespace mop::cli {

namespace {

//! "boxes=books,drink_cartons;cylinders=cans" → real class → synthetic categories.
std::map<std::string, std::vector<std::string>> parseRealClasses(const std::string& s) {
  std::map<std::string, std::vector<std::string>> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ';')) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
      throw UsageError("--real-classes: '" + item + "' is not CLASS=CATEGORY[,CATEGORY...]");
    std::stringstream cs(item.substr(eq + 1));
    std::string c;
    auto& cats = out[item.substr(0, eq)];
    while (std::getline(cs, c, ','))
      if (!c.empty()) cats.push_back(c);
  }
  if (out.size() < 2) throw UsageError("--real-classes: needs at least 2 classes, got '" + s + "'");
  return out;
}

//! One labelled object of an mOSD cloud as a fused object view (the Kinect's registered colour
//! and points share one 640 × 480 pixel grid).
struct RealView {
  std::string key;  //!< class/file.pcd#object
  int label = -1;   //!< index into the real classes
  features::ObjectView view;
};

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

//! Trains 3d and 2d+3d on every synthetic view of the mapped categories, classifies each real
//! object; the "real" summary block plus per-view predictions.
Json runRealMosd(const classify::FeatureTable& table, const std::string& dir,
                 const std::map<std::string, std::vector<std::string>>& real_classes,
                 const classify::ProtocolOptions& po, const GlobalOptions& g,
                 const classify::FeatureTable* peers) {
  std::vector<std::string> classes;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory()) classes.push_back(e.path().filename().string());
  std::sort(classes.begin(), classes.end());
  if (classes.size() < 2) throw IoError(dir, "needs at least 2 class folders DIR/<class>/*.pcd");
  std::map<std::string, int> label_of_category;
  for (std::size_t c = 0; c < classes.size(); ++c) {
    const auto it = real_classes.find(classes[c]);
    if (it == real_classes.end())
      throw UsageError("--real-mosd: class folder '" + classes[c] +
                       "' has no synthetic categories in --real-classes");
    for (const auto& cat : it->second) label_of_category[cat] = static_cast<int>(c);
  }
  std::vector<int> views;
  classify::TrainingSet ts;
  ts.class_names = classes;
  std::map<std::string, int> object_id;
  int failed = 0;
  for (std::size_t i = 0; i < table.views.size(); ++i) {
    const auto& v = table.views[i];
    const auto it = label_of_category.find(v.category);
    if (it == label_of_category.end()) continue;
    if (std::any_of(v.failed.begin(), v.failed.end(), [](bool f) { return f; })) {
      ++failed;
      continue;
    }
    views.push_back(static_cast<int>(i));
    ts.labels.push_back(it->second);
    ts.groups.push_back(
        object_id.emplace(v.category + "/" + v.instance, static_cast<int>(object_id.size()))
            .first->second);
  }
  for (const auto& [cat, l] : label_of_category)
    if (std::none_of(table.views.begin(), table.views.end(),
                     [&](const auto& v) { return v.category == cat; }))
      throw DataError(table.source + ": no views of category '" + cat +
                      "' (needed by --real-classes)");
  features::VocabularyOptions vo = po.vocabulary;
  vo.seed = po.seed;
  const auto vocab = classify::buildVocabularies(table, views, vo);
  std::map<std::string, std::string> modality;
  std::vector<std::string> names2d, names3d;
  for (const auto& c : table.columns) {
    ts.descriptor_names.push_back(c.name);
    modality[c.name] = c.modality;
    (c.modality == "2d" ? names2d : names3d).push_back(c.name);
  }
  if (names3d.empty()) throw DataError(table.source + ": no 3D descriptors for --real-mosd");
  std::vector<std::string> all = names2d;
  all.insert(all.end(), names3d.begin(), names3d.end());
  std::map<std::string, std::vector<std::string>> modes = {{"3d", names3d}};
  if (!names2d.empty()) modes["2d+3d"] = all;
  ts.features = classify::descriptorMatrices(table, views, vocab);
  Progress progress("categorization: real-mOSD SVMs", classes.size() * table.columns.size(),
                    g.progress());
  const classify::CompositeClassifier cc =
      classify::CompositeClassifier::train(ts, modality, modes, po.bank, po.fusion, &progress);
  progress.finish();
  // The ESF + SVM peer on the same synthetic views (when peer features are given).
  std::unique_ptr<classify::SvmBank> esf_bank;
  std::vector<features::DescriptorInstance> esf_desc;
  if (peers && peers->columnIndex(classify::kPeerEsf) >= 0) {
    classify::PeerOptions peer_options;
    peer_options.svm = po.bank;
    esf_bank = std::make_unique<classify::SvmBank>(
        classify::trainEsfSvm(*peers, classify::peerRows(table, *peers, views), ts.labels,
                              ts.groups, classes, peer_options, po.seed));
    esf_desc.push_back(classify::pclEsfDescriptor());
  }
  learn::ConfusionMatrix esf_cm(static_cast<int>(classes.size()));

  // The descriptors of the feature table's configuration, for the real views.
  const auto registry = features::builtinRegistry();
  std::vector<features::DescriptorInstance> desc;
  for (const auto& c : table.columns) desc.push_back(registry.create(c.name, c.options));
  const std::vector<RealView> real = readRealMosd(dir, classes);
  const int n = static_cast<int>(classes.size());
  std::map<std::string, learn::ConfusionMatrix> cm;
  for (const auto& [m, names] : modes) cm.emplace(m, learn::ConfusionMatrix(n));
  Json predictions = Json::array();
  std::vector<std::vector<std::vector<float>>> real_rows(table.columns.size());  // for the gap
  Progress vp("categorization: real-mOSD views", real.size(), g.progress());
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
    Json pj = {{"view", rv.key}, {"truth", classes[static_cast<std::size_t>(rv.label)]}};
    const auto svm = cc.bankDecisions(raw);
    for (const auto& [m, names] : modes) {
      const classify::Prediction p = cc.fuse(m, svm);
      cm.at(m).add(rv.label, p.label);
      pj[m] = {{"label", classes[static_cast<std::size_t>(p.label)]}, {"confidence", p.confidence}};
    }
    if (esf_bank) {
      const cv::Mat esf = features::computeDescriptors(rv.view, esf_desc).at(0);
      const int l = classify::esfSvmPredict(*esf_bank, esf.ptr<float>(0));
      esf_cm.add(rv.label, l);
      pj["pcl_esf_svm"] = {{"label", classes[static_cast<std::size_t>(l)]}};
    }
    predictions.push_back(pj);
    vp.advance();
  }
  vp.finish();
  Json mj = Json::object();
  for (const auto& [m, c] : cm) {
    Json pc = Json::object();
    const auto acc = c.perClassAccuracy();
    for (int k = 0; k < n; ++k)
      pc[classes[static_cast<std::size_t>(k)]] = acc[static_cast<std::size_t>(k)];
    mj[m] = {
        {"accuracy", c.normalizedAccuracy()}, {"per_class", pc}, {"confusion", c.toJson(classes)}};
  }
  const std::string main_mode = modes.count("2d+3d") ? "2d+3d" : "3d";
  Json training = Json::object();
  for (const auto& [cls, cats] : real_classes) training[cls] = cats;
  // The domain gap per descriptor, without labels: MMD² between the synthetic training vectors
  // and the real segments' vectors (the layer-1 inputs).
  Json gap = Json::object();
  double gap_mean = 0;
  for (std::size_t k = 0; k < table.columns.size(); ++k) {
    if (real_rows[k].size() < 2) continue;
    Eigen::MatrixXf rm(static_cast<Eigen::Index>(real_rows[k].size()),
                       static_cast<Eigen::Index>(real_rows[k][0].size()));
    for (std::size_t i = 0; i < real_rows[k].size(); ++i)
      for (std::size_t j = 0; j < real_rows[k][i].size(); ++j)
        rm(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = real_rows[k][i][j];
    const learn::Mmd m = learn::maximumMeanDiscrepancy(ts.features[k], rm);
    gap[table.columns[k].name] = {{"mmd2", m.mmd2}, {"sigma", m.sigma}};
    gap_mean += m.mmd2 / static_cast<double>(table.columns.size());
  }
  Json peer_json = Json::object();
  if (esf_bank) {
    Json pc = Json::object();
    const auto acc = esf_cm.perClassAccuracy();
    for (int k = 0; k < n; ++k)
      pc[classes[static_cast<std::size_t>(k)]] = acc[static_cast<std::size_t>(k)];
    peer_json["pcl_esf_svm"] = {{"accuracy", esf_cm.normalizedAccuracy()},
                                {"per_class", pc},
                                {"confusion", esf_cm.toJson(classes)}};
  }
  return {{"accuracy", mj[main_mode]["accuracy"]},
          {"peers", peer_json},
          {"domain_gap", {{"descriptors", gap}, {"mean_mmd2", gap_mean}}},
          {"per_class", mj[main_mode]["per_class"]},
          {"views", real.size()},
          {"mode", main_mode},
          {"modes", mj},
          {"classes", classes},
          {"training_categories", training},
          {"training_views", views.size()},
          {"training_objects", object_id.size()},
          {"excluded_failed_training_views", failed},
          {"predictions", predictions}};
}

std::vector<int> curveValues(const std::vector<int>& candidates, int max_value) {
  std::vector<int> out;
  for (int v : candidates)
    if (v >= 1 && v <= max_value && (out.empty() || out.back() != v)) out.push_back(v);
  if (out.empty()) out.push_back(std::max(1, max_value));
  return out;
}

//! Parses a comma-separated list of positive, increasing integers (empty = none given).
std::vector<int> curvePoints(const std::string& text, const std::string& option) {
  std::vector<int> out;
  if (text.empty()) return out;
  for (const std::string& item : splitList(text)) {
    std::size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || v < 1)
      throw UsageError(option + ": '" + item + "' is not a positive integer");
    if (!out.empty() && v <= out.back()) throw UsageError(option + ": values must increase");
    out.push_back(v);
  }
  if (out.empty()) throw UsageError(option + ": no values");
  return out;
}

}  // namespace

void registerExperimentCategorizationCommand(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = experimentCommand(app)->add_subcommand(
      "categorization",
      "object-wise random splits, composite classifier, accuracy per mode and "
      "descriptor, PCL peers, confusion matrices, ROC/EER, learning curves, real "
      "mOSD segments (sec. 2.6)");
  struct Args {
    std::string dataset, features, peer_features, out, real_mosd, descriptor_options;
    std::string real_classes = "boxes=books,drink_cartons;cylinders=cans,cups";
    std::string curve_objects, curve_views;  // comma-separated curve points (empty = defaults)
    bool quick = false, json = false, thesis_classes = false, no_peers = false, no_curves = false;
    int splits = 0, train_objects = 6, curve_repetitions = 0, words = 50, min_objects = -1;
    DatasetViewOptions views;
    int mlp_bags = classify::FusionOptions{}.bags;
    double mlp_bag_fraction = classify::FusionOptions{}.bag_fraction;
    std::uint64_t seed = 1;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--dataset", a->dataset,
                  "mop dataset directory or Washington RGB-D Object Dataset folder (features are "
                  "extracted into OUT)");
  addDatasetViewOptions(cmd, a->views);
  cmd->add_option(
      "--descriptor-options", a->descriptor_options,
      "with --dataset: descriptor options JSON passed to mop features (see mop features --help)");
  cmd->add_option("--features", a->features, "feature file written by mop features");
  cmd->add_option("--peer-features", a->peer_features,
                  "feature file with the PCL peer descriptors pcl_esf, pcl_vfh (default with "
                  "--dataset: extracted into OUT/peers.mopfeat)");
  cmd->add_option("--out", a->out, "output directory")->required();
  cmd->add_option("--splits", a->splits, "random splits (default 5, --quick 2)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--train-objects", a->train_objects, "training objects per class (default 6)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--min-objects", a->min_objects,
                  "exclude (and report) classes with fewer objects (default 0; 6 for a Washington "
                  "folder, the dissertation's selection)")
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--curve-repetitions", a->curve_repetitions,
                  "random splits per learning-curve point (default 30, --quick 1)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--words", a->words, "bag-of-words vocabulary size (default 50, sec. 2.4)")
      ->check(CLI::Range(2, 100000));
  cmd->add_option(
      "--curve-objects", a->curve_objects,
      "training objects per class of the Fig. 19 curve, e.g. 1,2,4,6 (default 1-10 up to "
      "--train-objects; --quick: 1 and --train-objects)");
  cmd->add_option(
      "--curve-views", a->curve_views,
      "training views per object of the Fig. 20-22 curves, e.g. 1,3,6 (default 1,2,3,4,6,9,"
      "12,18 up to half the views; --quick: 1,3)");
  addMlpBagOptions(cmd, a->mlp_bags, a->mlp_bag_fraction);
  cmd->add_flag("--no-curves", a->no_curves, "skip the learning curves (Fig. 19-22)");
  cmd->add_flag("--no-peers", a->no_peers, "skip the PCL peers");
  cmd->add_option("--seed", a->seed, "seed of the splits");
  cmd->add_flag("--quick", a->quick,
                "coarse grid (2^4 steps, 3 grid folds), 2 splits, 1 repetition per curve point");
  cmd->add_flag("--thesis-classes", a->thesis_classes,
                "exclude perforators/phones, merge forks/knives/spoons (sec. 2.6.1)");
  cmd->add_option("--real-mosd", a->real_mosd,
                  "labelled mOSD clouds DIR/<class>/*.pcd: train on the synthetic views of "
                  "--real-classes, classify every labelled object (3d and 2d+3d)");
  cmd->add_option(
      "--real-classes", a->real_classes,
      "real class = synthetic categories, e.g. 'boxes=books,drink_cartons;cylinders=cans,cups'");
  cmd->add_flag("--json", a->json, "print the summary JSON on stdout");
  cmd->callback([a, &g]() {
    if (a->dataset.empty() == a->features.empty())
      throw UsageError("give exactly one of --dataset DIR and --features FILE");
    if (!a->descriptor_options.empty() && a->dataset.empty())
      throw UsageError("--descriptor-options needs --dataset (a feature file records its options)");
    const std::vector<int> curve_objects = curvePoints(a->curve_objects, "--curve-objects");
    const std::vector<int> curve_views = curvePoints(a->curve_views, "--curve-views");
    std::map<std::string, std::vector<std::string>> real_classes;
    if (!a->real_mosd.empty()) {
      real_classes = parseRealClasses(a->real_classes);
      if (!fs::is_directory(a->real_mosd))
        throw IoError(a->real_mosd, "not a directory (--real-mosd)");
    }
    fs::create_directories(a->out);
    std::string feat = a->features, peer_feat = a->peer_features;
    if (!a->dataset.empty()) {
      feat = a->out + "/features.mopfeat";
      const std::string id = datasetId(a->dataset, a->views);
      const std::string hint = "remove it or choose another --out";
      if (fs::exists(feat)) {
        requireFeaturesOf(feat, id, hint, a->descriptor_options);
      } else {
        std::vector<std::string> args = {"features", a->dataset, "--out", feat};
        for (const auto& arg : datasetViewArgs(a->views)) args.push_back(arg);
        if (!a->descriptor_options.empty()) {
          args.push_back("--descriptor-options");
          args.push_back(a->descriptor_options);
        }
        if (g.quiet) args.insert(args.begin(), "--quiet");
        const int rc = runMop(args);
        if (rc != 0)
          throw DataError(a->dataset + ": feature extraction failed (exit " + std::to_string(rc) +
                          ")");
      }
      if (peer_feat.empty() && !a->no_peers) {
        peer_feat = a->out + "/peers.mopfeat";
        if (fs::exists(peer_feat)) {
          requireFeaturesOf(peer_feat, id, hint);
        } else {
          const auto source = datasetViewSource(a->dataset, a->views);
          features::extractFeatures(*source, classify::peerDescriptors(), id, peer_feat, {},
                                    g.progress());
        }
      }
    }
    if (a->no_peers) peer_feat.clear();
    const classify::FeatureTable table = classify::loadFeatureTable(feat);
    classify::FeatureTable peers;
    if (!peer_feat.empty()) peers = classify::loadFeatureTable(peer_feat);
    classify::ProtocolOptions po;
    po.seed = a->seed;
    po.split.train_objects = a->train_objects;
    po.split.min_objects = a->min_objects >= 0                                      ? a->min_objects
                           : !a->dataset.empty() && isWashingtonDataset(a->dataset) ? 6
                                                                                    : 0;
    po.vocabulary.words = a->words;
    po.fusion.bags = a->mlp_bags;
    po.fusion.bag_fraction = a->mlp_bag_fraction;
    if (a->thesis_classes) po.mapping = classify::ClassMapping::thesisMpiIpa();
    po.splits = a->splits > 0 ? a->splits : (a->quick ? 2 : 5);
    if (a->quick) {
      po.bank.grid.log2c_step = po.bank.grid.log2g_step = 4;
      po.bank.grid.fine = false;
      po.bank.grid.folds = 3;
      po.bank.oof_folds = 5;  // the committee (layer 2 inputs): cheap next to the grid
      po.fusion.candidates = {{4}, {8}};
      po.fusion.mlp.max_iterations = 200;
    }
    const std::size_t classes =
        classify::makeSplit(table, po.mapping, po.split, po.seed).class_names.size();
    Progress progress("categorization: SVMs",
                      static_cast<std::size_t>(po.splits) * classes * table.columns.size(),
                      g.progress());
    const classify::ProtocolReport rep =
        classify::runProtocol(table, po, &progress, peer_feat.empty() ? nullptr : &peers);
    progress.finish();

    // Learning curves (Fig. 19-22).
    std::vector<classify::LearningCurve> curves;
    if (!a->no_curves) {
      const int reps = a->curve_repetitions > 0 ? a->curve_repetitions : (a->quick ? 1 : 30);
      std::map<std::string, int> views_per_object;
      for (const auto& v : table.views) ++views_per_object[v.category + "/" + v.instance];
      int max_views = 0;
      for (const auto& [o, n] : views_per_object) max_views = std::max(max_views, n);
      const std::vector<int> objects =
          !curve_objects.empty() ? curveValues(curve_objects, a->train_objects)
          : a->quick             ? curveValues({1, a->train_objects}, a->train_objects)
                                 : curveValues({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, a->train_objects);
      const std::vector<int> views =
          !curve_views.empty() ? curveValues(curve_views, (max_views + 1) / 2)
          : a->quick           ? curveValues({1, 3}, (max_views + 1) / 2)
                               : curveValues({1, 2, 3, 4, 6, 9, 12, 18}, (max_views + 1) / 2);
      const std::size_t svms = (objects.size() + views.size()) * static_cast<std::size_t>(reps) *
                               classes * table.columns.size();
      Progress cp("categorization: learning curves", svms, g.progress());
      curves.push_back(classify::runLearningCurve(
          table, po, classify::LearningCurve::Parameter::kTrainObjects, objects, reps, &cp));
      curves.push_back(classify::runLearningCurve(
          table, po, classify::LearningCurve::Parameter::kTrainViews, views, reps, &cp));
      cp.finish();
    }
    Json real;
    if (!a->real_mosd.empty())
      real = runRealMosd(table, a->real_mosd, real_classes, po, g,
                         peer_feat.empty() ? nullptr : &peers);

    // Everything is computed: write the outputs.
    Json full = rep.toJson();
    full["experiment"] = "categorization";
    full["features"] = feat;
    full["peer_features"] = peer_feat;
    full["quick"] = a->quick;
    full["mlp_bags"] = a->mlp_bags;
    full["mlp_bag_fraction"] = a->mlp_bag_fraction;
    for (const auto& c : curves) full["learning_curves"][c.parameterName()] = c.toJson();
    if (!real.is_null()) full["real"] = real;
    writeJsonFile(a->out + "/categorization.json", full);
    writeTextAtomic(a->out + "/accuracy.csv", rep.accuracyCsv());
    Json confusion = Json::object();
    auto writeConfusions = [&](const char* kind,
                               const std::map<std::string, learn::ConfusionMatrix>& cms) {
      for (const auto& [n, cm] : cms) {
        writeTextAtomic(a->out + "/confusion_" + n + ".csv", cm.toCsv(rep.class_names));
        confusion[kind][n] = cm.toJson(rep.class_names);
      }
    };
    writeConfusions("modes", rep.mode_confusion);
    writeConfusions("descriptors", rep.descriptor_confusion);
    writeConfusions("peers", rep.peer_confusion);
    writeJsonFile(a->out + "/confusion.json", confusion);
    Json roc = Json::object();
    for (const auto& [m, r] : rep.mode_roc) {
      writeTextAtomic(a->out + "/roc_" + m + ".csv", r.toCsv());
      roc[m] = r.toJson();
    }
    writeJsonFile(a->out + "/roc.json", roc);
    for (const auto& c : curves) {
      writeTextAtomic(a->out + "/curve_" + c.parameterName() + ".csv", c.toCsv());
      writeJsonFile(a->out + "/curve_" + c.parameterName() + ".json", c.toJson());
    }
    Json summary;
    summary["modes"] = Json::object();
    for (const auto& [m, acc] : rep.mode_accuracy)
      summary["modes"][m] = {
          {"accuracy", acc.mean}, {"std", acc.std}, {"eer", rep.mode_roc.at(m).eer}};
    summary["descriptors"] = Json::object();
    for (const auto& [d, acc] : rep.descriptor_accuracy)
      summary["descriptors"][d] = {{"accuracy", acc.mean}, {"std", acc.std}};
    summary["peers"] = Json::object();
    for (const auto& [p, acc] : rep.peer_accuracy)
      summary["peers"][p] = {{"accuracy", acc.mean}, {"std", acc.std}};
    if (!real.is_null())
      summary["real"] = {{"accuracy", real["accuracy"]}, {"per_class", real["per_class"]},
                         {"views", real["views"]},       {"mode", real["mode"]},
                         {"peers", real["peers"]},       {"domain_gap", real["domain_gap"]}};
    if (!real.is_null())
      for (const auto& [m, mj] : real["modes"].items())
        summary["real"]["modes"][m] = {{"accuracy", mj["accuracy"]},
                                       {"per_class", mj["per_class"]}};
    summary["splits"] = rep.splits;
    summary["classes"] = rep.class_names;
    summary["excluded_classes"] = rep.excluded_classes;
    writeJsonFile(a->out + "/summary.json", summary);
    if (a->json) printJson(summary);
  });
}

}  // namespace mop::cli
