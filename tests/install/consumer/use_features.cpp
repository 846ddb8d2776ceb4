// mop::features: the colour histogram of any image sums to one.
#include <cstdio>
#include <numeric>
#include <opencv2/core.hpp>

#include "mop/features/color_histogram.hpp"

int main() {
  mop::features::ObjectView v;
  v.color = cv::Mat(16, 16, CV_8UC3);
  cv::randu(v.color, 0, 255);
  const mop::features::ColorHistogram h;
  const auto x = h.compute(v);
  const double sum = std::accumulate(x.begin(), x.end(), 0.0);
  std::printf("features: %zu bins, sum %.6f\n", x.size(), sum);
  return static_cast<int>(x.size()) == h.dim() && std::abs(sum - 1.0) < 1e-4 ? 0 : 1;
}
