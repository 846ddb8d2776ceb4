#include "mop/io/kinect.hpp"

#include <cmath>
#include <filesystem>
#include <cstring>
#include <regex>
#include <sstream>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/io/image.hpp"

namespace fs = std::filesystem;

namespace mop::io {

namespace {
bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
}  // namespace

KinectFramePaths kinectFramePaths(const std::string& path) {
  std::string stem;
  for (const char* suffix : {"_depth.tiff", "_rgb.tiff", "_depth.tif", "_rgb.tif", ".xml"})
    if (endsWith(path, suffix)) {
      stem = path.substr(0, path.size() - std::strlen(suffix));
      break;
    }
  if (stem.empty()) {
    std::error_code ec;
    if (fs::exists(path + "_depth.tiff", ec)) stem = path;
  }
  if (stem.empty())
    throw IoError(path, "not a Kinect frame (expected <stem>_depth.tiff, <stem>_rgb.tiff or "
                        "<stem>.xml)");
  return {stem + "_depth.tiff", stem + "_rgb.tiff", stem + ".xml"};
}

bool looksLikeKinectFrame(const std::string& path) {
  return endsWith(path, "_depth.tiff") || endsWith(path, "_rgb.tiff") ||
         endsWith(path, "_depth.tif") || endsWith(path, "_rgb.tif");
}

KinectIntrinsics readKinectIntrinsics(const std::string& xml_path) {
  const std::string text = readTextFile(xml_path);
  // The file is two top-level elements <rgb> and <depth> holding numeric children; it is not a
  // well-formed XML document (two roots), so it is read element by element.
  auto section = [&](const std::string& name) {
    const std::regex re("<" + name + ">([\\s\\S]*?)</" + name + ">");
    std::smatch m;
    if (!std::regex_search(text, m, re))
      throw IoError(xml_path, "missing <" + name + "> element");
    return m[1].str();
  };
  auto number = [&](const std::string& sec, const std::string& secname, const std::string& tag) {
    const std::regex re("<" + tag + ">\\s*([^<]*?)\\s*</" + tag + ">");
    std::smatch m;
    if (!std::regex_search(sec, m, re))
      throw IoError(xml_path, "missing <" + tag + "> in <" + secname + ">");
    const std::string s = m[1].str();
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v))
      throw IoError(xml_path, "<" + secname + "><" + tag + "> is not a number: '" + s + "'");
    return v;
  };
  const std::string rgb = section("rgb"), depth = section("depth");
  KinectIntrinsics k;
  k.rgb_fx = number(rgb, "rgb", "focal_length_x");
  k.rgb_fy = number(rgb, "rgb", "focal_length_y");
  k.rgb_cx = number(rgb, "rgb", "principal_point_x");
  k.rgb_cy = number(rgb, "rgb", "principal_point_y");
  k.depth_fx = number(depth, "depth", "focal_length_x");
  k.depth_fy = number(depth, "depth", "focal_length_y");
  k.depth_cx = number(depth, "depth", "principal_point_x");
  k.depth_cy = number(depth, "depth", "principal_point_y");
  k.depth_factor = number(depth, "depth", "z_multiplication_factor");
  for (double f : {k.rgb_fx, k.rgb_fy, k.depth_fx, k.depth_fy})
    if (!(f > 0)) throw IoError(xml_path, "focal lengths must be positive");
  if (!(k.depth_factor > 0)) throw IoError(xml_path, "z_multiplication_factor must be positive");
  return k;
}

RgbdFrame readKinectFrame(const std::string& path) {
  const KinectFramePaths p = kinectFramePaths(path);
  const KinectIntrinsics k = readKinectIntrinsics(p.xml);
  const cv::Mat counts = readDepth16(p.depth);
  const cv::Mat color = readColorImage(p.rgb);
  if (counts.size() != color.size()) {
    std::ostringstream s;
    s << "depth is " << counts.cols << "x" << counts.rows << " but " << p.rgb << " is "
      << color.cols << "x" << color.rows;
    throw IoError(p.depth, s.str());
  }
  if (k.depth_fx != k.rgb_fx || k.depth_fy != k.rgb_fy || k.depth_cx != k.rgb_cx ||
      k.depth_cy != k.rgb_cy)
    throw IoError(p.xml, "depth and rgb intrinsics differ: the depth is not registered to the "
                         "colour image, which this reader requires");
  RgbdFrame f;
  f.color = color;
  f.depth = depthCountsToMetres(counts, k.depth_factor);
  Intrinsics in;
  in.fx = k.rgb_fx;
  in.fy = k.rgb_fy;
  in.cx = k.rgb_cx;
  in.cy = k.rgb_cy;
  in.width = color.cols;
  in.height = color.rows;
  try {
    f.camera = PinholeCamera(in);
  } catch (const InvalidArgument& e) {
    throw IoError(p.xml, e.what());
  }
  f.validate(p.depth);
  return f;
}

}  // namespace mop::io
