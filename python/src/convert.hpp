#pragma once
// numpy ↔ mop conversions of the Python module. Every input array is checked for its dtype and
// shape; a mismatch is a mop::InvalidArgument (Python: mop.InvalidArgument, a ValueError) that
// names the argument, what was expected and what was given, never a crash.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>

#include "mop/core/camera.hpp"
#include "mop/core/rgbd_frame.hpp"
#include "mop/io/point_cloud.hpp"

namespace mop::python {

namespace py = pybind11;

//! "float32 array of shape (480, 640, 3)" for messages.
std::string describeArray(const py::array& a);

//! A C-contiguous copy-free (when possible) view of `obj` as an array of dtype T with `ndim`
//! dimensions; `shape` entries < 0 accept any size. `what` names the argument in errors.
//! Floating types accept float32 and float64 input (converted); integer types require that exact
//! dtype.
template <class T>
py::array_t<T, py::array::c_style> requireArray(const py::handle& obj, const std::string& what,
                                                std::vector<py::ssize_t> shape,
                                                const std::string& expected);

//! Organized (height > 1) or unorganized cloud from xyz [N,3] (float), rgb [N,3] uint8 or None
//! (white), N = width × height.
CloudXYZRGBA cloudFromArrays(const py::handle& xyz, const py::handle& rgb, int width, int height);
//! dict(xyz=[N,3] float32, rgb=[N,3] uint8, width, height).
py::dict cloudToDict(const CloudXYZRGBA& cloud);

//! Images: colour (H,W,3) uint8 RGB ↔ CV_8UC3 BGR; depth (H,W) float32 [m]; mask (H,W) uint8;
//! points (H,W,3) float32.
cv::Mat colorFromArray(const py::handle& obj, const std::string& what);
cv::Mat depthFromArray(const py::handle& obj, const std::string& what);
cv::Mat maskFromArray(const py::handle& obj, const std::string& what);
cv::Mat pointsFromArray(const py::handle& obj, const std::string& what);
py::array colorToArray(const cv::Mat& bgr);
py::array matToArray(const cv::Mat& m);  // any depth and channel count, copied

//! Camera ↔ dict(fx, fy, cx, cy, width, height).
PinholeCamera cameraFromDict(const py::handle& obj, const std::string& what);
py::dict cameraToDict(const PinholeCamera& c);

//! RGB-D frame ↔ dict(color, depth, mask (or None), camera).
RgbdFrame frameFromDict(const py::handle& obj, const std::string& what);
py::dict frameToDict(const RgbdFrame& f);

Eigen::VectorXf vectorFromArray(const py::handle& obj, const std::string& what);
Eigen::VectorXd vectorXdFromArray(const py::handle& obj, const std::string& what);
py::array vectorToArray(const Eigen::VectorXf& v);
py::array vectorToArray(const Eigen::VectorXd& v);

}  // namespace mop::python
