#include "mop/io/image.hpp"

#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <vector>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"

namespace mop::io {

std::string describeType(int t) {
  const int depth = CV_MAT_DEPTH(t);
  const char* d = depth == CV_8U    ? "8-bit"
                  : depth == CV_8S  ? "8-bit signed"
                  : depth == CV_16U ? "16-bit"
                  : depth == CV_16S ? "16-bit signed"
                  : depth == CV_32S ? "32-bit integer"
                  : depth == CV_32F ? "32-bit float"
                  : depth == CV_64F ? "64-bit float"
                                    : "unknown-depth";
  std::ostringstream s;
  s << d << " " << CV_MAT_CN(t) << "-channel";
  return s.str();
}

namespace {

// Decodes the whole file from memory so that a truncated file cannot be half-read lazily;
// OpenCV returns an empty matrix for files its codecs reject (truncated PNG/TIFF included).
cv::Mat decode(const std::string& path, int flags) {
  requireFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "cannot open for reading");
  std::vector<uchar> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.empty()) throw IoError(path, "empty file");
  cv::Mat img;
  try {
    img = cv::imdecode(bytes, flags);
  } catch (const cv::Exception& e) {
    throw IoError(path, std::string("cannot decode image: ") + e.what());
  }
  if (img.empty())
    throw IoError(path, "cannot decode image (unknown format, truncated or corrupt file)");
  return img;
}

}  // namespace

cv::Mat readColorImage(const std::string& path) {
  cv::Mat img = decode(path, cv::IMREAD_UNCHANGED);
  if (img.depth() != CV_8U)
    throw IoError(path, "expected an 8-bit colour image, got " + describeType(img.type()));
  if (img.channels() == 3) return img;
  cv::Mat bgr;
  if (img.channels() == 1)
    cv::cvtColor(img, bgr, cv::COLOR_GRAY2BGR);
  else if (img.channels() == 4)
    cv::cvtColor(img, bgr, cv::COLOR_BGRA2BGR);
  else
    throw IoError(path, "expected an 8-bit colour image, got " + describeType(img.type()));
  return bgr;
}

cv::Mat readDepth16(const std::string& path) {
  cv::Mat img = decode(path, cv::IMREAD_UNCHANGED | cv::IMREAD_ANYDEPTH);
  if (img.type() != CV_16UC1)
    throw IoError(path, "expected 16-bit single-channel depth, got " + describeType(img.type()));
  return img;
}

cv::Mat readDepthMetres(const std::string& path, double metres_per_count) {
  cv::Mat img = decode(path, cv::IMREAD_UNCHANGED | cv::IMREAD_ANYDEPTH);
  if (img.type() == CV_16UC1) return depthCountsToMetres(img, metres_per_count);
  if (img.type() == CV_32FC1) return img;
  throw IoError(path, "expected 16-bit or 32-bit float single-channel depth, got " +
                          describeType(img.type()));
}

cv::Mat readMask(const std::string& path) {
  cv::Mat img = decode(path, cv::IMREAD_UNCHANGED);
  if (img.type() != CV_8UC1)
    throw IoError(path, "expected an 8-bit single-channel mask, got " + describeType(img.type()));
  return img;
}

cv::Mat depthCountsToMetres(const cv::Mat& counts16, double metres_per_count) {
  if (counts16.type() != CV_16UC1)
    throw DataError("depth counts must be 16-bit single-channel, got " +
                    describeType(counts16.type()));
  cv::Mat m;
  counts16.convertTo(m, CV_32FC1, metres_per_count);
  return m;
}

cv::Mat depthMetresToCounts(const cv::Mat& depth_m, double metres_per_count) {
  if (depth_m.type() != CV_32FC1)
    throw DataError("metric depth must be 32-bit float single-channel, got " +
                    describeType(depth_m.type()));
  if (!(metres_per_count > 0)) throw DataError("depth scale must be positive");
  cv::Mat out(depth_m.size(), CV_16UC1);
  for (int y = 0; y < depth_m.rows; ++y) {
    const float* d = depth_m.ptr<float>(y);
    std::uint16_t* o = out.ptr<std::uint16_t>(y);
    for (int x = 0; x < depth_m.cols; ++x) {
      const float z = d[x];
      if (!(z > 0) || !std::isfinite(z)) {
        o[x] = 0;
        continue;
      }
      const double c = std::round(z / metres_per_count);
      if (c > 65535.0) {
        std::ostringstream s;
        s << "depth " << z << " m at pixel (" << x << ", " << y << ") exceeds the 16-bit range ("
          << 65535 * metres_per_count << " m at " << metres_per_count << " m per count)";
        throw DataError(s.str());
      }
      o[x] = static_cast<std::uint16_t>(std::max(1.0, c));  // a measured value never becomes 0
    }
  }
  return out;
}

void writeImageAtomic(const std::string& path, const cv::Mat& image, int png_compression) {
  writeImageAtomic(path, image, std::vector<int>{cv::IMWRITE_PNG_COMPRESSION, png_compression});
}

void writeImageAtomic(const std::string& path, const cv::Mat& image,
                      const std::vector<int>& params) {
  if (image.empty()) throw DataError(path + ": refusing to write an empty image");
  writeFileAtomic(path, [&](const std::string& tmp) {
    bool ok = false;
    try {
      ok = cv::imwrite(tmp, image, params);
    } catch (const cv::Exception& e) {
      throw IoError(path, std::string("cannot encode image: ") + e.what());
    }
    if (!ok) throw IoError(path, "cannot write image (" + describeType(image.type()) + ")");
  });
}

}  // namespace mop::io
