// Kinect frame naming (kinect.hpp), apart from the readers: `mop info` matches names without
// linking the image codecs (no reference to image.cpp from this file).
#include <cstring>
#include <filesystem>

#include "mop/core/error.hpp"
#include "mop/io/kinect.hpp"

namespace fs = std::filesystem;

namespace mop::io {

namespace {
bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
}  // namespace

KinectFramePaths kinectFramePaths(const std::string& path) {
  std::string stem;
  for (const char* suffix : {"_depth.tiff", "_rgb.tiff", "_depth.tif", "_rgb.tif", ".xml"})
    if (endsWith(path, suffix)) {
      stem = path.substr(0, path.size() - std::strlen(suffix));
      break;
    }
  if (stem.empty()) {
    std::error_code ec;
    if (fs::exists(path + "_depth.tiff", ec)) stem = path;
  }
  if (stem.empty())
    throw IoError(path,
                  "not a Kinect frame (expected <stem>_depth.tiff, <stem>_rgb.tiff or "
                  "<stem>.xml)");
  return {stem + "_depth.tiff", stem + "_rgb.tiff", stem + ".xml"};
}

bool looksLikeKinectFrame(const std::string& path) {
  return endsWith(path, "_depth.tiff") || endsWith(path, "_rgb.tiff") ||
         endsWith(path, "_depth.tif") || endsWith(path, "_rgb.tif");
}

}  // namespace mop::io
