#pragma once
//! \file describe.hpp
//! What `mop info` prints for the files and folders mop::io reads: a cheap test of the path
//! (`is…`: by name or a header peek) and a description (`describe…`: reads and validates; JSON
//! with "kind" and "path"; IoError naming the file). The clouds, Washington folders and cloud
//! folders are described in describe.cpp, without the image codecs (the `mop` front links it);
//! the Kinect frames and mop datasets in describe_frames.cpp.

#include <string>

#include "mop/core/json.hpp"

namespace mop::io {

bool isPcdPath(const std::string& path);
Json describeCloud(const std::string& path);  //!< {"kind": "cloud", "points", "fields", ...}
bool isKinectFramePath(const std::string& path);
Json describeKinectFrame(const std::string& path);  //!< {"kind": "rgbd_frame", ...}
bool isMopDatasetPath(const std::string& path);
Json describeMopDataset(const std::string& path);  //!< {"kind": "mop_dataset", ...}
bool isWashingtonPath(const std::string& path);
Json describeWashington(const std::string& path);  //!< {"kind": "washington_dataset", ...}
bool isCloudDirectory(const std::string& path);
Json describeCloudDirectory(const std::string& path);  //!< {"kind": "cloud_directory", ...}

}  // namespace mop::io
