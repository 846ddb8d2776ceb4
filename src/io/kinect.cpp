#include "mop/io/kinect.hpp"

#include <cmath>
#include <sstream>

#include "mop/core/error.hpp"
#include "mop/core/files.hpp"
#include "mop/io/image.hpp"

namespace mop::io {

KinectIntrinsics readKinectIntrinsics(const std::string& xml_path) {
  const std::string text = readTextFile(xml_path);
  // The file is two top-level elements <rgb> and <depth> holding numeric children; it is not a
  // well-formed XML document (two roots), so it is read element by element.
  // Plain string search, not std::regex: libstdc++'s regex matcher recurses once per input
  // character and overflowed the stack on a 100 kB element (fuzz/regressions/kinect/).
  auto between = [&](const std::string& in, const std::string& name, std::string& out) {
    const std::string open = "<" + name + ">", close = "</" + name + ">";
    const std::size_t b = in.find(open);
    if (b == std::string::npos) return false;
    const std::size_t e = in.find(close, b + open.size());
    if (e == std::string::npos) return false;
    out = in.substr(b + open.size(), e - b - open.size());
    return true;
  };
  auto section = [&](const std::string& name) {
    std::string out;
    if (!between(text, name, out)) throw IoError(xml_path, "missing <" + name + "> element");
    return out;
  };
  auto number = [&](const std::string& sec, const std::string& secname, const std::string& tag) {
    std::string s;
    if (!between(sec, tag, s) || s.find('<') != std::string::npos)
      throw IoError(xml_path, "missing <" + tag + "> in <" + secname + ">");
    const auto first = s.find_first_not_of(" \t\r\n\f\v");
    const auto last = s.find_last_not_of(" \t\r\n\f\v");
    s = first == std::string::npos ? std::string() : s.substr(first, last - first + 1);
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v))
      throw IoError(xml_path,
                    "<" + secname + "><" + tag + "> is not a number: '" + s.substr(0, 40) + "'");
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
    throw IoError(p.xml,
                  "depth and rgb intrinsics differ: the depth is not registered to the "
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
