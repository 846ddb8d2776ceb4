#pragma once
// Private helpers of the 3D descriptors: checking an ObjectView's point image and collecting the
// valid object points of its organized grid.

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "mop/features/descriptor.hpp"

namespace mop::features::detail {

//! Throws DataError ("<who>: ...") unless `view.points` is a non-empty CV_32FC3 image and the
//! mask, when present, is CV_8UC1 of the same size.
void checkPointView(const ObjectView& view, const std::string& who);

inline bool isFinitePoint(const cv::Vec3f& p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

//! True when pixel (row r, column c) is on the object (inside the mask, when there is one) and
//! holds a finite 3D point.
inline bool isObjectPixel(const ObjectView& view, int r, int c) {
  if (!view.mask.empty() && view.mask.at<uchar>(r, c) == 0) return false;
  return isFinitePoint(view.points.at<cv::Vec3f>(r, c));
}

//! Object points on a pixel grid of spacing `step` (rows and columns 0, step, 2·step, ...),
//! in row-major scan order. `pixels`, when given, receives r·cols + c of every point.
std::vector<Eigen::Vector3f> collectObjectPoints(const ObjectView& view, int step,
                                                 std::vector<int>* pixels = nullptr);

}  // namespace mop::features::detail
