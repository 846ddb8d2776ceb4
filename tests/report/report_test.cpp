// mop::report on constructed experiment outputs with known values: the figures exist and decode,
// the HTML references them and shows the table values, bad input gives an error naming the
// file and leaves no report folder behind.

#include "mop/report/report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "mop/active/viz.hpp"
#include "mop/active/world.hpp"
#include "mop/classify/categorization_experiment.hpp"
#include "mop/core/files.hpp"
#include "mop/core/json.hpp"
#include "mop/report/plotter.hpp"
#include "mop/scene/evaluate_segmentation.hpp"
#include "mop/segment/inhand_experiment.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using mop::Json;

namespace {

const std::vector<std::string> kClasses = {"binders", "bottles", "cups", "drink_cartons"};

std::map<std::string, mop::learn::MeanStd> perClass(const std::vector<double>& v) {
  std::map<std::string, mop::learn::MeanStd> pc;
  for (std::size_t i = 0; i < kClasses.size(); ++i) pc[kClasses[i]] = {v[i], 0.01, 0};
  return pc;
}

mop::learn::ConfusionMatrix confusion(const std::vector<std::vector<double>>& counts) {
  mop::learn::ConfusionMatrix cm(static_cast<int>(kClasses.size()));
  for (std::size_t i = 0; i < counts.size(); ++i)
    for (std::size_t k = 0; k < counts[i].size(); ++k)
      cm.add(static_cast<int>(i), static_cast<int>(k), counts[i][k]);
  return cm;
}

// A categorization output with known values, written by `mop experiment categorization`'s own
// result type (categorization.json, summary.json, confusion.json, roc.json, the CSV twins) and
// a train_views learning curve only.
void writeCategorization(const fs::path& d) {
  using mop::learn::MeanStd;
  fs::create_directories(d);
  mop::classify::CategorizationExperimentResult cat;
  mop::classify::ProtocolReport& rep = cat.report;
  rep.class_names = kClasses;
  rep.splits = 5;
  struct Mode {
    std::string name;
    MeanStd acc;
    double eer, auc;
    std::vector<double> per_class;
  };
  for (const Mode& m : {Mode{"2d", {0.521, 0.107, 5}, 0.247, 0.81, {0.1, 0.2, 0.3, 0.4}},
                        Mode{"3d", {0.625, 0.080, 5}, 0.165, 0.88, {0.5, 0.6, 0.7, 0.8}},
                        Mode{"2d+3d", {0.482, 0.165, 5}, 0.206, 0.85, {0.9, 0.05, 0.55, 0.45}}}) {
    rep.mode_accuracy[m.name] = m.acc;
    rep.mode_per_class[m.name] = perClass(m.per_class);
    mop::learn::RocCurve roc;
    roc.points = {{HUGE_VAL, 0.0, 0.0}, {0.9, 0.1, 0.6}, {0.5, 0.3, 0.8}, {0.1, 1.0, 1.0}};
    roc.eer = m.eer;
    roc.auc = m.auc;
    rep.mode_roc[m.name] = roc;
  }
  rep.descriptor_accuracy = {{"phog", {0.636, 0.024, 5}}, {"d2", {0.681, 0.063, 5}}};
  rep.descriptor_per_class = {{"phog", perClass({0.11, 0.22, 0.33, 0.44})},
                              {"d2", perClass({0.66, 0.77, 0.88, 0.99})}};
  rep.peer_accuracy = {{"pcl_esf_svm", {0.723, 0.033, 5}}};
  rep.peer_per_class = {{"pcl_esf_svm", perClass({0.7, 0.7, 0.7, 0.8})}};
  const auto c1 = confusion({{8, 2, 0, 0}, {1, 9, 0, 0}, {0, 0, 10, 0}, {0, 5, 0, 5}});
  const auto c2 = confusion({{10, 0, 0, 0}, {0, 7, 3, 0}, {0, 4, 6, 0}, {2, 0, 0, 8}});
  rep.mode_confusion = {{"2d", c1}, {"3d", c2}, {"2d+3d", c1}};
  rep.descriptor_confusion = {{"phog", c2}, {"d2", c1}};
  rep.peer_confusion = {{"pcl_esf_svm", c2}};
  mop::classify::LearningCurve curve;
  curve.parameter = mop::classify::LearningCurve::Parameter::kTrainViews;
  curve.class_names = kClasses;
  for (int v : {1, 3, 6}) {
    mop::classify::LearningCurve::Point p;
    p.value = v;
    p.repetitions = 2;
    for (const std::string m : {"2d", "3d", "2d+3d"}) {
      p.mode_accuracy[m] = {0.1 * v, 0.02, 2};
      p.mode_per_class[m] = perClass({0.1 * v, 0.05 * v, 0.08 * v, 0.12 * v});
    }
    curve.points.push_back(p);
  }
  cat.curves = {curve};
  cat.timing = {{"protocol", {12.5, true}}, {"curve_train_views", {3.25, false}}};
  cat.write(d.string(), {{"quick", true}});
  mop::writeTextAtomic((d / "features.mopfeat").string(), "not read by the report");
}

// `mop experiment active|rotation|vtm` outputs, written by mop::active's own result types.
void writeActive(const fs::path& d) {
  using mop::active::deg2rad;
  fs::create_directories(d);
  const Json world = {{"world", "box"}, {"objects", 2}, {"object_names", {"box0", "box1"}}};
  const std::vector<std::string> names = {"box0", "box1"};
  mop::active::ActiveExperimentResult a;
  a.world = world;
  a.names = names;
  a.keyframes = 40;
  a.trials_per_object = 8;
  a.iterations = 2;
  for (const std::string n : {"pf+planned", "pf+random", "knn+planned+boost"}) {
    mop::active::ConditionResult c;
    c.name = n;
    c.trials = 16;
    c.accuracy = {0.5, 0.75, 0.94};
    c.mean_entropy = {2.0, 1.0, 0.25};
    c.log_loss = {1.5, 0.75, 0.123};
    c.confusion = Eigen::MatrixXi(2, 2);
    c.confusion << 8, 0, 1, 7;
    for (int t = 0; t < 16; ++t)  // 2 objects × 8 trials, object by object
      c.viewpoints.push_back({{deg2rad(10.0 + t), deg2rad(180.0)},
                              {deg2rad(40.0), deg2rad(200.0 + t)},
                              {deg2rad(70.0), deg2rad(250.0)}});
    a.conditions.push_back(c);
  }
  mop::writeJsonFile((d / "active.json").string(), a.toJson());
  mop::active::RotationExperimentResult r;
  r.world = world;
  r.names = names;
  r.offsets_deg = {-30, 0, 60};
  r.accuracy = {{"pf+planned", {0.25, 1.0, 0.5}}, {"knn+random", {0.0, 0.5, 0.125}}};
  mop::writeJsonFile((d / "rotation.json").string(), r.toJson());
  mop::active::VtmExperimentResult v;
  v.world = world;
  v.names = names;
  v.match_threshold = 0.25;
  v.verify_threshold = 0.15;
  Eigen::MatrixXi c0(2, 3), c30(2, 3);
  c0 << 2, 0, 0, 1, 1, 0;
  c30 << 1, 0, 1, 1, 0, 1;
  v.offsets = {{0, 0.75, c0}, {30, 0.25, c30}};
  mop::writeJsonFile((d / "vtm.json").string(), v.toJson());
}

void writeSegmentation(const fs::path& d) {
  fs::create_directories(d);
  // `mop experiment segmentation`'s result type writes it.
  mop::segment::InHandSummary g;
  g.views = 4;
  g.failed = 0;
  g.mean_iou = 0.9125;
  g.median_iou = 0.95;
  g.min_iou = 0.8;
  g.fraction_iou_ge_0_9 = 0.75;
  g.mean_ms = 9.5;
  mop::segment::InHandExperimentResult seg;
  seg.source = "synthetic";
  seg.all = g;
  seg.groups = {{"synthetic-hand", g}};
  mop::writeJsonFile((d / "segmentation_inhand.json").string(), seg.toJson());
  cv::Mat img(60, 160, CV_8UC3, cv::Scalar(0, 128, 255));
  cv::imwrite((d / "segmentation_inhand_examples.png").string(), img);
  // `mop eval-seg --json`'s document, by its result type.
  mop::scene::SegmentationScore sub;
  sub.objects = 10;
  sub.found = 9;
  sub.candidates = 12;
  sub.correct_candidates = 9;  // precision 0.75
  sub.over_segmented = 1;
  sub.sum_iou = 8.125;  // mean IoU 0.8125
  sub.ms = 450;
  sub.clouds = 3;  // 150 ms per cloud
  mop::scene::SegmentationEvaluation ev;
  ev.ours.summary = {{"boxes", sub}, {"all", sub}};
  ev.peers["pcl_euclidean"].summary = {{"all", sub}};
  mop::writeJsonFile((d / "evalseg.json").string(), ev.toJson());
}

std::string slurp(const fs::path& p) { return mop::readTextFile(p.string()); }

void expectPng(const fs::path& p) {
  ASSERT_TRUE(fs::exists(p)) << p;
  const cv::Mat img = cv::imread(p.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty()) << p << " does not decode";
  EXPECT_GE(img.cols, 300) << p;
  EXPECT_GE(img.rows, 200) << p;
  // Non-trivial: not a single colour.
  cv::Scalar mean, sd;
  cv::meanStdDev(img, mean, sd);
  EXPECT_GT(sd[0] + sd[1] + sd[2], 5.0) << p;
}

bool haveMatplotlib() {
  return fs::exists("/usr/bin/python3") &&
         std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") == 0;
}

#define REQUIRE_MATPLOTLIB()                                                             \
  do {                                                                                   \
    if (!haveMatplotlib()) GTEST_SKIP() << "/usr/bin/python3 with matplotlib not found"; \
  } while (0)

// No leftovers (temporary or old report folders) next to `out`.
void expectNoTemporaries(const fs::path& parent) {
  for (const auto& e : fs::directory_iterator(parent))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

}  // namespace

TEST(Report, CategorizationFiguresTablesAndHtml) {
  REQUIRE_MATPLOTLIB();
  mop::TempDir tmp("report_cat");
  const fs::path in = fs::path(tmp.path()) / "in", out = fs::path(tmp.path()) / "out";
  writeCategorization(in / "categorization");
  const mop::report::Report r = mop::report::writeReport(in.string(), out.string());
  ASSERT_EQ(r.sections.size(), 1u);
  EXPECT_EQ(r.sections[0].experiment, "categorization");
  EXPECT_EQ(r.sections[0].dir, "categorization");
  for (const char* id :
       {"categorization_roc", "categorization_confusion_modes",
        "categorization_confusion_descriptors", "categorization_confusion_peers",
        "categorization_table3_bars", "categorization_curve_train_views",
        "categorization_curve_views_symmetric", "categorization_curve_views_asymmetric"})
    expectPng(out / "figures" / (std::string(id) + ".png"));
  const std::string html = slurp(out / "report.html");
  EXPECT_NE(html.find("src=\"figures/categorization_roc.png\""), std::string::npos);
  EXPECT_NE(html.find("src=\"figures/categorization_confusion_modes.png\""), std::string::npos);
  // Table 3: the 3D mode's mean ± std and EER, a descriptor, the peer; Table 4 per-class values.
  EXPECT_NE(html.find("62.5 ± 8.0"), std::string::npos);
  EXPECT_NE(html.find("16.5"), std::string::npos);
  EXPECT_NE(html.find("63.6 ± 2.4"), std::string::npos);
  EXPECT_NE(html.find("72.3 ± 3.3"), std::string::npos);
  EXPECT_NE(html.find("Table 4"), std::string::npos);
  EXPECT_NE(html.find("<td class=\"best\">90.0</td>"), std::string::npos);  // binders, 2D+3D
  EXPECT_NE(html.find("Fig. 16"), std::string::npos);
  EXPECT_NE(html.find("mop experiment categorization"), std::string::npos);
  // The absent Fig. 19 curve is an explicit skipped line, the unused file is listed.
  EXPECT_NE(html.find("skipped: learning curve Fig. 19"), std::string::npos);
  EXPECT_NE(html.find("skipped: real mOSD"), std::string::npos);
  // timing.json is read: each phase's compute time, not an unused file.
  EXPECT_NE(html.find("compute time [s] (timing.json): curve_train_views 3.2, protocol 12.5 "
                      "(partly kept from an earlier run), total 15.8"),
            std::string::npos);
  EXPECT_EQ(html.find("not used by the report (not an experiment output the report reads): "
                      "timing.json"),
            std::string::npos);
  // The plotting data is kept: the ROC points and the row-normalised confusion matrix.
  const Json roc = mop::readJsonFile((out / "data" / "categorization_roc.json").string());
  const Json& s0 = roc["figure"]["panels"][0]["series"][0];
  EXPECT_EQ(s0["x"].size(), 4u);
  EXPECT_DOUBLE_EQ(s0["y"][1].get<double>(), 0.6);
  const Json cm =
      mop::readJsonFile((out / "data" / "categorization_confusion_modes.json").string());
  // Panel 0 is 2D+3D (Fig. 18: combined left); row 3 = {0, 5, 0, 5} → {0, .5, 0, .5}.
  EXPECT_DOUBLE_EQ(cm["figure"]["panels"][0]["values"][3][1].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(cm["figure"]["panels"][0]["values"][0][0].get<double>(), 0.8);
  EXPECT_TRUE(fs::exists(out / "data" / "plot.py"));
  // The index names the thesis counterparts.
  const Json idx = mop::readJsonFile((out / "report.json").string());
  EXPECT_EQ(idx["format"], "mop-report");
  bool fig16 = false;
  for (const auto& c : idx["thesis_coverage"])
    if (c["ref"] == "Fig. 16")
      fig16 = c["shown_by"].size() == 1 && c["shown_by"][0] == "categorization_roc";
  EXPECT_TRUE(fig16);
  expectNoTemporaries(tmp.path());
}

TEST(Report, CategorizationSummaryAloneGivesTable3) {
  // A folder with only summary.json (scripts keep just it): Table 3 and its chart from it, the
  // rest named as skipped; a summary.json of another shape next to categorization.json is an
  // error naming it.
  mop::TempDir tmp("report_summary");
  const fs::path full = fs::path(tmp.path()) / "full", in = fs::path(tmp.path()) / "in";
  writeCategorization(full);
  fs::create_directories(in / "cat");
  fs::copy_file(full / "summary.json", in / "cat" / "summary.json");
  const mop::report::Report r = mop::report::collectReport(in.string());
  ASSERT_EQ(r.sections.size(), 1u);
  const auto& s = r.sections[0];
  ASSERT_EQ(s.tables.size(), 1u);
  EXPECT_EQ(s.tables[0].id, "categorization_table3");
  EXPECT_EQ(s.tables[0].sources, std::vector<std::string>{"cat/summary.json"});
  bool row3d = false;
  for (const auto& row : s.tables[0].rows)
    row3d = row3d || (row[0] == "3D" && row[3] == "62.5 ± 8.0" && row[4] == "16.5");
  EXPECT_TRUE(row3d);
  ASSERT_EQ(s.figures.size(), 1u);
  EXPECT_EQ(s.figures[0].id, "categorization_table3_bars");
  std::string skipped;
  for (const auto& k : s.skipped) skipped += k + "\n";
  for (const char* what : {"Table 4", "Fig. 16", "Fig. 17, 18", "Fig. 19", "Fig. 20", "real mOSD"})
    EXPECT_NE(skipped.find(what), std::string::npos) << what << " in\n" << skipped;

  fs::copy_file(full / "categorization.json", in / "cat" / "categorization.json");
  mop::writeJsonFile((in / "cat" / "summary.json").string(), Json{{"modes", 1}});
  try {
    mop::report::collectReport(in.string());
    FAIL() << "no error";
  } catch (const mop::IoError& e) {
    EXPECT_NE(e.path().find("summary.json"), std::string::npos) << e.what();
  }
  // A summary with a malformed value is an error naming the file and the entry.
  Json bad = mop::readJsonFile((full / "summary.json").string());
  bad["descriptors"]["phog"]["accuracy"] = "high";
  mop::writeJsonFile((in / "cat" / "summary.json").string(), bad);
  try {
    mop::report::collectReport(in.string());
    FAIL() << "no error";
  } catch (const mop::IoError& e) {
    EXPECT_NE(e.path().find("summary.json: descriptors.phog"), std::string::npos) << e.what();
  }
}

TEST(Report, ActiveRotationVtmSegmentationEvalSeg) {
  REQUIRE_MATPLOTLIB();
  mop::TempDir tmp("report_act");
  const fs::path in = fs::path(tmp.path()) / "in";
  writeActive(in / "active");
  writeSegmentation(in / "seg");
  const mop::report::Report r = mop::report::writeReport(in.string(), (in / "report").string());
  std::set<std::string> kinds;
  for (const auto& s : r.sections) kinds.insert(s.experiment);
  EXPECT_EQ(kinds,
            (std::set<std::string>{"active", "rotation", "vtm", "segmentation", "eval-seg"}));
  const fs::path out = in / "report";
  for (const char* id :
       {"active_accuracy", "active_entropy", "active_log_loss", "active_viewpoints",
        "active_accuracy_per_object", "rotation_accuracy", "vtm_confusion_p0", "vtm_confusion_p30",
        "vtm_accuracy_vs_rotation", "segmentation_iou", "evalseg_iou_evalseg"})
    expectPng(out / "figures" / (std::string(id) + ".png"));
  // The experiment's own example mosaic is carried over unchanged in size.
  const cv::Mat ex = cv::imread((out / "figures" / "segmentation_examples.png").string());
  EXPECT_EQ(ex.cols, 160);
  EXPECT_EQ(ex.rows, 60);
  const std::string html = slurp(out / "report.html");
  EXPECT_NE(html.find("<td>0.94</td>"), std::string::npos);  // active accuracy after the last view
  EXPECT_NE(html.find("0.250"), std::string::npos);  // active entropy at the end / VTM accuracy
  EXPECT_NE(html.find("<td>0.123</td>"), std::string::npos);  // active log loss at the end
  EXPECT_NE(html.find("0.912"), std::string::npos);  // segmentation mean IoU (0.9125 → 3 digits)
  EXPECT_NE(html.find("0.812"), std::string::npos);  // eval-seg mean IoU
  EXPECT_NE(html.find("Fig. 43"), std::string::npos);
  EXPECT_NE(html.find("Fig. 45"), std::string::npos);
  EXPECT_NE(html.find("Fig. 33"), std::string::npos);
  // Fig. 48 data: per-object accuracy from the confusion {{8, 0}, {1, 7}} of pf+planned.
  const Json po = mop::readJsonFile((out / "data" / "active_accuracy_per_object.json").string());
  EXPECT_EQ(po["figure"]["panels"][0]["groups"][0]["label"], "pf+planned");
  EXPECT_DOUBLE_EQ(po["figure"]["panels"][0]["groups"][0]["values"][1].get<double>(), 7.0 / 8.0);
  // Fig. 49: one panel per object with its 8 trials × 3 viewpoints.
  const Json vp = mop::readJsonFile((out / "data" / "active_viewpoints.json").string());
  ASSERT_EQ(vp["figure"]["panels"].size(), 2u);
  EXPECT_EQ(vp["figure"]["panels"][1]["x"].size(), 24u);
  EXPECT_EQ(vp["figure"]["panels"][1]["title"], "box1");
  // A second run replaces the report and does not read the previous one.
  const mop::report::Report r2 = mop::report::writeReport(in.string(), out.string());
  EXPECT_EQ(r2.sections.size(), r.sections.size());
  expectNoTemporaries(in);
}

TEST(Report, ResultsWithoutTheirFormatOrVersionAreErrorsNamingTheFile) {
  // Each experiment result the report reads: without "format" (an older mop), with another
  // format, with another version — an IoError naming the file; no report is written.
  const std::vector<std::pair<std::string, std::string>> files = {
      {"categorization/categorization.json", "mop experiment categorization"},
      {"active/active.json", "mop experiment active"},
      {"active/rotation.json", "mop experiment rotation"},
      {"active/vtm.json", "mop experiment vtm"},
      {"segmentation/segmentation_inhand.json", "mop experiment segmentation"},
      {"segmentation/evalseg.json", "mop eval-seg"}};
  for (const auto& [file, writer] : files) {
    for (int variant = 0; variant < 3; ++variant) {
      mop::TempDir tmp("report_format");
      const fs::path in = fs::path(tmp.path()) / "in", out = fs::path(tmp.path()) / "out";
      writeCategorization(in / "categorization");
      writeActive(in / "active");
      writeSegmentation(in / "segmentation");
      ASSERT_NO_THROW(mop::report::collectReport(in.string())) << file;
      const std::string path = (in / file).string();
      Json j = mop::readJsonFile(path);
      if (variant == 0) j.erase("format");
      if (variant == 1) j["format"] = "mop-something-else";
      if (variant == 2) j["version"] = 2;
      mop::writeJsonFile(path, j);
      try {
        mop::report::writeReport(in.string(), out.string());
        ADD_FAILURE() << file << " variant " << variant << ": no error";
      } catch (const mop::IoError& e) {
        EXPECT_NE(e.path().find(fs::path(file).filename().string()), std::string::npos) << e.what();
        const std::string what = e.what();
        if (variant == 0) {
          EXPECT_NE(what.find("older mop"), std::string::npos) << what;
          EXPECT_NE(what.find(writer), std::string::npos) << what;
        }
        if (variant == 2) {
          EXPECT_NE(what.find("version 2"), std::string::npos) << what;
        }
      }
      EXPECT_FALSE(fs::exists(out)) << file;
    }
  }
}

TEST(Report, MalformedJsonIsAnErrorNamingTheFileAndLeavesNoReport) {
  mop::TempDir tmp("report_bad");
  const fs::path in = fs::path(tmp.path()) / "in", out = fs::path(tmp.path()) / "out";
  writeCategorization(in / "categorization");
  writeActive(in / "active");
  const std::string bad = (in / "active" / "active.json").string();
  std::string text = slurp(bad);
  mop::writeTextAtomic(bad, text.substr(0, text.size() / 2));  // truncated
  try {
    mop::report::writeReport(in.string(), out.string());
    FAIL() << "no error";
  } catch (const mop::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("active.json"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out));
  expectNoTemporaries(tmp.path());

  // Well-formed JSON with a wrong field type: the error names the file and the field.
  writeActive(in / "active");
  Json a = mop::readJsonFile(bad);
  a["conditions"][0]["accuracy"] = "high";
  mop::writeJsonFile(bad, a);
  try {
    mop::report::collectReport(in.string());
    FAIL() << "no error";
  } catch (const mop::IoError& e) {
    EXPECT_NE(e.path().find("active.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("accuracy"), std::string::npos) << e.what();
  }
  // Inconsistent shapes: a confusion matrix with a missing row.
  fs::remove_all(in / "active");
  Json c = mop::readJsonFile((in / "categorization" / "confusion.json").string());
  c["modes"]["2d"]["counts"].erase(0);
  mop::writeJsonFile((in / "categorization" / "confusion.json").string(), c);
  EXPECT_THROW(mop::report::collectReport(in.string()), mop::IoError);
  // A phase time that is not a number: timing.json and the field are named.
  writeCategorization(in / "categorization");
  const std::string timing = (in / "categorization" / "timing.json").string();
  Json t = mop::readJsonFile(timing);
  t["phases"]["protocol"]["seconds"] = "long";
  mop::writeJsonFile(timing, t);
  try {
    mop::report::collectReport(in.string());
    FAIL() << "no error";
  } catch (const mop::IoError& e) {
    EXPECT_NE(e.path().find("timing.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("seconds"), std::string::npos) << e.what();
  }
}

TEST(Report, EmptyOrUnrecognisedDirectoryIsAnError) {
  mop::TempDir tmp("report_empty");
  const fs::path in = fs::path(tmp.path()) / "in";
  fs::create_directories(in / "sub");
  try {
    mop::report::writeReport(in.string(), (in / "report").string());
    FAIL() << "no error";
  } catch (const mop::DataError& e) {
    EXPECT_NE(std::string(e.what()).find("no experiment output"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(in / "report"));
  // JSON that is no experiment output (here: a list) is not recognised either.
  mop::writeJsonFile((in / "sub" / "other.json").string(), Json::array({1, 2}));
  EXPECT_THROW(mop::report::collectReport(in.string()), mop::DataError);
  EXPECT_THROW(mop::report::collectReport((in / "missing").string()), mop::IoError);
}

TEST(Report, UnknownFilesAreListedNotSilentlyDropped) {
  mop::TempDir tmp("report_unknown");
  const fs::path in = fs::path(tmp.path()) / "in";
  writeSegmentation(in);
  mop::writeTextAtomic((in / "broken.json").string(), "{ not json");
  mop::writeTextAtomic((in / "notes.txt").string(), "hello");
  const mop::report::Report r = mop::report::collectReport(in.string());
  std::string all;
  for (const auto& s : r.skipped) all += s + "\n";
  EXPECT_NE(all.find("broken.json: skipped: not valid JSON"), std::string::npos) << all;
  EXPECT_NE(all.find("notes.txt"), std::string::npos) << all;
  EXPECT_NE(mop::report::renderHtml(r).find("notes.txt"), std::string::npos);
}

// writeReportPage: a copy of the page one folder above the report (the demo's DIR/report.html)
// whose every image and data link resolves from where the page is.
TEST(Report, PageOutsideTheReportFolderLinksIntoIt) {
  REQUIRE_MATPLOTLIB();
  mop::TempDir tmp("report_page");
  const fs::path in = fs::path(tmp.path()) / "in", out = in / "report";
  writeCategorization(in / "categorization");
  const mop::report::Report r = mop::report::writeReport(in.string(), out.string());
  const fs::path page = in / "report.html";
  mop::report::writeReportPage(r, out.string(), page.string());
  const std::string html = slurp(page);
  int links = 0;
  for (const std::string attr : {"src=\"", "href=\""}) {
    for (std::size_t at = html.find(attr); at != std::string::npos; at = html.find(attr, at + 1)) {
      const std::size_t b = at + attr.size(), e = html.find('"', b);
      const std::string url = html.substr(b, e - b);
      if (url.empty() || url[0] == '#') continue;  // in-page anchors
      ++links;
      EXPECT_EQ(url.rfind("report/", 0), 0u) << url;
      EXPECT_TRUE(fs::exists(in / url)) << url << " does not resolve from " << page;
    }
  }
  EXPECT_GT(links, 8);
  // The report's own page keeps its links relative to its folder.
  EXPECT_NE(slurp(out / "report.html").find("src=\"figures/categorization_roc.png\""),
            std::string::npos);
  // A page path that is a folder cannot be written.
  EXPECT_THROW(mop::report::writeReportPage(r, out.string(), out.string()), mop::Error);
}

TEST(Report, ExistingForeignOutputFolderIsNotOverwritten) {
  mop::TempDir tmp("report_foreign");
  const fs::path in = fs::path(tmp.path()) / "in", out = fs::path(tmp.path()) / "out";
  writeSegmentation(in);
  fs::create_directories(out);
  mop::writeTextAtomic((out / "precious.txt").string(), "keep");
  EXPECT_THROW(mop::report::writeReport(in.string(), out.string()), mop::IoError);
  EXPECT_EQ(slurp(out / "precious.txt"), "keep");
}

TEST(Report, MissingInterpreterOrMatplotlibIsNamed) {
  mop::TempDir tmp("report_python");
  const fs::path in = fs::path(tmp.path()) / "in", out = fs::path(tmp.path()) / "out";
  writeActive(in);
  mop::report::ReportOptions o;
  o.python = (fs::path(tmp.path()) / "no-such-python3").string();
  try {
    mop::report::writeReport(in.string(), out.string(), o);
    FAIL() << "no error";
  } catch (const mop::UnavailableError& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-python3"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out));
  if (!fs::exists("/usr/bin/python3")) GTEST_SKIP() << "/usr/bin/python3 not found";
  // An interpreter without site packages cannot import matplotlib.
  const std::string wrapper = (fs::path(tmp.path()) / "python-no-site").string();
  mop::writeTextAtomic(wrapper, "#!/bin/sh\nexec /usr/bin/python3 -S \"$@\"\n");
  fs::permissions(wrapper, fs::perms::owner_all);
  o.python = wrapper;
  try {
    mop::report::writeReport(in.string(), out.string(), o);
    FAIL() << "no error";
  } catch (const mop::UnavailableError& e) {
    EXPECT_NE(std::string(e.what()).find("matplotlib"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out));
  expectNoTemporaries(tmp.path());
}

TEST(Report, OptionsAreValidated) {
  mop::report::ReportOptions o;
  o.dpi = 5;
  EXPECT_THROW(o.validate(), mop::InvalidArgument);
  o = {};
  o.max_depth = -1;
  EXPECT_THROW(o.validate(), mop::InvalidArgument);
  EXPECT_NE(mop::report::plotScript().find("def render"), std::string::npos);
}

// `mop active recognize --viz DIR` output, written by mop::active's own writers (trialJson,
// writeTrialFigures) for a constructed trial with known beliefs.
TEST(Report, RecognitionTrialBeliefsAndViewImages) {
  mop::TempDir dir;
  const fs::path d = fs::path(dir.path()) / "trial";
  const std::vector<std::string> names = {"cup_a", "cup_b", "cup_c"};
  mop::active::TrialResult tr;
  tr.true_object = 1;
  const std::vector<std::vector<double>> beliefs = {
      {0.3, 0.4, 0.3}, {0.2, 0.7, 0.1}, {0.05, 0.9, 0.05}};
  for (std::size_t i = 0; i < beliefs.size(); ++i) {
    mop::active::TrialStep st;
    st.viewpoint = {mop::active::deg2rad(30.0 + 10.0 * static_cast<double>(i)),
                    mop::active::deg2rad(200.0)};
    st.target = {mop::active::deg2rad(40.0 + 10.0 * static_cast<double>(i)),
                 mop::active::deg2rad(210.0)};
    st.probabilities = Eigen::Map<const Eigen::VectorXd>(beliefs[i].data(), 3);
    st.entropy = 0;
    for (double p : beliefs[i]) st.entropy -= p * std::log(p);
    st.decision = 1;
    st.image = cv::Mat(120, 160, CV_8UC3, cv::Scalar(40, 80, 120));
    for (int t = 0; t <= 90; t += 10)
      for (int f = 160; f <= 270; f += 10)
        st.utility.push_back({{mop::active::deg2rad(t), mop::active::deg2rad(f)}, 0.01 * (t + f)});
    tr.steps.push_back(st);
  }
  tr.views = 3;
  mop::active::writeTrialFigures(d.string(), tr, names, mop::active::ViewRegion{});
  mop::writeJsonFile((d / "trial.json").string(),
                     mop::active::trialJson(tr, names, "pf", true, false));

  // The record reads back to the same document; steps without the held object are refused.
  const Json tj = mop::active::trialJson(tr, names, "pf", true, false);
  const auto rec = mop::active::TrialRecord::fromJson(tj, "trial.json");
  EXPECT_EQ(rec.toJson(), tj);
  EXPECT_EQ(rec.object, "cup_b");
  EXPECT_TRUE(rec.correct);
  ASSERT_EQ(rec.steps.size(), 3u);
  EXPECT_DOUBLE_EQ(rec.steps[2].probabilities.at("cup_b"), 0.9);
  Json no_held = tj;
  no_held["steps"][1]["probabilities"].erase("cup_b");
  EXPECT_THROW(mop::active::TrialRecord::fromJson(no_held, "trial.json"), mop::IoError);

  const auto r = mop::report::collectReport(dir.path());
  ASSERT_EQ(r.sections.size(), 1u);
  const auto& s = r.sections[0];
  EXPECT_EQ(s.experiment, "trial");
  ASSERT_EQ(s.tables.size(), 1u);
  ASSERT_EQ(s.tables[0].rows.size(), 3u);
  // Row i: view, theta, phi, decision, entropy, P(held object) = beliefs[i][1].
  for (std::size_t i = 0; i < 3; ++i) {
    char theta[16];
    std::snprintf(theta, sizeof theta, "%.1f", 30.0 + 10.0 * static_cast<double>(i));
    EXPECT_EQ(s.tables[0].rows[i][1], theta);
    EXPECT_EQ(s.tables[0].rows[i][3], "cup_b");
    char p[16];
    std::snprintf(p, sizeof p, "%.3f", beliefs[i][1]);
    EXPECT_EQ(s.tables[0].rows[i][5], p);
  }
  ASSERT_EQ(s.figures.size(), 2u);
  EXPECT_EQ(s.figures[0].thesis, "Fig. 41");
  const auto& held = s.figures[0].spec["panels"][1]["series"][0]["y"];
  ASSERT_EQ(held.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(held[i].get<double>(), beliefs[i][1]);
  // The view images stacked: each view_NN.png plus a 20 px caption band.
  int rows = 0;
  for (int i = 0; i < 3; ++i) {
    char png[32];
    std::snprintf(png, sizeof png, "view_%02d.png", i);
    const cv::Mat v = cv::imread((d / png).string());
    ASSERT_FALSE(v.empty()) << png;
    rows += v.rows + 20;
  }
  EXPECT_EQ(s.figures[1].image.rows, rows);
  bool fig41 = false;
  for (const auto& c : r.coverage)
    if (c.ref == "Fig. 41") fig41 = !c.shown_by.empty();
  EXPECT_TRUE(fig41);

  // A trial.json without a format (an older mop) is an error naming the file.
  Json old = mop::readJsonFile((d / "trial.json").string());
  old.erase("format");
  mop::writeJsonFile((d / "trial.json").string(), old);
  try {
    mop::report::collectReport(dir.path());
    FAIL() << "expected IoError";
  } catch (const mop::IoError& e) {
    EXPECT_NE(std::string(e.what()).find((d / "trial.json").string()), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("format"), std::string::npos) << e.what();
  }
}
