// classify::readRealMosd and runRealMosd's checks: labelled mOSD clouds written here with a
// known label layout become one object view per object id, and bad folders, clouds and class
// maps are named in the error.

#include "mop/classify/real_mosd.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/features/extraction.hpp"
#include "mop/features/registry.hpp"
#include "mop/io/pcd.hpp"
#include "synthetic_table.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace mop;
using namespace mop::classify;

namespace {

constexpr int kW = 8, kH = 6;

// mOSD labels (scene::mosdObjectIds): 0 invalid, 1-19 table, l >= 20 object l / 10. Column
// x < 2: table; 2 <= x < 5: object 2 (labels 20 and 21 alternating); x >= 5: object `second`
// (label 10 * second), none when second = 0.
std::uint32_t labelAt(int x, int y, int second) {
  if (x < 2) return y == 0 ? 0 : 1;
  if (x < 5) return 20 + static_cast<std::uint32_t>(y % 2);
  return second ? static_cast<std::uint32_t>(10 * second) : 1;
}

void writeCloud(const std::string& path, int second, bool organized = true, bool labels = true) {
  CloudXYZRGBA c;
  c.width = organized ? kW : kW * kH;
  c.height = organized ? kH : 1;
  std::vector<std::uint32_t> l;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      PointXYZRGBA p;
      p.x = 0.01f * float(x);
      p.y = 0.01f * float(y);
      p.z = 1.0f;
      p.r = static_cast<std::uint8_t>(10 * x);
      p.g = static_cast<std::uint8_t>(10 * y);
      p.b = 200;
      p.a = 255;
      c.push_back(p);
      l.push_back(labelAt(x, y, second));
    }
  c.width = organized ? kW : kW * kH;
  c.height = organized ? kH : 1;
  io::writePcd(path, c, labels ? l : std::vector<std::uint32_t>{});
}

}  // namespace

TEST(ReadRealMosd, OneViewPerObjectWithItsPixels) {
  TempDir d;
  fs::create_directories(d.path() + "/boxes");
  fs::create_directories(d.path() + "/cans");
  writeCloud(d.path() + "/boxes/b.pcd", 3);
  writeCloud(d.path() + "/boxes/a.pcd", 0);
  writeCloud(d.path() + "/cans/c.pcd", 7);
  const std::vector<RealView> v = readRealMosd(d.path(), {"boxes", "cans"});
  ASSERT_EQ(v.size(), 5u);  // a: object 2; b: 2, 3; c: 2, 7
  const std::vector<std::string> keys = {"boxes/a.pcd#2", "boxes/b.pcd#2", "boxes/b.pcd#3",
                                         "cans/c.pcd#2", "cans/c.pcd#7"};
  const std::vector<int> ids = {2, 2, 3, 2, 7};
  for (std::size_t i = 0; i < v.size(); ++i) {
    EXPECT_EQ(v[i].key, keys[i]);
    EXPECT_EQ(v[i].label, i < 3 ? 0 : 1);
    ASSERT_EQ(v[i].view.mask.size(), cv::Size(kW, kH));
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const bool in = ids[i] == 2 ? (x >= 2 && x < 5) : x >= 5;
        EXPECT_EQ(v[i].view.mask.at<uchar>(y, x) != 0, in) << keys[i] << " " << x << "," << y;
        EXPECT_EQ(v[i].view.color.at<cv::Vec3b>(y, x),
                  cv::Vec3b(200, uchar(10 * y), uchar(10 * x)));
        EXPECT_FLOAT_EQ(v[i].view.points.at<cv::Vec3f>(y, x)[0], 0.01f * float(x));
      }
  }
}

TEST(ReadRealMosd, BadFoldersAndCloudsAreNamed) {
  TempDir d;
  fs::create_directories(d.path() + "/empty");
  auto expectIoError = [](const std::function<void()>& f, const std::string& name) {
    try {
      f();
      FAIL() << "no error for " << name;
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  expectIoError([&] { readRealMosd(d.path(), {"empty"}); }, "empty");
  fs::create_directories(d.path() + "/flat");
  writeCloud(d.path() + "/flat/f.pcd", 3, false);
  expectIoError([&] { readRealMosd(d.path(), {"flat"}); }, "f.pcd");
  fs::create_directories(d.path() + "/plain");
  writeCloud(d.path() + "/plain/p.pcd", 3, true, false);
  expectIoError([&] { readRealMosd(d.path(), {"plain"}); }, "p.pcd");
}

TEST(RunRealMosd, BadOptionsBeforeAnyTraining) {
  const FeatureTable table = test::syntheticTable({});  // categories class0..class3
  TempDir d;
  RealMosdOptions o;
  o.dir = d.path() + "/nowhere";
  o.classes = {{"boxes", {"class0"}}, {"cans", {"class1"}}};
  EXPECT_THROW(runRealMosd(table, o, {}), IoError);
  o.dir = d.path();
  o.classes = {{"boxes", {"class0"}}};
  EXPECT_THROW(o.validate(), InvalidArgument);
  fs::create_directories(d.path() + "/boxes");
  fs::create_directories(d.path() + "/cans");
  fs::create_directories(d.path() + "/cups");
  o.classes = {{"boxes", {"class0"}}, {"cans", {"class1"}}};
  try {
    runRealMosd(table, o, {});
    FAIL() << "folder without categories accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("cups"), std::string::npos) << e.what();
  }
  o.classes["cups"] = {"saucers"};
  try {
    runRealMosd(table, o, {});
    FAIL() << "category without views accepted";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("saucers"), std::string::npos) << e.what();
  }
}

// Trained on the real views themselves (as if they were the synthetic ones), every real view
// is predicted once per mode, each confusion row holds that class's views, and the classifier
// recognises its own training views.
TEST(RunRealMosd, TrainedOnTheRealViewsItRecognisesThem) {
  MOP_REQUIRE_SHARED_DATA();
  TempDir d;
  const std::map<std::string, std::vector<int>> clouds = {{"boxes", {0, 1}},
                                                          {"cylinders", {33, 34}}};
  for (const auto& [cls, ids] : clouds) {
    fs::create_directories(d.path() + "/" + cls);
    for (int id : ids) {
      const std::string name = "learn" + std::to_string(id) + ".pcd";
      fs::create_symlink(test::sharedData("mosd/learn/" + name), d.path() + "/" + cls + "/" + name);
    }
  }
  const std::vector<RealView> real = readRealMosd(d.path(), {"boxes", "cylinders"});
  ASSERT_GE(real.size(), 6u);
  const auto registry = features::builtinRegistry();
  const std::vector<features::DescriptorInstance> desc = {registry.create("color"),
                                                          registry.create("d2")};
  FeatureTable table;
  table.source = "real-as-synthetic";
  std::map<int, int> per_class;
  for (const RealView& rv : real) {
    const std::vector<cv::Mat> values = features::computeDescriptors(rv.view, desc);
    ViewFeatures vf;
    vf.category = rv.label == 0 ? "box-like" : "cylinder-like";
    vf.instance = rv.key;
    for (const cv::Mat& v : values) {
      vf.global.emplace_back(v.ptr<float>(0), v.ptr<float>(0) + v.cols);
      vf.local.emplace_back();
      vf.failed.push_back(false);
    }
    table.views.push_back(vf);
    ++per_class[rv.label];
  }
  table.columns = {DescriptorColumn{"color", "2d", false, int(table.views[0].global[0].size()), {}},
                   DescriptorColumn{"d2", "3d", false, int(table.views[0].global[1].size()), {}}};
  RealMosdOptions o;
  o.dir = d.path();
  o.classes = {{"boxes", {"box-like"}}, {"cylinders", {"cylinder-like"}}};
  const RealMosdResult r = runRealMosd(table, o, test::quickProtocolOptions(), nullptr, {true});

  EXPECT_EQ(r.classes, (std::vector<std::string>{"boxes", "cylinders"}));
  EXPECT_EQ(r.mode, "2d+3d");  // a 2D descriptor is there
  EXPECT_EQ(r.training_views, real.size());
  EXPECT_EQ(r.training_objects, real.size());  // each view its own instance
  ASSERT_EQ(r.predictions.size(), real.size());
  for (std::size_t i = 0; i < real.size(); ++i) {
    EXPECT_EQ(r.predictions[i].view, real[i].key);
    EXPECT_EQ(r.predictions[i].truth, r.classes[std::size_t(real[i].label)]);
    EXPECT_EQ(r.predictions[i].modes.size(), 2u);
    EXPECT_TRUE(r.predictions[i].esf_svm.empty());
  }
  ASSERT_EQ(r.modes.size(), 2u);
  for (const auto& [m, cm] : r.modes)
    for (int c = 0; c < 2; ++c) EXPECT_DOUBLE_EQ(cm.support(c), per_class[c]) << m;
  EXPECT_GE(r.modes.at("2d+3d").normalizedAccuracy(), 0.75);
  // Each descriptor alone, over the same views.
  ASSERT_EQ(r.descriptors.size(), 2u);
  for (const char* d : {"color", "d2"})
    for (int c = 0; c < 2; ++c) EXPECT_DOUBLE_EQ(r.descriptors.at(d).support(c), per_class[c]) << d;
  EXPECT_EQ(r.domain_gap.size(), 2u);
  const Json j = r.toJson();
  EXPECT_DOUBLE_EQ(j["accuracy"].get<double>(), r.modes.at("2d+3d").normalizedAccuracy());
  EXPECT_EQ(j["views"], real.size());
  EXPECT_EQ(j["predictions"].size(), real.size());
  EXPECT_EQ(RealMosdResult::fromJson(j, "real").toJson(), j);  // reads back to itself
  // …and to the same summary (a resumed experiment writes both from the kept "real" phase).
  EXPECT_EQ(RealMosdResult::fromJson(j, "real").summaryJson(), r.summaryJson());
  EXPECT_FALSE(r.summaryJson().contains("predictions"));
  EXPECT_EQ(r.summaryJson()["modes"].size(), 2u);
  EXPECT_DOUBLE_EQ(r.summaryJson()["descriptors"]["d2"]["accuracy"].get<double>(),
                   r.descriptors.at("d2").normalizedAccuracy());
}
