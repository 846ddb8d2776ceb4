#include "mop/core/rgbd_frame.hpp"

#include <cmath>
#include <sstream>

#include "mop/core/error.hpp"

namespace mop {

std::size_t RgbdFrame::validDepthCount() const {
  std::size_t n = 0;
  for (int y = 0; y < depth.rows; ++y) {
    const float* d = depth.ptr<float>(y);
    const uchar* m = mask.empty() ? nullptr : mask.ptr<uchar>(y);
    for (int x = 0; x < depth.cols; ++x)
      if (isValidDepth(d[x]) && (!m || m[x])) ++n;
  }
  return n;
}

void RgbdFrame::validate(const std::string& what) const {
  auto fail = [&](const std::string& p) { throw DataError(what + ": " + p); };
  if (color.empty()) fail("colour image is empty");
  if (color.type() != CV_8UC3) fail("colour image must be 8-bit 3-channel");
  if (depth.empty()) fail("depth image is empty");
  if (depth.type() != CV_32FC1) fail("depth image must be 32-bit float metres");
  if (depth.size() != color.size()) {
    std::ostringstream s;
    s << "colour is " << color.cols << "x" << color.rows << " but depth is " << depth.cols << "x"
      << depth.rows;
    fail(s.str());
  }
  if (!mask.empty() && (mask.type() != CV_8UC1 || mask.size() != color.size()))
    fail("mask must be 8-bit single-channel of the colour image's size");
  if (camera.width() != color.cols || camera.height() != color.rows) {
    std::ostringstream s;
    s << "camera is " << camera.width() << "x" << camera.height() << " but images are "
      << color.cols << "x" << color.rows;
    fail(s.str());
  }
}

}  // namespace mop
