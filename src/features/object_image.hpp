#pragma once
// Private helpers shared by the 2D descriptors: checking a view's colour image and mask, and
// the grey image of the segmented object (pixels outside the mask set to 0) cropped to the
// mask's bounding box plus a margin.

#include <opencv2/core.hpp>
#include <string>

#include "mop/features/descriptor.hpp"

namespace mop::features::detail {

//! DataError "<who>: ..." unless color is non-empty CV_8UC3 and mask is empty or CV_8UC1 of
//! the same size.
void checkColorView(const ObjectView& view, const std::string& who);

//! Bounding box of the mask's non-zero pixels (the whole image when the mask is empty; an empty
//! rectangle when the mask has no object pixel).
cv::Rect maskBox(const ObjectView& view);

struct GrayObject {
  cv::Rect roi;  //!< crop rectangle in the view's pixel grid
  cv::Mat gray;  //!< CV_8UC1 crop of the grey image, 0 outside the mask
  cv::Mat mask;  //!< CV_8UC1 crop of the mask (all 255 when the view has none)
};

//! The masked grey object cropped to maskBox() grown by `margin` px (clipped to the image).
//! roi is empty when the mask has no object pixel.
GrayObject grayObject(const ObjectView& view, int margin);

}  // namespace mop::features::detail
