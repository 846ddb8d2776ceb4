// mop::io: a PNG written and read back holds the same pixels (OpenCV's codecs behind io).
#include <cstdio>
#include <filesystem>
#include <opencv2/core.hpp>

#include "mop/io/image.hpp"

int main() {
  cv::Mat img(8, 12, CV_8UC3);
  cv::randu(img, 0, 255);
  const std::string path = (std::filesystem::temp_directory_path() / "mop_use_io.png").string();
  mop::io::writeImageAtomic(path, img);
  const cv::Mat back = mop::io::readColorImage(path);
  std::filesystem::remove(path);
  const bool same = back.size() == img.size() && cv::norm(back, img, cv::NORM_INF) == 0;
  std::printf("io: %s, round trip %s\n", mop::io::describeType(back.type()).c_str(),
              same ? "identical" : "DIFFERENT");
  return same ? 0 : 1;
}
