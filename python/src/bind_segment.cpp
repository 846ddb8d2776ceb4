#include <pybind11/stl.h>

#include "bindings.hpp"
#include "convert.hpp"
#include "mop/core/error.hpp"
#include "mop/segment/inhand_segmenter.hpp"

namespace mop::python {

void bindSegment(py::module_ m) {
  m.def(
      "inhand",
      [](const py::object& color, const py::dict& camera, const py::object& T_object_in_camera,
         const py::object& box_size, const py::object& right, double baseline,
         const py::object& self_mask, bool extended, std::uint64_t seed) {
        segment::InHandSegmenterOptions o =
            extended ? segment::extendedOptions() : segment::InHandSegmenterOptions{};
        o.seed = seed;
        const cv::Mat bgr = colorFromArray(color, "color");
        const PinholeCamera cam = cameraFromDict(camera, "camera");
        const auto T = requireArray<double>(T_object_in_camera, "T_object_in_camera", {4, 4},
                                            "float array of shape (4, 4)");
        segment::ObjectBox box;
        for (int r = 0; r < 4; ++r)
          for (int c = 0; c < 4; ++c) box.T_object_in_camera.matrix()(r, c) = T.at(r, c);
        const Eigen::VectorXd size = vectorXdFromArray(box_size, "box_size");
        if (size.size() != 3) throw InvalidArgument("box_size: expected 3 edges [m]");
        box.size = size;
        box.validate();
        segment::StereoInput stereo;
        if (!right.is_none()) stereo = {colorFromArray(right, "right"), {}, baseline};
        const cv::Mat self =
            self_mask.is_none() ? cv::Mat() : maskFromArray(self_mask, "self_mask");
        segment::InHandSegmentation r;
        {
          py::gil_scoped_release unlocked;
          r = segment::InHandSegmenter(o).segment(bgr, cam, box, stereo, self);
        }
        return py::dict(py::arg("mask") = matToArray(r.mask), py::arg("ok") = r.ok,
                        py::arg("message") = r.message, py::arg("object_pixels") = r.object_pixels,
                        py::arg("ms") = r.timing.total_ms);
      },
      py::arg("color"), py::arg("camera"), py::arg("T_object_in_camera"), py::arg("box_size"),
      py::arg("right") = py::none(), py::arg("baseline") = 0.0, py::arg("self_mask") = py::none(),
      py::arg("extended") = true, py::arg("seed") = 0,
      "Figure/ground segmentation of a held object (sec. 3.1.2): colour image uint8 RGB "
      "[H,W,3], camera dict, the expected-object box (4x4 pose in the camera frame, 3 edges "
      "[m]), optionally the stereo partner image and baseline [m], and the robot's own pixels. "
      "extended: mop's defaults beyond the dissertation (docs/segment.md). Returns dict(mask "
      "uint8, ok, message, object_pixels, ms).");
}

}  // namespace mop::python
