#pragma once
//! \file fused_view_file.hpp
//! One ToF / colour image pair fused from files and written as a fused-view folder (`mop fuse`):
//! fused_color.png, fused_valid.png, fused_cloud.pcd (organized, colour camera frame) and
//! fused.json (format "mop-fused-view", docs/formats.md).

#include <string>

#include "mop/core/json.hpp"
#include "mop/core/options.hpp"
#include "mop/core/progress.hpp"
#include "mop/fusion/tof_to_color.hpp"

namespace mop::fusion {

struct FuseFilesOptions {
  std::string color;           //!< colour image (8-bit, the colour camera's resolution)
  std::string depth;           //!< ToF depth: 16-bit counts (× depth_scale) or 32-bit float metres
  std::string calibration;     //!< ToF/colour calibration JSON
  double depth_scale = 0.001;  //!< metres per count of a 16-bit depth image
  TofToColorOptions fusion;

  template <class Self, class V>
  static void describeFields(Self& o, V& v) {
    using options::field;
    v(o.color, field("--color", "colour image (8-bit, the colour camera's resolution)").required());
    v(o.depth, field("--depth",
                     "ToF depth image: 16-bit counts (see --depth-scale) or 32-bit "
                     "float metres")
                   .required());
    v(o.calibration,
      field("--calibration", "ToF/colour calibration JSON (docs/formats.md)").required());
    v(o.depth_scale, field("--depth-scale", "metres per count of a 16-bit depth image").positive());
    v(o.fusion.upsample_factor,
      field("--upsample", "bilinear depth upsampling factor (thesis: 3)").range(1, 16));
    v(o.fusion.radial_depth,
      field("--radial-depth", "depth holds distances along the rays, not z"));
  }
};

//! Reads the three files and fuses them. IoError naming the colour or depth file when its size
//! is not the calibration's camera's, or when the depth has no pixel that fuses.
FusedView fuseFiles(const FuseFilesOptions& options);

//! Writes `view` to `out_dir` (replacing it) through a temporary sibling folder renamed into place
//! at the end, so that a failure leaves no partial folder; returns fused.json's document.
Json writeFusedView(const FusedView& view, const FuseFilesOptions& inputs,
                    const std::string& out_dir, const ProgressOptions& progress = {});

}  // namespace mop::fusion
