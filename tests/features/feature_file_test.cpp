#include "mop/features/feature_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <opencv2/imgproc.hpp>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/features/extraction.hpp"
#include "mop/io/dataset.hpp"
#include "test_support.hpp"
#include "texture_support.hpp"

using namespace mop;
using namespace mop::features;
namespace fs = std::filesystem;

namespace {

FeatureFileHeader twoColumns() {
  FeatureFileHeader h;
  h.dataset = "synthetic";
  h.columns.push_back({"g", Modality::k2D, false, 3, {{"a", 1}}});
  h.columns.push_back({"l", Modality::k3D, true, 2, {{"b", true}}});
  return h;
}

ViewFeatures view(const std::string& inst, int index, float base, int locals) {
  ViewFeatures v;
  v.category = "cat";
  v.instance = inst;
  v.index = index;
  v.values.push_back((cv::Mat_<float>(1, 3) << base, base + 1, base + 2));
  cv::Mat l(locals, 2, CV_32F);
  for (int r = 0; r < locals; ++r) l.at<float>(r, 0) = base * r, l.at<float>(r, 1) = -base;
  v.values.push_back(l);
  return v;
}

void expectIoError(const std::function<void()>& f, const std::string& path,
                   const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no error; expected " << needle;
  } catch (const IoError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

class SyntheticSource : public ViewSource {
 public:
  explicit SyntheticSource(int n, int bad = -1) : n_(n), bad_(bad) {}
  std::size_t size() const override { return n_; }
  ViewFeatures id(std::size_t i) const override {
    ViewFeatures v;
    v.category = i % 2 ? "mugs" : "boxes";
    v.instance = "obj" + std::to_string(i / 2);
    v.index = static_cast<int>(i);
    return v;
  }
  ObjectView load(std::size_t i) const override {
    if (static_cast<int>(i) == bad_) return ObjectView{};  // no colour image: a DataError
    ObjectView v;
    cv::cvtColor(test::texturedImage(160, 140, 100 + i, 120), v.color, cv::COLOR_GRAY2BGR);
    v.mask = cv::Mat(140, 160, CV_8UC1, cv::Scalar(0));
    cv::ellipse(v.mask, {80, 70}, {60, 50}, 0, 0, 360, cv::Scalar(255), cv::FILLED);
    return v;
  }

 private:
  int n_, bad_;
};

}  // namespace

TEST(FeatureFile, RoundTripKeepsEveryValue) {
  TempDir dir("ff");
  const std::string path = dir.path() + "/f.mopfeat";
  {
    FeatureFileWriter w(path, twoColumns());
    w.append(view("b", 1, 2.5f, 4));
    w.append(view("a", 0, 1.0f, 0));  // a view without local descriptors
    w.append(view("a", 3, -7.f, 1));
    EXPECT_FALSE(fs::exists(path));
    w.finish();
  }
  EXPECT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".partial"));
  const FeatureFile f = FeatureFile::load(path);
  EXPECT_EQ(f.header().toJson(), twoColumns().toJson());
  ASSERT_EQ(f.views().size(), 3u);
  EXPECT_EQ(f.views()[0].key(), "cat/a/view_0000");
  EXPECT_EQ(f.views()[2].key(), "cat/b/view_0001");
  const ViewFeatures expected = view("b", 1, 2.5f, 4);
  for (int c = 0; c < 2; ++c)
    EXPECT_EQ(cv::norm(f.views()[2].values[c], expected.values[c], cv::NORM_INF), 0.0);
  EXPECT_EQ(f.views()[0].values[1].rows, 0);
  EXPECT_EQ(f.requireOptions("l", {{"b", true}}), 1);
  expectIoError([&] { f.requireOptions("l", {{"b", false}}); }, path, "b = true, expected false");
  expectIoError([&] { f.requireOptions("zz", {}); }, path, "no descriptor 'zz'");
}

TEST(FeatureFile, ResumeKeepsCompleteRecordsAndCutsATornOne) {
  TempDir dir("ff");
  const std::string path = dir.path() + "/f.mopfeat";
  {
    FeatureFileWriter w(path, twoColumns());
    w.append(view("a", 0, 1.f, 2));
    w.append(view("a", 1, 2.f, 2));
  }  // interrupted: no finish()
  EXPECT_FALSE(fs::exists(path));
  {
    std::ofstream torn(path + ".partial", std::ios::binary | std::ios::app);
    torn << "VIEW\x40\x00\x00\x00partial";  // a record cut off mid-write
  }
  {
    FeatureFileWriter w(path, twoColumns());
    EXPECT_EQ(w.resumed(), 2u);
    EXPECT_TRUE(w.has("cat/a/view_0001"));
    w.append(view("a", 2, 3.f, 2));
    w.finish();
  }
  EXPECT_EQ(FeatureFile::load(path).views().size(), 3u);
  // A different header does not silently mix with an unfinished run.
  {
    FeatureFileWriter w(path + "2", twoColumns());
    w.append(view("a", 0, 1.f, 2));
  }
  FeatureFileHeader other = twoColumns();
  other.columns[0].options["a"] = 2;
  expectIoError([&] { FeatureFileWriter w(path + "2", other); }, path + "2.partial",
                "different descriptors");
  FeatureFileWriter fresh(path + "2", other, /*resume=*/false);
  EXPECT_EQ(fresh.resumed(), 0u);
}

TEST(FeatureFile, BadFilesAreClearErrors) {
  TempDir dir("ff");
  const std::string path = dir.path() + "/f.mopfeat";
  {
    FeatureFileWriter w(path, twoColumns());
    w.append(view("a", 0, 1.f, 3));
    EXPECT_THROW(w.append(view("a", 0, 1.f, 3)), DataError);  // twice
    ViewFeatures wrong = view("a", 1, 1.f, 3);
    wrong.values[0] = cv::Mat(1, 4, CV_32F, cv::Scalar(0));
    EXPECT_THROW(w.append(wrong), DataError);
    wrong.values[0] = cv::Mat(1, 3, CV_32F, cv::Scalar(std::nanf("")));
    EXPECT_THROW(w.append(wrong), DataError);
    w.finish();
  }
  std::string bytes = readTextFile(path);
  auto write = [&](const std::string& name, const std::string& content) {
    const std::string p = dir.path() + "/" + name;
    std::ofstream(p, std::ios::binary) << content;
    return p;
  };
  std::string p = write("trunc", bytes.substr(0, bytes.size() - 30));
  expectIoError([&] { FeatureFile::load(p); }, p, "record");
  std::string flipped = bytes;
  flipped[flipped.size() - 40] ^= 0x5a;
  p = write("flip", flipped);
  expectIoError([&] { FeatureFile::load(p); }, p, "checksum");
  std::string version = bytes;
  version[8] = 9;
  p = write("version", version);
  expectIoError([&] { FeatureFile::load(p); }, p, "version 9");
  p = write("junk", "hello world, not features");
  expectIoError([&] { FeatureFile::load(p); }, p, "not a mop feature file");
  expectIoError([&] { FeatureFile::load(dir.path() + "/missing"); }, dir.path() + "/missing",
                "no such file");
  // The header alone: the same as the loaded file's, and the same errors for a broken header.
  EXPECT_EQ(FeatureFile::readHeader(path).toJson(), FeatureFile::load(path).header().toJson());
  EXPECT_EQ(FeatureFile::readHeader(dir.path() + "/trunc").toJson(),
            FeatureFile::load(path).header().toJson());
  p = write("short", bytes.substr(0, 20));
  expectIoError([&] { FeatureFile::readHeader(p); }, p, "truncated header");
  expectIoError([&] { FeatureFile::readHeader(dir.path() + "/version"); }, dir.path() + "/version",
                "version 9");
  expectIoError([&] { FeatureFile::readHeader(dir.path() + "/junk"); }, dir.path() + "/junk",
                "not a mop feature file");
  expectIoError([&] { FeatureFile::readHeader(dir.path() + "/missing"); }, dir.path() + "/missing",
                "no such file");
}

TEST(Extraction, AllThreadsGiveTheSameValuesAsDirectComputation) {
  const auto registry = builtinRegistry();
  std::vector<DescriptorInstance> ds;
  for (const char* n : {"surf", "phog", "selfsim", "color"}) ds.push_back(registry.create(n));
  TempDir dir("ex");
  const std::string path = dir.path() + "/out.mopfeat";
  ProgressOptions quiet;
  quiet.quiet = true;
  ExtractionOptions eo;
  eo.threads = 2;
  const SyntheticSource src(5);
  const auto r = extractFeatures(src, ds, "synthetic", path, eo, quiet);
  EXPECT_EQ(r.views, 5u);
  EXPECT_EQ(r.computed, 5u);
  const FeatureFile f = FeatureFile::load(path);
  ASSERT_EQ(f.views().size(), 5u);
  EXPECT_EQ(f.header().columns[0].name, "surf");
  EXPECT_TRUE(f.header().columns[0].bow);
  EXPECT_EQ(f.header().columns[1].dim, 150);
  for (const auto& v : f.views()) {
    const auto direct = computeDescriptors(src.load(static_cast<std::size_t>(v.index)), ds);
    for (std::size_t c = 0; c < ds.size(); ++c) {
      ASSERT_EQ(v.values[c].size(), direct[c].size()) << v.key() << " " << ds[c].name;
      if (direct[c].rows) {
        EXPECT_EQ(cv::norm(v.values[c], direct[c], cv::NORM_INF), 0.0);
      }
    }
  }
  // Rerunning on a finished file recomputes into a new file (no .partial left to resume).
  EXPECT_EQ(extractFeatures(src, ds, "synthetic", path, eo, quiet).computed, 5u);
}

TEST(Extraction, ManyWorkersStartSafelyAndOpenCvThreadsAreRestored) {
  // OpenCV's thread setting is process-wide (a TBB arena here): it must be changed once by the
  // caller, never concurrently by the workers, and be given back afterwards.
  const auto registry = builtinRegistry();
  std::vector<DescriptorInstance> ds = {registry.create("color")};
  TempDir dir("ex");
  ProgressOptions quiet;
  quiet.quiet = true;
  ExtractionOptions eo;
  eo.threads = 8;
  const int before = cv::getNumThreads();
  for (int run = 0; run < 40; ++run) {
    const std::string path = dir.path() + "/out" + std::to_string(run) + ".mopfeat";
    EXPECT_EQ(extractFeatures(SyntheticSource(16), ds, "synthetic", path, eo, quiet).computed, 16u);
    EXPECT_EQ(cv::getNumThreads(), before);
  }
  try {
    extractFeatures(SyntheticSource(16, 3), ds, "synthetic", dir.path() + "/bad.mopfeat", eo,
                    quiet);
    ADD_FAILURE();
  } catch (const DataError&) {
  }
  EXPECT_EQ(cv::getNumThreads(), before);
}

TEST(Extraction, AFailingViewIsNamedAndLeavesNoOutput) {
  const auto registry = builtinRegistry();
  std::vector<DescriptorInstance> ds = {registry.create("color")};
  TempDir dir("ex");
  const std::string path = dir.path() + "/out.mopfeat";
  ProgressOptions quiet;
  quiet.quiet = true;
  ExtractionOptions eo;
  eo.threads = 1;
  try {
    extractFeatures(SyntheticSource(4, 2), ds, "synthetic", path, eo, quiet);
    ADD_FAILURE();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("boxes/obj1/view_0002"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path));
  // Resume after the failure: the views computed before it are kept.
  const auto r = extractFeatures(SyntheticSource(4), ds, "synthetic", path, eo, quiet);
  EXPECT_EQ(r.resumed, 2u);
  EXPECT_EQ(r.computed, 2u);
  EXPECT_EQ(FeatureFile::load(path).views().size(), 4u);
}

TEST(FeaturesCli, ListsDescriptorsAsJson) {
  const auto r = test::runMop("features --list --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = Json::parse(r.out);
  std::map<std::string, Json> by_name;
  for (const auto& d : j.at("descriptors")) by_name[d.at("name").get<std::string>()] = d;
  ASSERT_TRUE(by_name.count("surf"));
  EXPECT_EQ(by_name["surf"]["modality"], "2d");
  EXPECT_EQ(by_name["surf"]["dim"], 64);
  EXPECT_EQ(by_name["surf"]["bow"], true);
  EXPECT_EQ(by_name["phog"]["dim"], 150);
  EXPECT_EQ(by_name["selfsim"]["dim"], 91);
  EXPECT_EQ(by_name["color"]["dim"], 225);
  EXPECT_EQ(by_name["color"]["bow"], false);
}

TEST(FeaturesCli, ExtractsADatasetAndRejectsBadInput) {
  TempDir dir("cli");
  const std::string ds = dir.path() + "/ds";
  {
    io::DatasetInfo info;
    info.name = "tiny";
    info.rig = "turntable";
    Intrinsics k;
    k.width = 160;
    k.height = 140;
    k.cx = 79.5;
    k.cy = 69.5;
    const PinholeCamera cam(k);
    info.sensors["rgb"] = {io::SensorKind::kColor, cam, 1e-4};
    info.sensors["depth"] = {io::SensorKind::kDepth, cam, 1e-4};
    io::DatasetWriter w(ds, info);
    for (int i = 0; i < 2; ++i) {
      io::ViewRecord v;
      v.key = {"boxes", "box1", i};
      cv::cvtColor(test::texturedImage(160, 140, 7 + i, 100), v.color["rgb"], cv::COLOR_GRAY2BGR);
      v.depth["depth"] = cv::Mat(140, 160, CV_32F, cv::Scalar(0.8));
      v.mask["rgb"] = cv::Mat(140, 160, CV_8UC1, cv::Scalar(0));
      cv::circle(v.mask["rgb"], {80, 70}, 50, cv::Scalar(255), cv::FILLED);
      w.writeView(v);
    }
  }
  const std::string out = dir.path() + "/f.mopfeat";
  auto r =
      test::runMop("--quiet features " + ds + " --out " + out + " --descriptors surf,color --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Json::parse(r.out).at("views"), 2);
  const FeatureFile f = FeatureFile::load(out);
  EXPECT_EQ(f.views().size(), 2u);
  EXPECT_EQ(f.header().columns.size(), 2u);

  r = test::runMop("features " + dir.path() + "/nothing --out " + dir.path() + "/x.mopfeat");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("nothing"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.path() + "/x.mopfeat"));
  r = test::runMop("features " + ds);
  EXPECT_EQ(r.exit_code, 2);
  r = test::runMop("features " + ds + " --out " + dir.path() + "/y.mopfeat --descriptors sift");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("sift"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir.path() + "/y.mopfeat"));
}

// requireFeaturesOf: a kept file is reused only for its own dataset and the options it was
// computed with (fields it has with the same value).
TEST(RequireFeaturesOf, SameDatasetAndOptionsOnly) {
  TempDir dir("ff");
  const std::string path = dir.path() + "/f.mopfeat";
  {
    FeatureFileWriter w(path, twoColumns());
    w.append(view("a", 0, 1.0f, 2));
    w.finish();
  }
  EXPECT_NO_THROW(requireFeaturesOf(path, "synthetic", "hint"));
  auto expectIoError = [](const std::function<void()>& f, const std::vector<std::string>& words) {
    try {
      f();
      FAIL() << "accepted";
    } catch (const IoError& e) {
      for (const auto& w : words)
        EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << e.what();
    }
  };
  expectIoError([&] { requireFeaturesOf(path, "other", "remove it"); },
                {path, "'synthetic'", "'other'", "remove it"});
  const std::string same = dir.path() + "/same.json", differ = dir.path() + "/differ.json",
                    absent = dir.path() + "/absent.json";
  writeJsonFile(same, {{"g", {{"a", 1}}}, {"l", {{"b", true}}}});
  writeJsonFile(differ, {{"g", {{"a", 2}}}});
  writeJsonFile(absent, {{"x", {{"a", 1}}}});
  EXPECT_NO_THROW(requireFeaturesOf(path, "synthetic", "hint", same));
  expectIoError([&] { requireFeaturesOf(path, "synthetic", "hint", differ); },
                {path, "'g' has a = 1", "asks for 2"});
  expectIoError([&] { requireFeaturesOf(path, "synthetic", "hint", absent); },
                {path, "no descriptor 'x'"});
}
