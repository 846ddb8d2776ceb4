#pragma once
//! \file image.hpp
//! Checked image input/output on OpenCV's codecs: every reader verifies that the file exists,
//! decodes completely and has the expected pixel type, and names the file when it does not;
//! every writer writes atomically (temporary sibling + rename).

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace mop::io {

//! Human-readable pixel type ("8-bit 3-channel", "16-bit 1-channel", ...).
std::string describeType(int cv_type);

//! Colour image as CV_8UC3 BGR. 8-bit grey or BGRA files are converted; any other depth
//! (e.g. 16-bit) is an IoError naming the file.
cv::Mat readColorImage(const std::string& path);
//! Raw 16-bit single-channel depth image (CV_16UC1) exactly as stored. An 8-bit or
//! multi-channel file is an IoError ("expected 16-bit single-channel depth ...").
cv::Mat readDepth16(const std::string& path);
//! Metric depth CV_32FC1 [m] from a 16-bit file (count × metres_per_count) or a 32-bit float
//! file (already metres). 8-bit or multi-channel files are an IoError naming the file.
cv::Mat readDepthMetres(const std::string& path, double metres_per_count);
//! 8-bit single-channel mask (CV_8UC1); nonzero = object. Other types are an IoError.
cv::Mat readMask(const std::string& path);

//! Metric depth CV_32FC1 [m] from raw counts: z = count * metres_per_count; 0 stays 0 (missing).
cv::Mat depthCountsToMetres(const cv::Mat& counts16, double metres_per_count);
//! Raw counts from metric depth [m]: round(z / metres_per_count); missing (0, NaN, negative)
//! becomes 0. Depth beyond 65535 counts is a DataError (never silently clipped).
cv::Mat depthMetresToCounts(const cv::Mat& depth_m, double metres_per_count);

//! Writes any image OpenCV can encode for the path's extension, atomically. PNG is written
//! with compression level `png_compression` (0-9).
void writeImageAtomic(const std::string& path, const cv::Mat& image, int png_compression = 3);
//! The same with OpenCV's encoder parameters as given (cv::imwrite's `params`; empty: the
//! encoder's defaults, e.g. PNG level 1 with the RLE strategy, JPEG quality 95).
void writeImageAtomic(const std::string& path, const cv::Mat& image,
                      const std::vector<int>& params);

}  // namespace mop::io
