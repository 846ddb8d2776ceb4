#pragma once
//! \file kinect.hpp
//! Kinect frames as recorded by PCL's tools: `<stem>_depth.tiff` (16-bit, depth counts; metres =
//! count × z_multiplication_factor, 0 = missing), `<stem>_rgb.tiff` (8-bit colour) and
//! `<stem>.xml` (rgb and depth intrinsics, depth factor). The depth is registered to the colour
//! image (same pixel grid), as in the Kinect's registered-depth mode.

#include <string>

#include "mop/core/camera.hpp"
#include "mop/core/rgbd_frame.hpp"

namespace mop::io {

//! The three files of one frame.
struct KinectFramePaths {
  std::string depth;  //!< <stem>_depth.tiff
  std::string rgb;    //!< <stem>_rgb.tiff
  std::string xml;    //!< <stem>.xml
};

//! Paths of the frame that `path` belongs to: any of the three files, or the common stem.
//! Throws IoError when `path` does not follow the naming.
KinectFramePaths kinectFramePaths(const std::string& path);
//! True when `path` names one of a Kinect frame's files (by name only; nothing is read).
bool looksLikeKinectFrame(const std::string& path);

//! Contents of the intrinsics XML (its width/height are not in the file: 0 until known).
struct KinectIntrinsics {
  double rgb_fx = 0, rgb_fy = 0, rgb_cx = 0, rgb_cy = 0;          //!< [px]
  double depth_fx = 0, depth_fy = 0, depth_cx = 0, depth_cy = 0;  //!< [px]
  double depth_factor = 0.001;  //!< metres per depth count (z_multiplication_factor)
};
//! Parses the XML; IoError names the file and the missing/bad element.
KinectIntrinsics readKinectIntrinsics(const std::string& xml_path);

//! Reads a frame: colour CV_8UC3, depth CV_32FC1 metres (0 = missing), camera from the rgb
//! intrinsics. IoError (naming the file) for a missing/truncated file, an 8-bit depth image,
//! colour and depth of different sizes, or depth intrinsics that differ from the colour ones
//! (an unregistered frame).
RgbdFrame readKinectFrame(const std::string& path);

}  // namespace mop::io
