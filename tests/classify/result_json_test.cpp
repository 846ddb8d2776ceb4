// The categorization experiment's result types read their own JSON back (what `mop report`
// reads): CategorizationExperimentResult (categorization.json), ProtocolConfusions
// (confusion.json), the ROC curves (roc.json), LearningCurve (curve_*.json),
// CategorizationSummary (summary.json), RealMosdResult ("real") and the learn types inside.
// toJson → fromJson → toJson gives the same document; older, newer and broken files are
// refused with an IoError naming the file.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "mop/classify/categorization_experiment.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "synthetic_table.hpp"

using namespace mop;
using namespace mop::classify;

namespace {

// The same document, numbers within 1e-12.
void expectJsonNear(const Json& a, const Json& b, const std::string& path = "") {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    if (!(std::isnan(x) && std::isnan(y))) {
      EXPECT_NEAR(x, y, 1e-12) << path;
    }
    return;
  }
  ASSERT_EQ(a.type_name(), b.type_name()) << path << ": " << a.dump() << " vs " << b.dump();
  if (a.is_object()) {
    ASSERT_EQ(a.size(), b.size()) << path << ": " << a.dump() << " vs " << b.dump();
    for (const auto& [k, v] : a.items()) {
      ASSERT_TRUE(b.contains(k)) << path << "." << k;
      expectJsonNear(v, b.at(k), path + "." + k);
    }
  } else if (a.is_array()) {
    ASSERT_EQ(a.size(), b.size()) << path;
    for (std::size_t i = 0; i < a.size(); ++i)
      expectJsonNear(a[i], b[i], path + "[" + std::to_string(i) + "]");
  } else {
    EXPECT_EQ(a, b) << path;
  }
}

// A small experiment with curves (as categorization_experiment_test.cpp runs it), once.
const CategorizationExperimentResult& smallRun() {
  static const CategorizationExperimentResult r = [] {
    test::SyntheticTableOptions so;
    so.classes = 3;
    so.objects = 3;
    so.views = 6;
    CategorizationExperimentOptions o;
    o.protocol = test::quickProtocolOptions();
    o.protocol.splits = 2;
    o.protocol.split.train_objects = 2;
    o.curve_objects = {1, 2};
    o.curve_views = {1, 2};
    o.curve_repetitions = 1;
    ProgressOptions quiet;
    quiet.quiet = true;
    return runCategorizationExperiment(test::syntheticTable(so), o, nullptr, quiet);
  }();
  return r;
}

// A real-data result with every part: two modes, the ESF peer, a domain gap, predictions, and a
// class without samples (NaN per-class accuracy, null in the JSON).
RealMosdResult realResult() {
  RealMosdResult r;
  r.classes = {"boxes", "cylinders", "spheres"};
  r.training_categories = {{"boxes", {"books"}}, {"cylinders", {"cans", "cups"}}, {"spheres", {}}};
  r.mode = "2d+3d";
  for (const std::string m : {"3d", "2d+3d"}) {
    learn::ConfusionMatrix cm(3);
    cm.add(0, 0);
    cm.add(0, 1);
    cm.add(1, 1);
    if (m == "3d") cm.add(1, 0);
    r.modes.emplace(m, cm);
  }
  learn::ConfusionMatrix d2(3);
  d2.add(0, 0);
  d2.add(1, 0);
  r.descriptors.emplace("d2", d2);
  r.esf_svm.emplace(3);
  r.esf_svm->add(0, 1);
  r.esf_svm->add(1, 1);
  r.domain_gap["d2"] = {0.125, 0.7, 10, 4};
  r.mean_mmd2 = 0.0625;
  r.training_views = 40;
  r.training_objects = 6;
  r.excluded_failed_training_views = 1;
  for (int i = 0; i < 4; ++i) {
    RealMosdPrediction p;
    p.view = "v" + std::to_string(i);
    p.truth = i < 2 ? "boxes" : "cylinders";
    p.modes = {{"3d", {"boxes", 0.25 * i}}, {"2d+3d", {"cylinders", 1.0 / 3.0}}};
    p.esf_svm = i == 0 ? "" : "cylinders";
    r.predictions.push_back(p);
  }
  return r;
}

// `j` as a file holds it (NaN becomes null).
Json viaText(const Json& j) { return Json::parse(j.dump()); }

// `read(doc)` throws an IoError whose path names `file`.
void expectRefused(const std::function<void(const Json&)>& read, const Json& doc,
                   const std::string& file, const std::string& what) {
  try {
    read(doc);
    ADD_FAILURE() << what << ": accepted";
  } catch (const IoError& e) {
    EXPECT_NE(e.path().find(file), std::string::npos) << what << ": " << e.what();
  }
}

}  // namespace

TEST(ResultJson, CategorizationResultRoundTrips) {
  CategorizationExperimentResult r = smallRun();
  r.real = realResult();
  const Json doc = viaText(r.toJson({{"features", "table.mopfeat"}, {"quick", true}}));
  const auto back = CategorizationExperimentResult::fromJson(doc, "categorization.json");
  expectJsonNear(viaText(back.toJson()), doc);
  EXPECT_EQ(back.provenance, (Json{{"features", "table.mopfeat"}, {"quick", true}}));
  EXPECT_EQ(back.report.class_names, r.report.class_names);
  EXPECT_EQ(back.report.splits, 2);
  for (const auto& [m, acc] : r.report.mode_accuracy) {
    EXPECT_DOUBLE_EQ(back.report.mode_accuracy.at(m).mean, acc.mean) << m;
    EXPECT_EQ(back.report.mode_accuracy.at(m).n, acc.n) << m;
    EXPECT_DOUBLE_EQ(back.report.mode_roc.at(m).auc, r.report.mode_roc.at(m).auc) << m;
    EXPECT_TRUE(back.report.mode_roc.at(m).points.empty()) << m;  // they are in roc.json
  }
  EXPECT_TRUE(back.report.mode_confusion.empty());  // confusion.json has them
  ASSERT_EQ(back.curves.size(), 2u);
  EXPECT_EQ(back.curves[1].parameter, LearningCurve::Parameter::kTrainViews);
  ASSERT_TRUE(back.real.has_value());
  EXPECT_EQ(back.real->modes.at("3d").counts(), r.real->modes.at("3d").counts());
  // The summary the result derives reads back to itself too.
  const Json summary = viaText(r.summaryJson());
  expectJsonNear(viaText(CategorizationSummary::fromJson(summary, "summary.json").toJson()),
                 summary);
  EXPECT_TRUE(summary.contains("real"));
  // Without curves and real run: neither is invented on the way back.
  CategorizationExperimentResult bare = smallRun();
  bare.curves.clear();
  const Json bj = bare.toJson();
  const auto bb = CategorizationExperimentResult::fromJson(bj, "categorization.json");
  EXPECT_TRUE(bb.curves.empty());
  EXPECT_FALSE(bb.real.has_value());
  expectJsonNear(bb.toJson(), bj);
}

TEST(ResultJson, WrittenFilesReadBack) {
  const CategorizationExperimentResult& r = smallRun();
  TempDir dir;
  r.write(dir.path(), {{"features", "table.mopfeat"}});
  const auto path = [&](const std::string& f) { return dir.path() + "/" + f; };

  const Json cj = readJsonFile(path("confusion.json"));
  const ProtocolConfusions c = ProtocolConfusions::fromJson(cj, "confusion.json");
  expectJsonNear(c.toJson(), cj);
  EXPECT_EQ(c.class_names, r.report.class_names);
  ASSERT_EQ(c.modes.size(), r.report.mode_confusion.size());
  for (const auto& [m, cm] : r.report.mode_confusion)
    EXPECT_EQ(c.modes.at(m).counts(), cm.counts());
  EXPECT_EQ(c.descriptors.size(), r.report.descriptor_confusion.size());
  EXPECT_TRUE(c.peers.empty());

  const Json rj = readJsonFile(path("roc.json"));
  const auto roc = ProtocolReport::rocFromJson(rj, "roc.json");
  ASSERT_EQ(roc.size(), r.report.mode_roc.size());
  Json rback = Json::object();
  for (const auto& [m, rc] : roc) {
    rback[m] = rc.toJson();
    ASSERT_EQ(rc.points.size(), r.report.mode_roc.at(m).points.size()) << m;
    EXPECT_DOUBLE_EQ(rc.points[1].tpr, r.report.mode_roc.at(m).points[1].tpr) << m;
    EXPECT_TRUE(std::isnan(rc.points[1].threshold)) << m;  // only in roc_<mode>.csv
  }
  expectJsonNear(rback, rj);

  for (const LearningCurve& lc : r.curves) {
    const std::string f = "curve_" + lc.parameterName() + ".json";
    const Json j = readJsonFile(path(f));
    const LearningCurve back = LearningCurve::fromJson(j, f);
    expectJsonNear(back.toJson(), j);
    EXPECT_EQ(back.parameter, lc.parameter);
    ASSERT_EQ(back.points.size(), lc.points.size());
    EXPECT_EQ(back.points.back().value, lc.points.back().value);
  }

  const Json sj = readJsonFile(path("summary.json"));
  ASSERT_TRUE(CategorizationSummary::recognizes(sj));
  const CategorizationSummary s = CategorizationSummary::fromJson(sj, "summary.json");
  expectJsonNear(s.toJson(), sj);
  EXPECT_EQ(s.splits, 2);
  EXPECT_TRUE(s.real.is_null());
  for (const auto& [m, roc_m] : r.report.mode_roc) EXPECT_DOUBLE_EQ(s.mode_eer.at(m), roc_m.eer);

  const Json full = readJsonFile(path("categorization.json"));
  expectJsonNear(CategorizationExperimentResult::fromJson(full, "categorization.json").toJson(),
                 full);
}

TEST(ResultJson, RealMosdResultRoundTrips) {
  const RealMosdResult r = realResult();
  const Json j = viaText(r.toJson());
  EXPECT_TRUE(j["per_class"]["spheres"].is_null());  // no sphere was shown: NaN
  const RealMosdResult back = RealMosdResult::fromJson(j, "categorization.json: real");
  expectJsonNear(viaText(back.toJson()), j);
  expectJsonNear(RealMosdResult::fromJson(r.toJson(), "real").toJson(), r.toJson());
  EXPECT_EQ(back.mode, "2d+3d");
  ASSERT_TRUE(back.esf_svm.has_value());
  EXPECT_EQ(back.esf_svm->counts(), r.esf_svm->counts());
  EXPECT_DOUBLE_EQ(back.domain_gap.at("d2").sigma, 0.7);
  ASSERT_EQ(back.descriptors.count("d2"), 1u);
  EXPECT_EQ(back.descriptors.at("d2").counts(), r.descriptors.at("d2").counts());
  // A file written before the per-descriptor results reads with none.
  Json older = j;
  older.erase("descriptors");
  EXPECT_TRUE(RealMosdResult::fromJson(older, "real").descriptors.empty());
  ASSERT_EQ(back.predictions.size(), 4u);
  EXPECT_TRUE(back.predictions[0].esf_svm.empty());
  EXPECT_EQ(back.predictions[3].esf_svm, "cylinders");
  EXPECT_DOUBLE_EQ(back.predictions[2].modes.at("3d").second, 0.5);
  // Without the peer: none on the way back.
  RealMosdResult np = r;
  np.esf_svm.reset();
  for (auto& p : np.predictions) p.esf_svm.clear();
  EXPECT_FALSE(RealMosdResult::fromJson(np.toJson(), "real").esf_svm.has_value());
}

TEST(ResultJson, OlderNewerAndBrokenFilesAreRefusedNamingTheFile) {
  CategorizationExperimentResult r = smallRun();
  r.real = realResult();
  const Json doc = r.toJson();
  const auto readCat = [](const Json& j) {
    CategorizationExperimentResult::fromJson(j, "out/categorization.json");
  };
  const std::string file = "categorization.json";
  const std::string mode = r.report.mode_accuracy.begin()->first;
  const std::string desc = r.report.descriptor_accuracy.begin()->first;
  const std::vector<std::pair<std::string, std::function<void(Json&)>>> broken = {
      {"no format (an older mop)", [](Json& j) { j.erase("format"); }},
      {"another format", [](Json& j) { j["format"] = "mop-active-experiment"; }},
      {"version 2", [](Json& j) { j["version"] = 2; }},
      {"another experiment", [](Json& j) { j["experiment"] = "active"; }},
      {"no modes", [](Json& j) { j.erase("modes"); }},
      {"accuracy not a number", [&](Json& j) { j["modes"][mode]["accuracy"] = "high"; }},
      {"descriptor without n", [&](Json& j) { j["descriptors"][desc].erase("n"); }},
      {"per_class not an object", [&](Json& j) { j["modes"][mode]["per_class"] = 1; }},
      {"no splits", [](Json& j) { j.erase("splits"); }},
      {"curve under another name",
       [](Json& j) { j["learning_curves"]["train_objects"]["parameter"] = "train_views"; }},
      {"curve of an unknown parameter",
       [](Json& j) { j["learning_curves"]["train_objects"]["parameter"] = "words"; }},
      {"curve without points", [](Json& j) { j["learning_curves"]["train_views"]["points"] = {}; }},
      {"real mode not among its modes", [](Json& j) { j["real"]["mode"] = "2d"; }},
      {"real accuracy disagreeing with its counts",
       [](Json& j) { j["real"]["modes"]["3d"]["accuracy"] = 0.99; }},
      {"real confusion with a missing row",
       [](Json& j) { j["real"]["modes"]["3d"]["confusion"]["counts"].erase(0); }},
      {"real confusion over other classes",
       [](Json& j) { j["real"]["modes"]["3d"]["confusion"]["classes"][0] = "cones"; }},
      {"real views disagreeing with the predictions", [](Json& j) { j["real"]["views"] = 5; }},
      {"real prediction without a mode", [](Json& j) { j["real"]["predictions"][1].erase("3d"); }},
      {"real unknown peer", [](Json& j) { j["real"]["peers"]["pcl_vfh_knn"] = Json::object(); }},
  };
  for (const auto& [what, corrupt] : broken) {
    Json bad = doc;
    corrupt(bad);
    expectRefused(readCat, bad, file, what);
  }
  try {
    Json old = doc;
    old.erase("format");
    readCat(old);
    ADD_FAILURE() << "no format: accepted";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("mop experiment categorization"), std::string::npos);
  }

  // The files next to it.
  const Json cj = r.report.confusions().toJson();
  const auto readConf = [](const Json& j) {
    ProtocolConfusions::fromJson(j, "out/confusion.json");
  };
  const std::vector<std::pair<std::string, std::function<void(Json&)>>> conf = {
      {"not an object", [](Json& j) { j = Json::array(); }},
      {"a missing row", [&](Json& j) { j["modes"][mode]["counts"].erase(0); }},
      {"a negative count", [&](Json& j) { j["descriptors"][desc]["counts"][0][0] = -1; }},
      {"other classes", [&](Json& j) { j["descriptors"][desc]["classes"][0] = "cones"; }},
      {"accuracy disagreeing", [&](Json& j) { j["modes"][mode]["normalized_accuracy"] = 2; }},
      {"no classes", [&](Json& j) { j["modes"][mode]["classes"] = Json::array(); }},
  };
  for (const auto& [what, corrupt] : conf) {
    Json bad = cj;
    corrupt(bad);
    expectRefused(readConf, bad, "confusion.json", what);
  }
  const Json rj = r.report.rocJson();
  const auto readRoc = [](const Json& j) { ProtocolReport::rocFromJson(j, "out/roc.json"); };
  const std::vector<std::pair<std::string, std::function<void(Json&)>>> roc = {
      {"no mode", [](Json& j) { j = Json::object(); }},
      {"fpr and tpr of different length", [&](Json& j) { j[mode]["tpr"].erase(0); }},
      {"a point outside [0, 1]", [&](Json& j) { j[mode]["fpr"][1] = 1.5; }},
      {"no auc", [&](Json& j) { j[mode].erase("auc"); }},
  };
  for (const auto& [what, corrupt] : roc) {
    Json bad = rj;
    corrupt(bad);
    expectRefused(readRoc, bad, "roc.json", what);
  }
  const Json sj = r.summaryJson();
  const auto readSummary = [](const Json& j) {
    CategorizationSummary::fromJson(j, "out/summary.json");
  };
  const std::vector<std::pair<std::string, std::function<void(Json&)>>> summary = {
      {"not a summary", [](Json& j) { j.erase("descriptors"); }},
      {"no peers", [](Json& j) { j.erase("peers"); }},
      {"a mode without eer", [&](Json& j) { j["modes"][mode].erase("eer"); }},
      {"splits not a number", [](Json& j) { j["splits"] = "two"; }},
  };
  for (const auto& [what, corrupt] : summary) {
    Json bad = sj;
    corrupt(bad);
    expectRefused(readSummary, bad, "summary.json", what);
  }
}
