// Kinect TIFF frames (real recordings) and the Washington RGB-D Object Dataset layout (fixture
// files generated here).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/io/kinect.hpp"
#include "mop/io/point_cloud.hpp"
#include "mop/io/washington.hpp"
#include "test_support.hpp"

using namespace mop;
using namespace mop::io;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> kinectDepthFiles() {
  std::vector<std::string> out;
  const std::string dir = test::sharedData("kinect-frames");
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (looksLikeKinectFrame(e.path().string()) &&
        e.path().string().find("_depth.tiff") != std::string::npos)
      out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

template <typename F>
void expectIoErrorNaming(F&& f, const std::string& file, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no error for " << file << " (expected '" << needle << "')";
  } catch (const IoError& e) {
    EXPECT_EQ(e.path(), file) << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(Kinect, RealFramesMatchRawImages) {
  MOP_REQUIRE_SHARED_DATA();
  const auto files = kinectDepthFiles();
  ASSERT_EQ(files.size(), 3u);
  for (const auto& f : files) {
    SCOPED_TRACE(f);
    const RgbdFrame frame = readKinectFrame(f);
    EXPECT_EQ(frame.width(), 640);
    EXPECT_EQ(frame.height(), 480);
    EXPECT_DOUBLE_EQ(frame.camera.intrinsics().fx, 525.0);
    EXPECT_DOUBLE_EQ(frame.camera.intrinsics().cx, 320.0);
    // Independent decode with OpenCV: depth counts in mm, 0 = missing.
    const cv::Mat raw = cv::imread(f, cv::IMREAD_ANYDEPTH);
    ASSERT_EQ(raw.type(), CV_16UC1);
    EXPECT_EQ(frame.validDepthCount(), static_cast<std::size_t>(cv::countNonZero(raw)));
    const cv::Point probe(320, 240);
    EXPECT_FLOAT_EQ(frame.depth.at<float>(probe), raw.at<std::uint16_t>(probe) * 0.001f);
    const cv::Mat rgb = cv::imread(kinectFramePaths(f).rgb, cv::IMREAD_COLOR);
    EXPECT_EQ(cv::norm(rgb, frame.color, cv::NORM_INF), 0.0);
    // Any of the three names opens the same frame.
    EXPECT_EQ(readKinectFrame(kinectFramePaths(f).xml).validDepthCount(), frame.validDepthCount());
    // Cloud: a valid pixel back-projects with the pinhole model (fx = 525, cx = 320).
    const auto cloud = toOrganizedCloud(frame);
    EXPECT_EQ(countFinite(*cloud), frame.validDepthCount());
    for (int v = 100; v < 480; v += 97)
      for (int u = 50; u < 640; u += 89) {
        const float z = frame.depth.at<float>(v, u);
        if (!(z > 0)) continue;
        EXPECT_NEAR((*cloud)(u, v).x, (u - 320.0) * z / 525.0, 1e-5);
        EXPECT_NEAR((*cloud)(u, v).y, (v - 240.0) * z / 525.0, 1e-5);
      }
  }
}

TEST(Kinect, BadFramesNameTheFile) {
  MOP_REQUIRE_SHARED_DATA();
  const auto files = kinectDepthFiles();
  ASSERT_FALSE(files.empty());
  const KinectFramePaths src = kinectFramePaths(files[0]);
  TempDir dir;
  const std::string stem = dir.path() + "/frame_x";
  const KinectFramePaths p = kinectFramePaths(stem + "_depth.tiff");
  auto reset = [&] {
    fs::copy_file(src.depth, p.depth, fs::copy_options::overwrite_existing);
    fs::copy_file(src.rgb, p.rgb, fs::copy_options::overwrite_existing);
    fs::copy_file(src.xml, p.xml, fs::copy_options::overwrite_existing);
    fs::permissions(p.depth, fs::perms::owner_write, fs::perm_options::add);
    fs::permissions(p.rgb, fs::perms::owner_write, fs::perm_options::add);
    fs::permissions(p.xml, fs::perms::owner_write, fs::perm_options::add);
  };
  reset();
  EXPECT_EQ(readKinectFrame(stem).width(), 640);

  // 8-bit where 16-bit depth is expected.
  cv::Mat d8 = cv::imread(src.depth, cv::IMREAD_ANYDEPTH);
  d8.convertTo(d8, CV_8U, 1.0 / 256);
  ASSERT_TRUE(cv::imwrite(p.depth, d8));
  expectIoErrorNaming([&] { readKinectFrame(p.depth); }, p.depth, "16-bit");
  reset();
  // Truncated depth TIFF.
  const std::string bytes = readTextFile(p.depth);
  writeTextAtomic(p.depth, bytes.substr(0, bytes.size() / 3));
  expectIoErrorNaming([&] { readKinectFrame(p.depth); }, p.depth, "truncated");
  reset();
  // Colour and depth of inconsistent sizes.
  cv::Mat small = cv::imread(src.rgb, cv::IMREAD_COLOR)(cv::Rect(0, 0, 320, 240)).clone();
  ASSERT_TRUE(cv::imwrite(p.rgb, small));
  expectIoErrorNaming([&] { readKinectFrame(p.depth); }, p.depth, "320x240");
  reset();
  // Missing files and calibration fields.
  fs::remove(p.xml);
  expectIoErrorNaming([&] { readKinectFrame(p.depth); }, p.xml, "no such file");
  reset();
  std::string xml = readTextFile(p.xml);
  xml.replace(xml.find("<focal_length_y>"), 16, "<focal_length_q>");
  xml.replace(xml.find("</focal_length_y>"), 17, "</focal_length_q>");
  writeTextAtomic(p.xml, xml);
  expectIoErrorNaming([&] { readKinectFrame(p.depth); }, p.xml, "focal_length_y");
  reset();
  fs::remove(p.rgb);
  expectIoErrorNaming([&] { readKinectFrame(p.depth); }, p.rgb, "no such file");
  expectIoErrorNaming([&] { kinectFramePaths(dir.path() + "/whatever.png"); },
                      dir.path() + "/whatever.png", "not a Kinect frame");
}

namespace {

//! Writes a Washington-layout fixture: a fronto-parallel plane at `z` metres seen through crops.
void writeWashingtonFrame(const std::string& root, const std::string& cat, int inst, int video,
                          int frame, cv::Point loc, cv::Size size, double z, bool with_mask) {
  const std::string instance = cat + "_" + std::to_string(inst);
  const fs::path dir = fs::path(root) / cat / instance;
  fs::create_directories(dir);
  const std::string stem =
      (dir / (instance + "_" + std::to_string(video) + "_" + std::to_string(frame))).string();
  cv::Mat color(size, CV_8UC3, cv::Scalar(20, 40, 60 + frame));
  cv::Mat depth(size, CV_16UC1, cv::Scalar(static_cast<int>(std::lround(z * 1000))));
  depth(cv::Rect(0, 0, 2, 2)).setTo(0);  // missing
  ASSERT_TRUE(cv::imwrite(stem + "_crop.png", color));
  ASSERT_TRUE(cv::imwrite(stem + "_depthcrop.png", depth));
  if (with_mask) {
    cv::Mat mask = cv::Mat::zeros(size, CV_8UC1);
    mask(cv::Rect(2, 2, size.width - 4, size.height - 4)).setTo(1);
    ASSERT_TRUE(cv::imwrite(stem + "_maskcrop.png", mask));
  }
  std::ofstream(stem + "_loc.txt") << loc.x << "," << loc.y << "\n";
}

}  // namespace

TEST(Washington, FixtureLayoutAndGeometry) {
  TempDir tmp;
  const std::string root = tmp.path() + "/rgbd-dataset";
  writeWashingtonFrame(root, "coffee_mug", 1, 1, 1, {300, 200}, {40, 30}, 0.8, true);
  writeWashingtonFrame(root, "coffee_mug", 1, 1, 5, {305, 202}, {40, 30}, 0.8, false);
  writeWashingtonFrame(root, "coffee_mug", 2, 4, 3, {100, 50}, {20, 24}, 1.2, true);
  writeWashingtonFrame(root, "apple", 3, 2, 7, {0, 0}, {16, 16}, 0.5, true);
  fs::create_directories(root + "/apple/notes");  // ignored: not <cat>_<n>
  std::ofstream(root + "/README.txt") << "x";

  ASSERT_TRUE(WashingtonDataset::looksLike(tmp.path()));  // parent of rgbd-dataset works too
  const WashingtonDataset ds(tmp.path());
  EXPECT_EQ(ds.categories(), (std::vector<std::string>{"apple", "coffee_mug"}));
  EXPECT_EQ(ds.instanceCount(), 3u);
  ASSERT_EQ(ds.frames().size(), 4u);
  EXPECT_EQ(ds.frames()[0].instance, "apple_3");
  EXPECT_EQ(ds.frames()[1].frame, 1);
  EXPECT_EQ(ds.frames()[2].frame, 5);  // numeric order

  const WashingtonFrameKey key = ds.frames()[1];  // coffee_mug_1_1_1, loc (300, 200)
  const RgbdFrame f = ds.readFrame(key);
  EXPECT_EQ(f.width(), 40);
  EXPECT_EQ(cv::countNonZero(f.depth), 40 * 30 - 4);  // 2×2 missing corner
  EXPECT_EQ(f.validDepthCount(), 36u * 26u);          // counted inside the mask
  EXPECT_EQ(cv::countNonZero(f.mask), 36 * 26);
  EXPECT_EQ(f.mask.at<std::uint8_t>(10, 10), 255);
  // A crop pixel (u, v) is full-frame pixel (u + 300, v + 200): x = (u + 300 − 320) z / 570.3.
  const auto cloud = toOrganizedCloud(f);
  const auto& p = (*cloud)(10, 7);
  EXPECT_NEAR(p.z, 0.8, 1e-6);
  EXPECT_NEAR(p.x, (10 + 300 - 320) * 0.8 / 570.3, 1e-6);
  EXPECT_NEAR(p.y, (7 + 200 - 240) * 0.8 / 570.3, 1e-6);
  EXPECT_TRUE(ds.readFrame(ds.frames()[2]).mask.empty());  // no maskcrop.png

  // Bad files in the layout.
  const std::string depth = ds.framePath(key, "depthcrop.png");
  cv::imwrite(depth, cv::Mat(30, 40, CV_8UC1, cv::Scalar(9)));
  expectIoErrorNaming([&] { ds.readFrame(key); }, depth, "16-bit");
  cv::imwrite(depth, cv::Mat(31, 40, CV_16UC1, cv::Scalar(900)));
  expectIoErrorNaming([&] { ds.readFrame(key); }, depth, "40x30");
  cv::imwrite(depth, cv::Mat(30, 40, CV_16UC1, cv::Scalar(900)));
  const std::string loc = ds.framePath(key, "loc.txt");
  std::ofstream(loc) << "garbage";
  expectIoErrorNaming([&] { ds.readFrame(key); }, loc, "x,y");
  fs::remove(loc);
  expectIoErrorNaming([&] { ds.readFrame(key); }, loc, "no such file");
  const std::string crop = ds.framePath(key, "crop.png");
  const std::string c = readTextFile(crop);
  writeTextAtomic(crop, c.substr(0, c.size() / 2));
  expectIoErrorNaming([&] { ds.readFrame(key); }, crop, "truncated");
}

TEST(Washington, TurntableViewsAreEquallySpacedMaskedFramesOfOneRecording) {
  TempDir tmp;
  const std::string root = tmp.path() + "/rgbd-dataset";
  // bowl_1: video 1 has frames 1..40 (frame 7 without mask), video 2 has frames 1..10.
  for (int f = 1; f <= 40; ++f)
    writeWashingtonFrame(root, "bowl", 1, 1, f, {0, 0}, {8, 8}, 1.0, f != 7);
  for (int f = 1; f <= 10; ++f)
    writeWashingtonFrame(root, "bowl", 1, 2, f, {0, 0}, {8, 8}, 1.0, true);
  // bowl_2 has only video 2, 3 frames; cap_1 video 1, 12 frames.
  for (int f = 1; f <= 3; ++f)
    writeWashingtonFrame(root, "bowl", 2, 2, f, {0, 0}, {8, 8}, 1.0, true);
  for (int f = 1; f <= 12; ++f)
    writeWashingtonFrame(root, "cap", 1, 1, f * 5, {0, 0}, {8, 8}, 1.0, true);
  const WashingtonDataset ds(root);
  const auto v = ds.turntableViews(6);
  std::map<std::string, std::vector<int>> frames, videos, index;
  for (const auto& w : v) {
    frames[w.key.instance].push_back(w.key.frame);
    videos[w.key.instance].push_back(w.key.video);
    index[w.key.instance].push_back(w.index);
  }
  // 39 masked frames of video 1 (1..6, 8..40): positions 0, 6, 13, 19, 26, 32 of them
  // (floor(k * 39 / 6)).
  EXPECT_EQ(frames["bowl_1"], (std::vector<int>{1, 8, 15, 21, 28, 34}));
  EXPECT_EQ(videos["bowl_1"], (std::vector<int>(6, 1)));
  EXPECT_EQ(frames["bowl_2"], (std::vector<int>{1, 2, 3}));  // its lowest video, all it has
  EXPECT_EQ(videos["bowl_2"], (std::vector<int>(3, 2)));
  EXPECT_EQ(frames["cap_1"], (std::vector<int>{5, 15, 25, 35, 45, 55}));  // every other of 12
  for (const auto& [inst, idx] : index) {
    for (std::size_t k = 0; k < idx.size(); ++k) EXPECT_EQ(idx[k], static_cast<int>(k)) << inst;
  }
  const auto v2 = ds.turntableViews(36, 2);
  std::map<std::string, int> count;
  for (const auto& w : v2) {
    EXPECT_EQ(w.key.video, 2);
    ++count[w.key.instance];
  }
  EXPECT_EQ(count,
            (std::map<std::string, int>{{"bowl_1", 10}, {"bowl_2", 3}}));  // cap_1 has no video 2
  EXPECT_THROW(ds.turntableViews(0), InvalidArgument);
  EXPECT_THROW(ds.turntableViews(6, -1), InvalidArgument);
}

TEST(Washington, UnknownLayoutIsIoError) {
  TempDir tmp;
  fs::create_directories(tmp.path() + "/cats/cat_a");
  std::ofstream(tmp.path() + "/cats/cat_a/image.png") << "x";
  EXPECT_FALSE(WashingtonDataset::looksLike(tmp.path()));
  expectIoErrorNaming([&] { WashingtonDataset ds(tmp.path()); }, tmp.path(),
                      "unknown dataset layout");
  expectIoErrorNaming([&] { WashingtonDataset ds(tmp.path() + "/nope"); }, tmp.path() + "/nope",
                      "no such directory");
}
