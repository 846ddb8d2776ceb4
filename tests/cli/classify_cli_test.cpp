// mop train / classify / info MODEL / experiment categorization on a small simulated turntable
// dataset (3 classes × 3 objects × 4 views), and --real-mosd on mOSD learn clouds.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "mop/classify/feature_table.hpp"
#include "mop/core/files.hpp"
#include "mop/core/json.hpp"
#include "mop/io/pcd.hpp"
#include "mop/sim/household.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using mop::Json;

namespace {

// One dataset + feature file for every test of this file (rendering is the slow part).
class ClassifyCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new mop::TempDir();
    Json set = mop::sim::mpiIpaObjectSet(3, 1);
    Json kept = Json::array();
    for (const auto& o : set["objects"])
      if (std::set<std::string>{"books", "cans", "cups"}.count(o.value("category", std::string())))
        kept.push_back(o);
    set["objects"] = kept;
    mop::writeJsonFile(dir_->path() + "/set.json", set);
    dataset_ = dir_->path() + "/tt";
    features_ = dir_->path() + "/tt.mopfeat";
    const auto s = mop::test::runMop("-q synth turntable --set " + dir_->path() +
                                     "/set.json --views 4 --scale 0.5 --out " + dataset_);
    ASSERT_EQ(s.exit_code, 0) << s.err;
    const auto f = mop::test::runMop("-q features " + dataset_ + " --out " + features_);
    ASSERT_EQ(f.exit_code, 0) << f.err;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static mop::TempDir* dir_;
  static std::string dataset_, features_;
};
mop::TempDir* ClassifyCli::dir_ = nullptr;
std::string ClassifyCli::dataset_, ClassifyCli::features_;

}  // namespace

TEST_F(ClassifyCli, TrainInfoAndClassify) {
  const std::string model = dir_->path() + "/m.mopmodel";
  const auto t = mop::test::runMop("-q train " + features_ + " --quick --words 8 --out " + model);
  ASSERT_EQ(t.exit_code, 0) << t.err;
  const auto i = mop::test::runMop("info " + model + " --json");
  ASSERT_EQ(i.exit_code, 0) << i.err;
  const Json info = Json::parse(i.out);
  EXPECT_EQ(info["kind"], "model");
  EXPECT_EQ(info["default_mode"], "2d+3d");
  EXPECT_EQ(info["columns"].size(), 8u);
  const auto plain = mop::test::runMop("info " + model);
  EXPECT_EQ(plain.exit_code, 0);
  EXPECT_NE(plain.out.find("model"), std::string::npos) << plain.out;
  const auto c = mop::test::runMop("classify " + model + " " + features_ + " --json");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const Json cj = Json::parse(c.out);
  ASSERT_EQ(cj["views"].size(), 36u);
  for (const auto& v : cj["views"]) {
    EXPECT_GE(v["confidence"].get<double>(), -1.0);
    EXPECT_LE(v["confidence"].get<double>(), 1.0);
  }
  // A truncated model is an error naming the file, exit 1.
  const std::string bad = dir_->path() + "/bad.mopmodel";
  const std::string bytes = mop::readTextFile(model);
  mop::writeTextAtomic(bad, bytes.substr(0, bytes.size() / 2));
  const auto b = mop::test::runMop("info " + bad);
  EXPECT_EQ(b.exit_code, 1);
  EXPECT_NE(b.err.find("bad.mopmodel"), std::string::npos) << b.err;
}

TEST_F(ClassifyCli, QuickExperimentWritesEveryTableCurveAndThePeers) {
  const std::string out = dir_->path() + "/exp";
  fs::create_directories(out);
  fs::copy_file(features_, out + "/features.mopfeat");  // reused: no second extraction
  const auto r = mop::test::runMop("-q experiment categorization --dataset " + dataset_ +
                                   " --quick --words 8 --train-objects 2 --curve-objects 2 --out " +
                                   out + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json s = Json::parse(r.out);
  for (const char* m : {"2d", "3d", "2d+3d"}) {
    ASSERT_TRUE(s["modes"].contains(m)) << m;
    for (const char* k : {"accuracy", "std", "eer"})
      EXPECT_TRUE(s["modes"][m].contains(k)) << m << k;
    const double a = s["modes"][m]["accuracy"];
    EXPECT_GE(a, 0.0);
    EXPECT_LE(a, 1.0);
  }
  EXPECT_EQ(s["descriptors"].size(), 8u);
  for (const char* p : {"pcl_esf_svm", "pcl_vfh_knn"}) ASSERT_TRUE(s["peers"].contains(p)) << r.out;
  EXPECT_EQ(s["splits"], 2);
  for (const char* f : {"summary.json", "categorization.json", "accuracy.csv", "confusion.json",
                        "confusion_2d+3d.csv", "confusion_surf.csv", "confusion_pcl_vfh_knn.csv",
                        "roc.json", "roc_3d.csv", "curve_train_objects.csv",
                        "curve_train_views.json", "peers.mopfeat", "timing.json"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  const Json full = mop::readJsonFile(out + "/categorization.json");
  // --curve-objects 2: one point (the --quick default would be 1 and 2 objects)
  ASSERT_EQ(full["learning_curves"]["train_objects"]["points"].size(), 1u);
  EXPECT_EQ(full["learning_curves"]["train_objects"]["points"][0]["value"], 2);
  EXPECT_EQ(full["curve_grid"], "quick");  // the curves' SVM grid, the default
  EXPECT_TRUE(full["modes"]["2d"]["per_class"].contains("cans"));
  EXPECT_FALSE(fs::exists(out + "/checkpoint"));  // removed once the outputs are written
}

TEST_F(ClassifyCli, BadInputExitsWithoutOutput) {
  const std::string out = dir_->path() + "/bad";
  auto r = mop::test::runMop("experiment categorization --features " + dir_->path() +
                             "/nope.mopfeat --out " + out);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("nope.mopfeat"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out + "/summary.json"));
  r = mop::test::runMop("experiment categorization --out " + out);  // neither input
  EXPECT_EQ(r.exit_code, 2);
  r = mop::test::runMop("experiment categorization --features " + features_ + " --out " + out +
                        " --real-mosd " + dir_->path() + "/no-such-dir");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no-such-dir"), std::string::npos) << r.err;
  r = mop::test::runMop("experiment categorization --features " + features_ + " --out " + out +
                        " --real-mosd " + dir_->path() + " --real-classes boxes");
  EXPECT_EQ(r.exit_code, 2);
  for (const char* bad : {"--curve-objects 3,2", "--curve-views x", "--curve-objects 0"}) {
    r = mop::test::runMop("experiment categorization --features " + features_ + " --out " + out +
                          " " + bad);
    EXPECT_EQ(r.exit_code, 2) << bad;
    const std::string option = std::string(bad).substr(0, std::string(bad).find(' '));
    EXPECT_NE(r.err.find(option), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(out + "/summary.json"));
}

TEST_F(ClassifyCli, DescriptorOptionsAreAppliedAndRecorded) {
  const std::string opts = dir_->path() + "/opts.json";
  const std::string out = dir_->path() + "/opts.mopfeat";
  mop::writeJsonFile(opts, Json{{"shape_index", {{"radius", 0.03}}}});
  auto r = mop::test::runMop("-q features " + dataset_ +
                             " --descriptors d2,shape_index --descriptor-options " + opts +
                             " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const mop::classify::FeatureTable t = mop::classify::loadFeatureTable(out);
  ASSERT_EQ(t.columns.size(), 2u);
  EXPECT_DOUBLE_EQ(t.columns[1].options.at("radius").get<double>(), 0.03);
  EXPECT_EQ(t.columns[1].options.at("bins").get<int>(),
            50);  // the other fields keep their defaults
  EXPECT_DOUBLE_EQ(t.columns[0].options.at("max_distance").get<double>(), 0.5);  // d2 untouched
  // The shape-index histograms differ from the defaults' (the option reached the descriptor).
  const mop::classify::FeatureTable base = mop::classify::loadFeatureTable(features_);
  const int si = base.columnIndex("shape_index");
  ASSERT_GE(si, 0);
  ASSERT_EQ(t.views.size(), base.views.size());
  std::map<std::string, std::vector<float>> by_key;  // views are written in completion order
  auto key = [](const mop::classify::ViewFeatures& v) {
    return v.category + "/" + v.instance + "/" + std::to_string(v.view);
  };
  for (const auto& v : base.views) by_key[key(v)] = v.global[static_cast<std::size_t>(si)];
  double diff = 0;
  for (const auto& v : t.views) {
    ASSERT_TRUE(by_key.count(key(v))) << key(v);
    const std::vector<float>& a = v.global[1];
    const std::vector<float>& b = by_key[key(v)];
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) diff += std::abs(a[i] - b[i]);
  }
  EXPECT_GT(diff, 1e-3);

  // Bad option files: named in the error, exit 1, no feature file.
  const std::string bad_out = dir_->path() + "/bad_opts.mopfeat";
  for (const Json& bad :
       {Json{{"shap_index", {{"radius", 0.03}}}}, Json{{"shape_index", {{"radius", -1}}}},
        Json{{"shape_index", {{"radios", 0.03}}}}, Json{{"sc3d", {{"radius", 0.08}}}},
        Json::array()}) {
    mop::writeJsonFile(opts, bad);
    r = mop::test::runMop("-q features " + dataset_ +
                          " --descriptors d2,shape_index --descriptor-options " + opts + " --out " +
                          bad_out);
    EXPECT_EQ(r.exit_code, 1) << bad.dump();
    EXPECT_NE(r.err.find("opts.json"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(bad_out)) << bad.dump();
  }
  // With --features the options are already in the file.
  r = mop::test::runMop("experiment categorization --features " + features_ +
                        " --descriptor-options " + opts + " --out " + dir_->path() +
                        "/bad_opts_exp");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--descriptor-options"), std::string::npos) << r.err;
}

TEST_F(ClassifyCli, KeptFeatureFilesAreReusedOnlyForTheirDatasetAndOptions) {
  // Another path to the same views (a symbolic link) is another dataset for the feature files.
  const std::string other = dir_->path() + "/tt_link";
  fs::create_directory_symlink(dataset_, other);
  const std::string out = dir_->path() + "/reuse";
  fs::create_directories(out);
  fs::copy_file(features_, out + "/features.mopfeat");
  auto r =
      mop::test::runMop("-q experiment categorization --dataset " + other +
                        " --quick --words 8 --train-objects 2 --no-curves --no-peers --out " + out);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find(out + "/features.mopfeat"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not from '" + other), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out + "/summary.json"));
  // Options the kept file was not computed with.
  const std::string opts = dir_->path() + "/reuse_opts.json";
  mop::writeJsonFile(opts, Json{{"shape_index", {{"radius", 0.031}}}});
  r = mop::test::runMop("-q experiment categorization --dataset " + dataset_ +
                        " --descriptor-options " + opts +
                        " --quick --words 8 --train-objects 2 --no-curves --no-peers --out " + out);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("shape_index' has radius"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out + "/summary.json"));
  // mop train DATASET keeps MODEL.features.mopfeat and reuses it for the same dataset only.
  const std::string model = dir_->path() + "/reuse.mopmodel";
  fs::copy_file(features_, model + ".features.mopfeat");
  r = mop::test::runMop("-q train " + other + " --quick --words 8 --out " + model);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("reuse.mopmodel.features.mopfeat"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(model));
  r = mop::test::runMop("-q train " + dataset_ + " --quick --words 8 --out " + model + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(model));
}

TEST_F(ClassifyCli, RealMosdSegmentsAreClassified) {
  MOP_REQUIRE_SHARED_DATA();
  // DIR/<class>/*.pcd from the mOSD learn half: 0-16 boxes, 33-44 cylinders (two of each).
  const std::string real = dir_->path() + "/real";
  std::size_t objects = 0;
  for (const auto& [cls, ids] :
       std::map<std::string, std::vector<int>>{{"boxes", {0, 1}}, {"cylinders", {33, 34}}}) {
    fs::create_directories(real + "/" + cls);
    for (int id : ids) {
      const std::string src =
          mop::test::sharedData("mosd/learn/learn" + std::to_string(id) + ".pcd");
      fs::create_symlink(src, real + "/" + cls + "/learn" + std::to_string(id) + ".pcd");
      std::set<std::uint32_t> obj;  // objects = labels ≥ 20 merged by label / 10 (mOSD README)
      for (const auto& [l, n] : mop::io::summarizePcd(src).labels)
        if (l >= 20) obj.insert(l / 10);
      objects += obj.size();
    }
  }
  const std::string out = dir_->path() + "/real-out";
  const auto r = mop::test::runMop(
      "-q experiment categorization --features " + features_ +
      " --quick --words 8 --splits 1 --train-objects 2 --no-curves --no-peers --real-mosd " + real +
      " --real-classes 'boxes=books;cylinders=cans,cups' --out " + out + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json s = Json::parse(r.out);
  ASSERT_TRUE(s.contains("real")) << r.out;
  EXPECT_EQ(s["real"]["views"].get<std::size_t>(), objects);
  EXPECT_TRUE(s["real"]["per_class"].contains("boxes"));
  EXPECT_TRUE(s["real"]["per_class"].contains("cylinders"));
  const double a = s["real"]["accuracy"];
  EXPECT_GE(a, 0.0);
  EXPECT_LE(a, 1.0);
  const Json full = mop::readJsonFile(out + "/categorization.json");
  EXPECT_EQ(full["real"]["predictions"].size(), objects);
  EXPECT_TRUE(full["real"]["modes"].contains("3d"));
}
