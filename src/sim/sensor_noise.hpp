#pragma once
// Private to mop::sim: noise shared by the sensor models.

#include <cstdint>
#include <opencv2/core.hpp>

namespace mop::sim {

//! Adds seeded Gaussian noise of σ = `sigma` counts to a CV_8UC3 image (saturating).
void addColorNoise(cv::Mat& img, double sigma, std::uint64_t seed);

}  // namespace mop::sim
