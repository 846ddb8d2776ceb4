#pragma once
// Seeded synthetic test images for the 2D descriptors.

#include <opencv2/imgproc.hpp>

#include "mop/core/rng.hpp"

namespace mop::test {

//! A textured grey image: random filled ellipses of many sizes and intensities, lightly
//! blurred (blob structure at all scales, as SURF and self-similarity need).
inline cv::Mat texturedImage(int width, int height, std::uint64_t seed, int shapes = 400) {
  Rng rng(seed);
  cv::Mat img(height, width, CV_8UC1, cv::Scalar(128));
  for (int i = 0; i < shapes; ++i) {
    const cv::Point c(static_cast<int>(rng.uniformInt(0, width - 1)),
                      static_cast<int>(rng.uniformInt(0, height - 1)));
    const double r = std::exp(rng.uniform(std::log(2.0), std::log(30.0)));
    const cv::Size axes(static_cast<int>(r), static_cast<int>(r * rng.uniform(0.5, 1.0)));
    cv::ellipse(img, c, axes, rng.uniform(0, 180), 0, 360,
                cv::Scalar(static_cast<double>(rng.uniformInt(0, 255))), cv::FILLED, cv::LINE_AA);
  }
  cv::GaussianBlur(img, img, cv::Size(0, 0), 1.0);
  return img;
}

}  // namespace mop::test
