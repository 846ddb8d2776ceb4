#pragma once
//! \file washington.hpp
//! The Washington RGB-D Object Dataset layout (Lai et al. 2011, cited in sec. 2.2):
//! `rgbd-dataset/<cat>/<cat>_<inst>/<cat>_<inst>_<video>_<frame>_{crop.png, depthcrop.png,
//! maskcrop.png, loc.txt}`. Crops are cut from 640×480 Kinect frames: depth is 16-bit
//! millimetres (0 = missing) registered to the colour crop, loc.txt holds the crop's top-left
//! corner "x,y" in the full frame, and the camera has focal length 570.3 px and principal point
//! (320, 240) in the full frame.

#include <map>
#include <string>
#include <vector>

#include "mop/core/rgbd_frame.hpp"

namespace mop::io {

//! Camera constants of the dataset.
struct WashingtonCamera {
  static constexpr double kFocal = 570.3;  //!< fx = fy [px]
  static constexpr double kCx = 320.0;     //!< principal point in the full 640×480 frame [px]
  static constexpr double kCy = 240.0;
  static constexpr double kDepthScale = 0.001;  //!< metres per depth count (mm)
};

struct WashingtonFrameKey {
  std::string category;  //!< e.g. "coffee_mug"
  std::string instance;  //!< e.g. "coffee_mug_1"
  int video = 0;         //!< recording sequence (1, 2, 4: camera elevations 30°, 45°, 60°)
  int frame = 0;
  std::string stem() const;  //!< "<instance>_<video>_<frame>"
  bool operator<(const WashingtonFrameKey& o) const;
};

//! One view of the categorization protocol: a frame and its position on the turntable.
struct WashingtonView {
  WashingtonFrameKey key;
  int index = 0;  //!< 0 … views−1 in turntable order (even = training, odd = test; sec. 2.6.1)
};

class WashingtonDataset {
 public:
  //! `root` is the `rgbd-dataset` directory (holding the category directories) or a directory
  //! containing `rgbd-dataset/`. Scans the layout; IoError "unknown dataset layout" when no
  //! `<cat>/<cat>_<n>/<cat>_<n>_<video>_<frame>_crop.png` is found.
  explicit WashingtonDataset(const std::string& root);
  static bool looksLike(const std::string& dir);

  const std::string& root() const { return root_; }
  //! category → its instances, sorted.
  const std::map<std::string, std::vector<std::string>>& instances() const { return instances_; }
  std::vector<std::string> categories() const;
  std::size_t instanceCount() const;
  //! Every frame with a crop.png, sorted by category, instance, video, frame.
  const std::vector<WashingtonFrameKey>& frames() const { return frames_; }

  //! Reads one frame: colour crop, depth [m], mask (when maskcrop.png exists) and the crop's
  //! camera (cx = 320 − loc.x, cy = 240 − loc.y). IoError names the offending file.
  RgbdFrame readFrame(const WashingtonFrameKey& key) const;
  std::string framePath(const WashingtonFrameKey& key, const std::string& suffix) const;

  //! The turntable views of the categorization protocol (sec. 2.6.1: 36 per object, one every
  //! 10°): per instance, `views` frames equally spaced in frame order over one recording —
  //! `video` (0 = the instance's lowest-numbered one, 30° elevation in the dataset) — among the
  //! frames that have a maskcrop.png (an object without a mask cannot be cut out of its
  //! background). An instance with fewer such frames contributes all of them; one without the
  //! recording, none. Sorted by category, instance, index. InvalidArgument when views < 1 or
  //! video < 0.
  std::vector<WashingtonView> turntableViews(int views = 36, int video = 0) const;

 private:
  std::string root_;
  std::map<std::string, std::vector<std::string>> instances_;
  std::vector<WashingtonFrameKey> frames_;
};

}  // namespace mop::io
