#include "convert.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <type_traits>

#include "mop/core/error.hpp"

namespace mop::python {

std::string describeArray(const py::array& a) {
  std::ostringstream s;
  s << py::str(a.dtype()).cast<std::string>() << " array of shape (";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) s << (k ? ", " : "") << a.shape(k);
  s << (a.ndim() == 1 ? ",)" : ")");
  return s.str();
}

template <class T>
py::array_t<T, py::array::c_style> requireArray(const py::handle& obj, const std::string& what,
                                                std::vector<py::ssize_t> shape,
                                                const std::string& expected) {
  if (!py::isinstance<py::array>(obj))
    throw InvalidArgument(what + ": expected a numpy " + expected + ", got " +
                          py::str(py::type::handle_of(obj)).cast<std::string>());
  const auto a = py::reinterpret_borrow<py::array>(obj);
  const char kind = a.dtype().kind();
  const bool dtype_ok =
      std::is_floating_point_v<T> ? kind == 'f' : a.dtype().is(py::dtype::of<T>());
  bool shape_ok = dtype_ok && a.ndim() == static_cast<py::ssize_t>(shape.size());
  for (std::size_t k = 0; shape_ok && k < shape.size(); ++k)
    shape_ok = shape[k] < 0 || a.shape(static_cast<py::ssize_t>(k)) == shape[k];
  if (!shape_ok)
    throw InvalidArgument(what + ": expected a " + expected + ", got a " + describeArray(a));
  return py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(obj);
}

template py::array_t<float, py::array::c_style> requireArray<float>(const py::handle&,
                                                                    const std::string&,
                                                                    std::vector<py::ssize_t>,
                                                                    const std::string&);
template py::array_t<double, py::array::c_style> requireArray<double>(const py::handle&,
                                                                      const std::string&,
                                                                      std::vector<py::ssize_t>,
                                                                      const std::string&);
template py::array_t<std::uint8_t, py::array::c_style> requireArray<std::uint8_t>(
    const py::handle&, const std::string&, std::vector<py::ssize_t>, const std::string&);

CloudXYZRGBA cloudFromArrays(const py::handle& xyz_obj, const py::handle& rgb_obj, int width,
                             int height) {
  if (width <= 0 || height <= 0)
    throw InvalidArgument("width, height: must be positive, got " + std::to_string(width) + " x " +
                          std::to_string(height));
  const py::ssize_t n = static_cast<py::ssize_t>(width) * height;
  const std::string n_text = std::to_string(n) + " = width x height";
  const auto xyz =
      requireArray<float>(xyz_obj, "xyz", {n, 3}, "float array of shape (" + n_text + ", 3)");
  py::array_t<std::uint8_t, py::array::c_style> rgb;
  const bool has_rgb = !rgb_obj.is_none();
  if (has_rgb)
    rgb = requireArray<std::uint8_t>(rgb_obj, "rgb", {n, 3},
                                     "uint8 array of shape (" + n_text + ", 3)");
  CloudXYZRGBA cloud;
  cloud.width = static_cast<std::uint32_t>(width);
  cloud.height = static_cast<std::uint32_t>(height);
  cloud.is_dense = false;
  cloud.points.resize(static_cast<std::size_t>(n));
  const float* p = xyz.data();
  const std::uint8_t* c = has_rgb ? rgb.data() : nullptr;
  for (py::ssize_t i = 0; i < n; ++i) {
    auto& q = cloud.points[static_cast<std::size_t>(i)];
    q.x = p[3 * i];
    q.y = p[3 * i + 1];
    q.z = p[3 * i + 2];
    q.r = c ? c[3 * i] : 255;
    q.g = c ? c[3 * i + 1] : 255;
    q.b = c ? c[3 * i + 2] : 255;
    q.a = 255;
  }
  return cloud;
}

py::dict cloudToDict(const CloudXYZRGBA& cloud) {
  const auto n = static_cast<py::ssize_t>(cloud.size());
  py::array_t<float> xyz({n, py::ssize_t{3}});
  py::array_t<std::uint8_t> rgb({n, py::ssize_t{3}});
  float* p = xyz.mutable_data();
  std::uint8_t* c = rgb.mutable_data();
  for (py::ssize_t i = 0; i < n; ++i) {
    const auto& q = cloud.points[static_cast<std::size_t>(i)];
    p[3 * i] = q.x;
    p[3 * i + 1] = q.y;
    p[3 * i + 2] = q.z;
    c[3 * i] = q.r;
    c[3 * i + 1] = q.g;
    c[3 * i + 2] = q.b;
  }
  py::dict d;
  d["xyz"] = xyz;
  d["rgb"] = rgb;
  d["width"] = cloud.width;
  d["height"] = cloud.height;
  return d;
}

cv::Mat colorFromArray(const py::handle& obj, const std::string& what) {
  const auto a = requireArray<std::uint8_t>(obj, what, {-1, -1, 3},
                                            "uint8 RGB image of shape (height, width, 3)");
  cv::Mat rgb(static_cast<int>(a.shape(0)), static_cast<int>(a.shape(1)), CV_8UC3,
              const_cast<std::uint8_t*>(a.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

cv::Mat depthFromArray(const py::handle& obj, const std::string& what) {
  const auto a =
      requireArray<float>(obj, what, {-1, -1}, "float depth image [m] of shape (height, width)");
  return cv::Mat(static_cast<int>(a.shape(0)), static_cast<int>(a.shape(1)), CV_32FC1,
                 const_cast<float*>(a.data()))
      .clone();
}

cv::Mat maskFromArray(const py::handle& obj, const std::string& what) {
  const auto a =
      requireArray<std::uint8_t>(obj, what, {-1, -1}, "uint8 mask of shape (height, width)");
  return cv::Mat(static_cast<int>(a.shape(0)), static_cast<int>(a.shape(1)), CV_8UC1,
                 const_cast<std::uint8_t*>(a.data()))
      .clone();
}

cv::Mat pointsFromArray(const py::handle& obj, const std::string& what) {
  const auto a = requireArray<float>(obj, what, {-1, -1, 3},
                                     "float points image [m] of shape (height, width, 3)");
  return cv::Mat(static_cast<int>(a.shape(0)), static_cast<int>(a.shape(1)), CV_32FC3,
                 const_cast<float*>(a.data()))
      .clone();
}

py::array matToArray(const cv::Mat& m) {
  const cv::Mat c = m.isContinuous() ? m : m.clone();
  py::dtype dt;
  switch (c.depth()) {
    case CV_8U:
      dt = py::dtype::of<std::uint8_t>();
      break;
    case CV_16U:
      dt = py::dtype::of<std::uint16_t>();
      break;
    case CV_32S:
      dt = py::dtype::of<std::int32_t>();
      break;
    case CV_32F:
      dt = py::dtype::of<float>();
      break;
    case CV_64F:
      dt = py::dtype::of<double>();
      break;
    default:
      throw DataError("image of an unsupported OpenCV depth " + std::to_string(c.depth()));
  }
  std::vector<py::ssize_t> shape{c.rows, c.cols};
  if (c.channels() > 1) shape.push_back(c.channels());
  py::array out(dt, shape);
  std::memcpy(out.mutable_data(), c.data, c.total() * c.elemSize());
  return out;
}

py::array colorToArray(const cv::Mat& bgr) {
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return matToArray(rgb);
}

PinholeCamera cameraFromDict(const py::handle& obj, const std::string& what) {
  if (!py::isinstance<py::dict>(obj))
    throw InvalidArgument(what + ": expected a dict(fx, fy, cx, cy, width, height)");
  const auto d = py::reinterpret_borrow<py::dict>(obj);
  Intrinsics in;
  for (const char* k : {"fx", "fy", "cx", "cy", "width", "height"})
    if (!d.contains(k)) throw InvalidArgument(what + ": missing key '" + k + "'");
  in.fx = d["fx"].cast<double>();
  in.fy = d["fy"].cast<double>();
  in.cx = d["cx"].cast<double>();
  in.cy = d["cy"].cast<double>();
  in.width = d["width"].cast<int>();
  in.height = d["height"].cast<int>();
  in.validate();
  return PinholeCamera(in);
}

py::dict cameraToDict(const PinholeCamera& c) {
  py::dict d;
  d["fx"] = c.intrinsics().fx;
  d["fy"] = c.intrinsics().fy;
  d["cx"] = c.intrinsics().cx;
  d["cy"] = c.intrinsics().cy;
  d["width"] = c.width();
  d["height"] = c.height();
  return d;
}

RgbdFrame frameFromDict(const py::handle& obj, const std::string& what) {
  if (!py::isinstance<py::dict>(obj))
    throw InvalidArgument(what + ": expected a dict(color, depth, camera[, mask])");
  const auto d = py::reinterpret_borrow<py::dict>(obj);
  for (const char* k : {"color", "depth", "camera"})
    if (!d.contains(k)) throw InvalidArgument(what + ": missing key '" + k + "'");
  RgbdFrame f;
  f.color = colorFromArray(d["color"], what + "['color']");
  f.depth = depthFromArray(d["depth"], what + "['depth']");
  if (d.contains("mask") && !d["mask"].is_none())
    f.mask = maskFromArray(d["mask"], what + "['mask']");
  f.camera = cameraFromDict(d["camera"], what + "['camera']");
  f.validate(what);
  return f;
}

py::dict frameToDict(const RgbdFrame& f) {
  py::dict d;
  d["color"] = colorToArray(f.color);
  d["depth"] = matToArray(f.depth);
  d["mask"] = f.mask.empty() ? py::object(py::none()) : py::object(matToArray(f.mask));
  d["camera"] = cameraToDict(f.camera);
  return d;
}

// Short vectors may come as lists or tuples of numbers too.
py::object asArray(const py::handle& obj) {
  if (py::isinstance<py::list>(obj) || py::isinstance<py::tuple>(obj))
    return py::module_::import("numpy").attr("asarray")(obj, "float64");
  return py::reinterpret_borrow<py::object>(obj);
}

Eigen::VectorXf vectorFromArray(const py::handle& obj, const std::string& what) {
  const auto a = requireArray<float>(asArray(obj), what, {-1}, "1-D float array");
  return Eigen::Map<const Eigen::VectorXf>(a.data(), a.shape(0));
}

Eigen::VectorXd vectorXdFromArray(const py::handle& obj, const std::string& what) {
  const auto a = requireArray<double>(asArray(obj), what, {-1}, "1-D float array");
  return Eigen::Map<const Eigen::VectorXd>(a.data(), a.shape(0));
}

py::array vectorToArray(const Eigen::VectorXf& v) {
  py::array_t<float> a(v.size());
  std::copy(v.data(), v.data() + v.size(), a.mutable_data());
  return a;
}

py::array vectorToArray(const Eigen::VectorXd& v) {
  py::array_t<double> a(v.size());
  std::copy(v.data(), v.data() + v.size(), a.mutable_data());
  return a;
}

}  // namespace mop::python
