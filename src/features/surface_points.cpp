#include "surface_points.hpp"

#include "mop/core/error.hpp"

namespace mop::features::detail {

void checkPointView(const ObjectView& view, const std::string& who) {
  if (view.points.empty()) throw DataError(who + ": the view has no point image");
  if (view.points.type() != CV_32FC3)
    throw DataError(who + ": the point image must be CV_32FC3 (x y z [m]), got type " +
                    std::to_string(view.points.type()));
  if (!view.mask.empty()) {
    if (view.mask.type() != CV_8UC1)
      throw DataError(who + ": the mask must be CV_8UC1, got type " +
                      std::to_string(view.mask.type()));
    if (view.mask.size() != view.points.size())
      throw DataError(who + ": the mask is " + std::to_string(view.mask.cols) + "x" +
                      std::to_string(view.mask.rows) + " but the point image is " +
                      std::to_string(view.points.cols) + "x" + std::to_string(view.points.rows));
  }
}

std::vector<Eigen::Vector3f> collectObjectPoints(const ObjectView& view, int step,
                                                 std::vector<int>* pixels) {
  std::vector<Eigen::Vector3f> out;
  if (pixels) pixels->clear();
  const int rows = view.points.rows, cols = view.points.cols;
  out.reserve(static_cast<std::size_t>(rows / step + 1) *
              static_cast<std::size_t>(cols / step + 1));
  for (int r = 0; r < rows; r += step) {
    const cv::Vec3f* p = view.points.ptr<cv::Vec3f>(r);
    const uchar* m = view.mask.empty() ? nullptr : view.mask.ptr<uchar>(r);
    for (int c = 0; c < cols; c += step) {
      if (m && m[c] == 0) continue;
      if (!isFinitePoint(p[c])) continue;
      out.emplace_back(p[c][0], p[c][1], p[c][2]);
      if (pixels) pixels->push_back(r * cols + c);
    }
  }
  return out;
}

}  // namespace mop::features::detail
