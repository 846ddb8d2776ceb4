// mop fuse: time-of-flight → colour registration (sec. 2.3.1) of one image pair.

#include <unistd.h>

#include <filesystem>
#include <iostream>

#include "cli.hpp"
#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/fusion/tof_to_color.hpp"
#include "mop/io/calibration.hpp"
#include "mop/io/image.hpp"
#include "mop/io/pcd.hpp"
#include "mop/io/point_cloud.hpp"

namespace fs = std::filesystem;

namespace mop::cli {

namespace {

struct FuseArgs {
  std::string color, depth, calibration, out;
  double depth_scale = 0.001;
  int upsample = 3;
  bool radial = false, force = false, json = false;
};

//! Organized cloud of the fused view (colour-camera frame, NaN = invalid).
CloudXYZRGBA fusedCloud(const fusion::FusedView& f) {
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

void runFuse(const FuseArgs& a, const GlobalOptions& g) {
  const fs::path out(a.out);
  std::error_code ec;
  if (fs::exists(out, ec) && !a.force)
    throw UsageError(a.out + ": output directory exists (use --force to replace it)");
  const io::TofColorCalibration cal = io::readTofColorCalibration(a.calibration);
  const cv::Mat color = io::readColorImage(a.color);
  const cv::Mat depth = io::readDepthMetres(a.depth, a.depth_scale);
  auto size = [](const cv::Mat& m) {
    return std::to_string(m.cols) + "x" + std::to_string(m.rows);
  };
  auto camSize = [](const PinholeCamera& c) {
    return std::to_string(c.width()) + "x" + std::to_string(c.height());
  };
  if (color.cols != cal.color.width() || color.rows != cal.color.height())
    throw IoError(a.color, "image is " + size(color) + " but the colour camera of " +
                               a.calibration + " is " + camSize(cal.color));
  if (depth.cols != cal.tof.width() || depth.rows != cal.tof.height())
    throw IoError(a.depth, "depth is " + size(depth) + " but the ToF camera of " + a.calibration +
                               " is " + camSize(cal.tof));
  fusion::TofToColorOptions o;
  o.upsample_factor = a.upsample;
  o.radial_depth = a.radial;
  const fusion::TofToColorRegistration reg(cal, o);
  fusion::FusedView f;
  try {
    f = reg.fuse(color, depth);
  } catch (const DataError& e) {
    throw IoError(a.depth, e.what());
  }
  Progress progress("fuse: writing", 4, g.progress());
  // Everything goes into a temporary sibling directory that is renamed into place at the end.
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
        {"upsample_factor", a.upsample},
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
    if (a.json) {
      Json j = meta;
      j["out"] = a.out;
      printJson(j);
    } else {
      std::cout << "fused " << f.color.cols << "x" << f.color.rows << " view, " << f.validCount()
                << " valid pixels -> " << a.out << "\n";
    }
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
}

}  // namespace

void registerFuseCommand(CLI::App& app, const GlobalOptions& g) {
  auto* cmd = topCommand(app, "fuse");
  auto a = std::make_shared<FuseArgs>();
  cmd->add_option("--color", a->color, "colour image (8-bit, the colour camera's resolution)")
      ->required();
  cmd->add_option("--depth", a->depth,
                  "ToF depth image: 16-bit counts (see --depth-scale) or 32-bit float metres")
      ->required();
  cmd->add_option("--calibration", a->calibration, "ToF/colour calibration JSON (docs/formats.md)")
      ->required();
  cmd->add_option("--out", a->out, "output directory (must not exist unless --force)")->required();
  cmd->add_option("--depth-scale", a->depth_scale, "metres per count of a 16-bit depth image")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--upsample", a->upsample, "bilinear depth upsampling factor (thesis: 3)")
      ->check(CLI::Range(1, 16))
      ->capture_default_str();
  cmd->add_flag("--radial-depth", a->radial, "depth holds distances along the rays, not z");
  cmd->add_flag("--force", a->force, "replace an existing output directory");
  cmd->add_flag("--json", a->json, "print a JSON summary on stdout");
  cmd->callback([a, &g]() { runFuse(*a, g); });
}

}  // namespace mop::cli
