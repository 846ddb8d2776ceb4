#include "mop/io/scene_input.hpp"

#include <filesystem>

#include "mop/core/error.hpp"
#include "mop/io/kinect.hpp"
#include "mop/io/pcd.hpp"

namespace mop::io {

namespace fs = std::filesystem;

bool isKinectFrameInput(const std::string& path) {
  if (looksLikeKinectFrame(path)) return true;
  if (fs::path(path).extension() == ".pcd") return false;
  // The frame's .xml or its stem.
  std::error_code ec;
  try {
    return fs::exists(kinectFramePaths(path).depth, ec);
  } catch (const IoError&) {
    return false;
  }
}

SceneInput readSceneInput(const std::string& path) {
  SceneInput in;
  if (isKinectFrameInput(path)) {
    const RgbdFrame f = readKinectFrame(path);
    in.cloud = *toOrganizedCloud(f);
    in.camera = f.camera;
    in.stem = fs::path(kinectFramePaths(path).xml).stem().string();
    in.kinect_frame = true;
    return in;
  }
  in.cloud = *readPcdXYZRGBA(path);
  in.stem = fs::path(path).stem().string();
  return in;
}

}  // namespace mop::io
