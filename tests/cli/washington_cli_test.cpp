// mop features / experiment categorization on a Washington RGB-D Object Dataset folder: a
// fixture in the dataset's layout (Kinect crops: colour, 16-bit millimetre depth registered to
// it, mask, crop corner) with three shape classes of six objects and one class of three.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <set>

#include "mop/classify/feature_table.hpp"
#include "mop/core/files.hpp"
#include "mop/core/json.hpp"
#include "mop/features/feature_file.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using mop::Json;

namespace {

constexpr int kCrop = 64;         // crop size [px]
constexpr double kFocal = 570.3;  // the dataset's focal length [px]
constexpr double kZ0 = 0.8;       // distance of the object's front [m]

// One frame of `instance` (size factor by instance, texture by instance, turned by frame).
void writeFrame(const std::string& root, const std::string& cat, int inst, int frame, int frames) {
  const std::string instance = cat + "_" + std::to_string(inst);
  const fs::path dir = fs::path(root) / cat / instance;
  fs::create_directories(dir);
  const std::string stem = (dir / (instance + "_1_" + std::to_string(frame))).string();
  const double r = (0.03 + 0.002 * inst);  // object half-size [m]
  const double angle = 2 * M_PI * frame / frames;
  cv::Mat depth(kCrop, kCrop, CV_16UC1,
                cv::Scalar(static_cast<int>(std::lround((kZ0 + 0.3) * 1000))));
  cv::Mat mask = cv::Mat::zeros(kCrop, kCrop, CV_8UC1);
  for (int v = 0; v < kCrop; ++v)
    for (int u = 0; u < kCrop; ++u) {
      const double x = (u - kCrop / 2 + 0.5) * kZ0 / kFocal,
                   y = (v - kCrop / 2 + 0.5) * kZ0 / kFocal;
      double z = 0;
      if (cat == "ball" && x * x + y * y < r * r) {
        z = kZ0 + r - std::sqrt(r * r - x * x - y * y);
      } else if (cat == "box") {
        // A square face turned about the view axis, tilted 30° about its own x axis.
        const double xr = std::cos(angle) * x + std::sin(angle) * y,
                     yr = -std::sin(angle) * x + std::cos(angle) * y;
        if (std::abs(xr) < r && std::abs(yr) < r) z = kZ0 + 0.577 * yr + 0.03;
      } else if (cat == "can" && std::abs(x) < 0.7 * r && std::abs(y) < 1.3 * r) {
        const double rc = 0.7 * r;
        z = kZ0 + rc - std::sqrt(rc * rc - x * x);
      } else if (cat == "plate" && x * x + y * y < r * r) {
        z = kZ0 + 0.02;
      }
      if (z > 0) {
        depth.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(std::lround(z * 1000));
        mask.at<std::uint8_t>(v, u) = 1;
      }
    }
  // Texture: the instance's blobs, moved with the turn.
  cv::Mat color(kCrop, kCrop, CV_8UC3, cv::Scalar(90, 110, 130));
  std::mt19937 rng(static_cast<unsigned>(1000 * inst + cat.size()));
  std::uniform_int_distribution<int> c(0, 255), p(0, kCrop - 1), s(2, 6);
  for (int b = 0; b < 40; ++b) {
    const cv::Point centre((p(rng) + frame * kCrop / frames) % kCrop, p(rng));
    cv::circle(color, centre, s(rng), cv::Scalar(c(rng), c(rng), c(rng)), cv::FILLED);
  }
  ASSERT_TRUE(cv::imwrite(stem + "_crop.png", color));
  ASSERT_TRUE(cv::imwrite(stem + "_depthcrop.png", depth));
  ASSERT_TRUE(cv::imwrite(stem + "_maskcrop.png", mask));
  // The crop is centred on the principal point (320, 240) of the 640×480 frame.
  std::ofstream(stem + "_loc.txt") << 320 - kCrop / 2 << "," << 240 - kCrop / 2 << "\n";
}

class WashingtonCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new mop::TempDir();
    root_ = dir_->path() + "/rgbd-dataset";
    for (const char* cat : {"ball", "box", "can"})
      for (int inst = 1; inst <= 6; ++inst)
        for (int f = 1; f <= 12; ++f) writeFrame(root_, cat, inst, f, 12);
    for (int inst = 1; inst <= 3; ++inst)
      for (int f = 1; f <= 12; ++f) writeFrame(root_, "plate", inst, f, 12);
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static mop::TempDir* dir_;
  static std::string root_;
};
mop::TempDir* WashingtonCli::dir_ = nullptr;
std::string WashingtonCli::root_;

}  // namespace

TEST_F(WashingtonCli, FeaturesOfTheTurntableViews) {
  const std::string out = dir_->path() + "/w.mopfeat";
  const auto r = mop::test::runMop("-q features " + dir_->path() + " --washington-views 6 --out " +
                                   out + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Json::parse(r.out)["views"], 21 * 6);
  const mop::classify::FeatureTable t = mop::classify::loadFeatureTable(out);
  ASSERT_EQ(t.views.size(), 21u * 6u);
  const std::string id = mop::features::FeatureFile::load(out).header().dataset;
  EXPECT_NE(id.find("washington: 6 views"), std::string::npos) << id;
  std::map<std::string, std::set<int>> index;
  for (const auto& v : t.views) {
    index[v.category + "/" + v.instance].insert(v.view);
    for (bool failed : v.failed)
      EXPECT_FALSE(failed) << v.category << "/" << v.instance << " " << v.view;
  }
  EXPECT_EQ(index.size(), 21u);
  for (const auto& [o, idx] : index) EXPECT_EQ(idx, (std::set<int>{0, 1, 2, 3, 4, 5})) << o;
  EXPECT_TRUE(index.count("ball/ball_3"));
}

TEST_F(WashingtonCli, ExperimentKeepsClassesWithSixObjects) {
  const std::string out = dir_->path() + "/exp";
  const auto r = mop::test::runMop(
      "-q experiment categorization --dataset " + root_ +
      " --washington-views 6 --quick --splits 2 --words 8 --no-curves --out " + out + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json s = Json::parse(r.out);
  EXPECT_EQ(s["classes"], (Json{"ball", "box", "can"}));
  ASSERT_EQ(s["excluded_classes"].size(), 1u);
  EXPECT_NE(s["excluded_classes"][0].get<std::string>().find("plate: 3 objects"), std::string::npos)
      << s;
  for (const char* p : {"pcl_esf_svm", "pcl_vfh_knn"}) EXPECT_TRUE(s["peers"].contains(p)) << p;
  // The three shapes differ in 3D: well above chance (1/3) on 5 + 1 objects.
  EXPECT_GT(s["modes"]["3d"]["accuracy"].get<double>(), 0.6) << s["modes"];
  // --min-objects 0 keeps the plates (2 training objects, 1 test object).
  const auto all =
      mop::test::runMop("-q experiment categorization --features " + out +
                        "/features.mopfeat --min-objects 0 --quick --splits 1 --words 8 "
                        "--no-curves --no-peers --out " +
                        dir_->path() + "/exp_all --json");
  ASSERT_EQ(all.exit_code, 0) << all.err;
  EXPECT_EQ(Json::parse(all.out)["classes"].size(), 4u);
}

TEST_F(WashingtonCli, BadFoldersNameTheProblemAndLeaveNoOutput) {
  // A recording no object has.
  const std::string out = dir_->path() + "/bad.mopfeat";
  auto r = mop::test::runMop("-q features " + root_ + " --washington-video 4 --out " + out);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("recording 4"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out + ".partial"));
  // A folder whose frames have no masks.
  mop::TempDir tmp;
  const std::string root = tmp.path() + "/rgbd-dataset";
  writeFrame(root, "ball", 1, 1, 12);
  fs::remove(root + "/ball/ball_1/ball_1_1_1_maskcrop.png");
  r = mop::test::runMop("-q features " + root + " --out " + out);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("maskcrop.png"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // A broken depth crop: the view and the file are named.
  writeFrame(root, "ball", 1, 2, 12);
  mop::writeTextAtomic(root + "/ball/ball_1/ball_1_1_2_depthcrop.png", "not a png");
  r = mop::test::runMop("-q features " + root + " --out " + out);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("ball_1_1_2_depthcrop.png"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}
