#pragma once
//! \file point_cloud.hpp
//! Conversion between RGB-D frames and organized PCL clouds (in mop::io, not mop::core, so that
//! mop::core carries no PCL). Missing depth becomes NaN points (PCL's convention for organized
//! clouds), and NaN points become missing depth.

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "mop/core/rgbd_frame.hpp"

namespace mop {

using PointXYZRGBA = pcl::PointXYZRGBA;
using CloudXYZRGBA = pcl::PointCloud<pcl::PointXYZRGBA>;

//! Organized cloud (width × height of the frame) in the camera frame [m]. Pixels outside the
//! mask (when the frame has one) become NaN as well when `apply_mask` is true.
CloudXYZRGBA::Ptr toOrganizedCloud(const RgbdFrame& frame, bool apply_mask = false);

//! RGB-D frame from an organized cloud whose points are in the frame of `camera`. Depth is each
//! point's z; colour from its rgba. The camera must match the cloud's width and height.
RgbdFrame fromOrganizedCloud(const CloudXYZRGBA& cloud, const PinholeCamera& camera);

//! Number of points with finite x, y, z.
std::size_t countFinite(const CloudXYZRGBA& cloud);

}  // namespace mop
