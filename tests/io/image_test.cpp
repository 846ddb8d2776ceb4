// io::writeImageAtomic: the encoder parameters reach OpenCV, the pixels survive, bad input names
// the file and leaves nothing behind.

#include "mop/io/image.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"

using namespace mop;
namespace fs = std::filesystem;

namespace {
cv::Mat pattern() {
  cv::Mat m(48, 64, CV_8UC3);
  cv::randu(m, cv::Scalar::all(0), cv::Scalar::all(255));
  m(cv::Rect(0, 0, 32, 48)).setTo(cv::Scalar(10, 200, 30));  // a compressible half
  return m;
}
}  // namespace

TEST(WriteImageAtomic, PngLevelsKeepThePixelsAndChangeOnlyTheSize) {
  TempDir dir;
  const cv::Mat m = pattern();
  const std::string fast = dir.path() + "/fast.png", best = dir.path() + "/best.png",
                    dflt = dir.path() + "/default.png";
  io::writeImageAtomic(fast, m, 0);
  io::writeImageAtomic(best, m, 9);
  io::writeImageAtomic(dflt, m, std::vector<int>{});
  for (const auto& f : {fast, best, dflt}) {
    const cv::Mat back = cv::imread(f, cv::IMREAD_COLOR);
    ASSERT_FALSE(back.empty()) << f;
    EXPECT_EQ(cv::norm(back, m, cv::NORM_INF), 0.0) << f;
  }
  EXPECT_LT(fs::file_size(best), fs::file_size(fast));  // level 0 stores, level 9 deflates
  // The empty parameter list is OpenCV's own default encoding, byte for byte.
  std::vector<uchar> ref;
  ASSERT_TRUE(cv::imencode(".png", m, ref));
  EXPECT_EQ(fs::file_size(dflt), ref.size());
}

TEST(WriteImageAtomic, JpegQualityIsPassedOnAndBadInputIsNamed) {
  TempDir dir;
  const cv::Mat m = pattern();
  const std::string low = dir.path() + "/low.jpg", high = dir.path() + "/high.jpg";
  io::writeImageAtomic(low, m, std::vector<int>{cv::IMWRITE_JPEG_QUALITY, 20});
  io::writeImageAtomic(high, m, std::vector<int>{cv::IMWRITE_JPEG_QUALITY, 95});
  EXPECT_LT(fs::file_size(low), fs::file_size(high));
  EXPECT_THROW(io::writeImageAtomic(dir.path() + "/empty.png", cv::Mat(), std::vector<int>{}),
               DataError);
  const std::string unknown = dir.path() + "/image.unknown-format";
  try {
    io::writeImageAtomic(unknown, m, std::vector<int>{});
    ADD_FAILURE() << "an unknown format was written";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("image.unknown-format"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(unknown));
  EXPECT_FALSE(fs::exists(dir.path() + "/empty.png"));
  std::size_t left = 0;
  for (const auto& e : fs::directory_iterator(dir.path()))
    left += e.path().filename().string()[0] == '.';
  EXPECT_EQ(left, 0u);  // no temporaries
}
