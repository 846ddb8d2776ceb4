#pragma once
//! \file scene_input.hpp
//! The input of the table-top commands (`mop scene`, `mop bench scene`): a PCD cloud, or a Kinect
//! frame (<stem>_depth.tiff, <stem>_rgb.tiff, <stem>.xml; any of them or the stem names it) turned
//! into an organized cloud. A frame carries its camera; a PCD cloud does not (the pipeline fits
//! one when it needs it).

#include <optional>
#include <string>

#include "mop/core/camera.hpp"
#include "mop/io/point_cloud.hpp"

namespace mop::io {

struct SceneInput {
  CloudXYZRGBA cloud;
  std::optional<PinholeCamera> camera;  //!< a Kinect frame's camera; none for PCD clouds
  std::string stem;                     //!< the file's stem (the frame's), for output names
  bool kinect_frame = false;
};

//! True when `path` names a Kinect frame: one of its files, or its stem / .xml with the depth
//! TIFF beside it.
bool isKinectFrameInput(const std::string& path);

//! Reads a PCD cloud (io::readPcdXYZRGBA) or a Kinect frame (io::readKinectFrame); IoError /
//! DataError naming the file otherwise.
SceneInput readSceneInput(const std::string& path);

}  // namespace mop::io
