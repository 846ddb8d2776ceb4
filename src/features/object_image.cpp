#include "object_image.hpp"

#include <opencv2/imgproc.hpp>

#include "mop/core/error.hpp"

namespace mop::features::detail {

void checkColorView(const ObjectView& view, const std::string& who) {
  if (view.color.empty()) throw DataError(who + ": the view has no colour image");
  if (view.color.type() != CV_8UC3)
    throw DataError(who + ": colour image must be CV_8UC3 BGR (type " +
                    std::to_string(view.color.type()) + ")");
  if (!view.mask.empty() && (view.mask.type() != CV_8UC1 || view.mask.size() != view.color.size()))
    throw DataError(who + ": mask must be CV_8UC1 of the colour image's size");
}

cv::Rect maskBox(const ObjectView& view) {
  if (view.mask.empty()) return cv::Rect(0, 0, view.color.cols, view.color.rows);
  return cv::boundingRect(view.mask);
}

GrayObject grayObject(const ObjectView& view, int margin) {
  GrayObject g;
  const cv::Rect box = maskBox(view);
  if (box.empty()) return g;
  const cv::Rect image(0, 0, view.color.cols, view.color.rows);
  g.roi =
      cv::Rect(box.x - margin, box.y - margin, box.width + 2 * margin, box.height + 2 * margin) &
      image;
  cv::cvtColor(view.color(g.roi), g.gray, cv::COLOR_BGR2GRAY);
  if (view.mask.empty()) {
    g.mask = cv::Mat(g.roi.size(), CV_8UC1, cv::Scalar(255));
  } else {
    g.mask = view.mask(g.roi).clone();
    g.gray.setTo(0, g.mask == 0);
  }
  return g;
}

}  // namespace mop::features::detail
