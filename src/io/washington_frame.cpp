// WashingtonDataset::readFrame, apart from the layout scan of washington.cpp: `mop info` lists
// a dataset without linking the image codecs.
#include <filesystem>
#include <sstream>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/io/image.hpp"
#include "mop/io/washington.hpp"

namespace fs = std::filesystem;

namespace mop::io {

RgbdFrame WashingtonDataset::readFrame(const WashingtonFrameKey& key) const {
  const std::string crop = framePath(key, "crop.png");
  const std::string depth = framePath(key, "depthcrop.png");
  const std::string mask = framePath(key, "maskcrop.png");
  const std::string loc = framePath(key, "loc.txt");
  RgbdFrame f;
  f.color = readColorImage(crop);
  const cv::Mat counts = readDepth16(depth);
  if (counts.size() != f.color.size()) {
    std::ostringstream s;
    s << "depth crop is " << counts.cols << "x" << counts.rows << " but " << crop << " is "
      << f.color.cols << "x" << f.color.rows;
    throw IoError(depth, s.str());
  }
  f.depth = depthCountsToMetres(counts, WashingtonCamera::kDepthScale);
  std::error_code ec;
  if (fs::exists(mask, ec)) {
    f.mask = readMask(mask);
    if (f.mask.size() != f.color.size()) throw IoError(mask, "mask and colour crop differ in size");
    cv::Mat bin;
    cv::compare(f.mask, 0, bin, cv::CMP_GT);  // masks may hold 1 or 255 for the object
    f.mask = bin;
  }
  // loc.txt: "x,y" (top-left corner of the crop in the 640×480 frame).
  const std::string text = readTextFile(loc);
  std::istringstream in(text);
  double lx = 0, ly = 0;
  char comma = 0;
  if (!(in >> lx >> comma >> ly) || comma != ',' || lx < 0 || ly < 0 || lx >= 640 || ly >= 480)
    throw IoError(loc,
                  "expected 'x,y' with the crop's top-left corner in the 640x480 frame, got '" +
                      text.substr(0, 40) + "'");
  Intrinsics in_k;
  in_k.fx = in_k.fy = WashingtonCamera::kFocal;
  in_k.cx = WashingtonCamera::kCx - lx;
  in_k.cy = WashingtonCamera::kCy - ly;
  in_k.width = f.color.cols;
  in_k.height = f.color.rows;
  f.camera = PinholeCamera(in_k);
  f.validate(crop);
  return f;
}

}  // namespace mop::io
