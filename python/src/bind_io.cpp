#include <pybind11/stl.h>

#include "bindings.hpp"
#include "convert.hpp"
#include "mop/core/error.hpp"
#include "mop/io/kinect.hpp"
#include "mop/io/pcd.hpp"

namespace mop::python {

void bindIo(py::module_ m) {
  m.def(
      "read_pcd",
      [](const std::string& path) {
        io::LabelledCloud c;
        {
          py::gil_scoped_release unlocked;
          c = io::readPcd(path);
        }
        py::dict d = cloudToDict(*c.cloud);
        if (c.hasLabels()) {
          py::array_t<std::uint32_t> label(static_cast<py::ssize_t>(c.labels.size()));
          std::copy(c.labels.begin(), c.labels.end(), label.mutable_data());
          d["label"] = label;
        } else {
          d["label"] = py::none();
        }
        return d;
      },
      py::arg("path"),
      "Reads a PCD cloud: dict(xyz=float32 [N,3] (NaN = no point), rgb=uint8 [N,3], "
      "label=uint32 [N] or None, width, height); organized clouds are row-major, "
      "N = width x height. IoError names the file.");
  m.def(
      "write_pcd",
      [](const std::string& path, const py::object& xyz, const py::object& rgb, int width,
         int height, const py::object& label) {
        const CloudXYZRGBA cloud = cloudFromArrays(xyz, rgb, width, height);
        std::vector<std::uint32_t> labels;
        if (!label.is_none()) {
          if (!py::isinstance<py::array>(label) ||
              !py::reinterpret_borrow<py::array>(label).dtype().is(py::dtype::of<std::uint32_t>()))
            throw InvalidArgument("label: expected a uint32 array of shape (N,)");
          const auto l = py::array_t<std::uint32_t, py::array::c_style>::ensure(label);
          if (l.ndim() != 1 || static_cast<std::size_t>(l.shape(0)) != cloud.size())
            throw InvalidArgument("label: expected a uint32 array of shape (" +
                                  std::to_string(cloud.size()) + ",), got a " + describeArray(l));
          labels.assign(l.data(), l.data() + l.shape(0));
        }
        py::gil_scoped_release unlocked;
        io::writePcd(path, cloud, labels);
      },
      py::arg("path"), py::arg("xyz"), py::arg("rgb") = py::none(), py::arg("width"),
      py::arg("height") = 1, py::arg("label") = py::none(),
      "Writes a binary_compressed PCD atomically (with a label field when label is given).");
  m.def(
      "read_kinect_frame",
      [](const std::string& path) {
        RgbdFrame f;
        {
          py::gil_scoped_release unlocked;
          f = io::readKinectFrame(path);
        }
        return frameToDict(f);
      },
      py::arg("path"),
      "Reads a Kinect frame (<stem>_depth.tiff, <stem>_rgb.tiff, <stem>.xml; any of them or the "
      "stem): dict(color=uint8 RGB [H,W,3], depth=float32 [m] [H,W], mask=None, camera=dict).");
  m.def(
      "frame_to_cloud",
      [](const py::dict& frame) {
        const RgbdFrame f = frameFromDict(frame, "frame");
        return cloudToDict(*toOrganizedCloud(f));
      },
      py::arg("frame"),
      "The organized cloud of an RGB-D frame dict: dict(xyz, rgb, width, height).");
}

}  // namespace mop::python
