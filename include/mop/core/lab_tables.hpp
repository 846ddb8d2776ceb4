#pragma once
//! \file lab_tables.hpp
//! OpenCV 4.6 builds the lookup tables of its BGR → L*a*b* conversion on first use without a
//! lock: threads that convert for the first time at once each build a set (about 4.7 MB), and
//! all but one are lost (LeakSanitizer's reports of the sanitised suite, docs/reliability.md).
//! prepareLabConversion() builds them once, before any parallel use; mop converts to L*a*b*
//! only through cvtBgrToLab, which calls it first. Header-only: the caller links
//! opencv_imgproc.

#include <mutex>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace mop {

inline void prepareLabConversion() {
  static std::once_flag once;
  std::call_once(once, [] {
    cv::Mat f(1, 1, CV_32FC3, cv::Scalar::all(0.5)), b(1, 1, CV_8UC3, cv::Scalar::all(128)), lab;
    cv::cvtColor(f, lab, cv::COLOR_BGR2Lab);
    cv::cvtColor(b, lab, cv::COLOR_BGR2Lab);
  });
}

//! cv::cvtColor(bgr, lab, cv::COLOR_BGR2Lab) with the tables built first (8-bit or float input).
inline void cvtBgrToLab(const cv::Mat& bgr, cv::Mat& lab) {
  prepareLabConversion();
  cv::cvtColor(bgr, lab, cv::COLOR_BGR2Lab);
}

}  // namespace mop
