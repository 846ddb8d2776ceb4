#include "mop/active/keyframe_feature.hpp"

#include <opencv2/imgproc.hpp>

#include "mop/core/check.hpp"
#include "mop/core/error.hpp"
#include "mop/core/lab_tables.hpp"

namespace mop::active {

void FourierKeyframeOptions::validate() const {
  requireField(size >= 8 && size <= 512, "FourierKeyframeOptions.size", size, "must be in 8..512");
  requireField(window >= 1 && window % 2 == 1 && window <= size, "FourierKeyframeOptions.window",
               window, "must be odd and <= size");
}

Eigen::VectorXf fourierKeyframeFeature(const cv::Mat& bgr, const cv::Mat& mask,
                                       const FourierKeyframeOptions& options) {
  options.validate();
  if (bgr.type() != CV_8UC3 || mask.type() != CV_8UC1 || bgr.size() != mask.size())
    throw InvalidArgument(
        "fourierKeyframeFeature: needs a CV_8UC3 image and a CV_8UC1 mask of its size");
  const int w = options.window, half = w / 2;
  Eigen::VectorXf out = Eigen::VectorXf::Zero(3 * w * w);
  const cv::Rect box = cv::boundingRect(mask);
  if (box.area() == 0) return out;
  cv::Mat lab;
  cv::Mat crop;
  bgr(box).convertTo(crop, CV_32FC3, 1.0 / 255.0);
  cvtBgrToLab(crop, lab);  // L ∈ [0, 100], a, b ∈ about [−127, 127]
  const cv::Mat m = mask(box);
  const cv::Scalar mean = cv::mean(lab, m);
  cv::Mat filled(lab.size(), lab.type(), mean);
  lab.copyTo(filled, m);
  cv::Mat small;
  cv::resize(filled, small, cv::Size(options.size, options.size), 0, 0, cv::INTER_AREA);
  std::vector<cv::Mat> planes;
  cv::split(small, planes);
  int n = 0;
  for (const cv::Mat& p : planes) {
    cv::Mat spec;
    cv::dft(p, spec, cv::DFT_COMPLEX_OUTPUT);
    for (int dy = -half; dy <= half; ++dy)
      for (int dx = -half; dx <= half; ++dx) {
        const int y = (dy + options.size) % options.size, x = (dx + options.size) % options.size;
        const cv::Vec2f c = spec.at<cv::Vec2f>(y, x);
        out[n++] = std::hypot(c[0], c[1]);
      }
  }
  const float norm = out.norm();
  if (norm > 0) out /= norm;
  return out;
}

}  // namespace mop::active
