#include "mop/fusion/fused_view_file.hpp"

#include <unistd.h>

#include <filesystem>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/io/calibration.hpp"
#include "mop/io/image.hpp"
#include "mop/io/pcd.hpp"
#include "mop/io/point_cloud.hpp"

namespace fs = std::filesystem;

namespace mop::fusion {

namespace {

//! Organized cloud of the fused view (colour-camera frame, NaN = invalid).
CloudXYZRGBA fusedCloud(const FusedView& f) {
  CloudXYZRGBA c(f.points.cols, f.points.rows);
  c.is_dense = false;
  for (int v = 0; v < f.points.rows; ++v)
    for (int u = 0; u < f.points.cols; ++u) {
      const cv::Vec3f p = f.points.at<cv::Vec3f>(v, u);
      const cv::Vec3b col = f.color.at<cv::Vec3b>(v, u);
      auto& q = c(u, v);
      q.x = p[0];
      q.y = p[1];
      q.z = p[2];
      q.b = col[0];
      q.g = col[1];
      q.r = col[2];
      q.a = 255;
    }
  return c;
}

std::string sizeText(int cols, int rows) {
  return std::to_string(cols) + "x" + std::to_string(rows);
}

}  // namespace

FusedView fuseFiles(const FuseFilesOptions& a) {
  const io::TofColorCalibration cal = io::readTofColorCalibration(a.calibration);
  const cv::Mat color = io::readColorImage(a.color);
  const cv::Mat depth = io::readDepthMetres(a.depth, a.depth_scale);
  if (color.cols != cal.color.width() || color.rows != cal.color.height())
    throw IoError(a.color, "image is " + sizeText(color.cols, color.rows) +
                               " but the colour camera of " + a.calibration + " is " +
                               sizeText(cal.color.width(), cal.color.height()));
  if (depth.cols != cal.tof.width() || depth.rows != cal.tof.height())
    throw IoError(a.depth, "depth is " + sizeText(depth.cols, depth.rows) +
                               " but the ToF camera of " + a.calibration + " is " +
                               sizeText(cal.tof.width(), cal.tof.height()));
  const TofToColorRegistration reg(cal, a.fusion);
  try {
    return reg.fuse(color, depth);
  } catch (const DataError& e) {
    throw IoError(a.depth, e.what());
  }
}

Json writeFusedView(const FusedView& f, const FuseFilesOptions& a, const std::string& out_dir,
                    const ProgressOptions& progress_options) {
  Progress progress("fuse: writing", 4, progress_options);
  const fs::path out(out_dir);
  std::error_code ec;
  const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
  fs::create_directories(parent, ec);
  const fs::path tmp =
      parent / (".tmp." + out.filename().string() + "." + std::to_string(::getpid()));
  fs::remove_all(tmp, ec);
  try {
    fs::create_directories(tmp);
    io::writeImageAtomic((tmp / "fused_color.png").string(), f.color);
    progress.advance();
    io::writeImageAtomic((tmp / "fused_valid.png").string(), f.valid);
    progress.advance();
    io::writePcd((tmp / "fused_cloud.pcd").string(), fusedCloud(f));
    progress.advance();
    const Json meta = {
        {"format", "mop-fused-view"},
        {"version", 1},
        {"width", f.color.cols},
        {"height", f.color.rows},
        {"valid", f.validCount()},
        {"upsample_factor", a.fusion.upsample_factor},
        {"camera", toJson(f.camera)},
        {"frame",
         "points in the colour camera frame [m]; camera.T_camera_in_world "
         "= T_tof_in_color"},
        {"inputs", {{"color", a.color}, {"depth", a.depth}, {"calibration", a.calibration}}},
        {"files",
         {{"color", "fused_color.png"},
          {"valid", "fused_valid.png"},
          {"cloud", "fused_cloud.pcd"}}}};
    writeJsonFile((tmp / "fused.json").string(), meta);
    progress.advance();
    if (fs::exists(out, ec)) fs::remove_all(out);
    fs::rename(tmp, out);
    progress.finish();
    return meta;
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
}

}  // namespace mop::fusion
