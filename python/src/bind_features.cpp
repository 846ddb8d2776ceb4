#include <pybind11/stl.h>

#include "bindings.hpp"
#include "convert.hpp"
#include "mop/core/error.hpp"
#include "mop/features/extraction.hpp"
#include "mop/features/registry.hpp"
#include "mop/fusion/tof_to_color.hpp"
#include "mop/io/calibration.hpp"

namespace mop::python {

features::ObjectView objectViewFromDict(const py::handle& obj, const std::string& what);

namespace {

Json jsonFromPython(const py::handle& obj) {
  // Options are plain dicts of numbers, bools and strings: through Python's json module.
  const auto dumps = py::module_::import("json").attr("dumps");
  return Json::parse(dumps(obj).cast<std::string>());
}

// Views held in a Python list of dicts (color, points, camera, mask, seed, category, instance);
// load() is called from extraction worker threads, so it takes the GIL.
class ListViewSource : public features::ViewSource {
 public:
  explicit ListViewSource(py::list views) : views_(std::move(views)) {
    for (std::size_t i = 0; i < views_.size(); ++i) {
      const py::handle v = views_[i];
      const std::string what = "views[" + std::to_string(i) + "]";
      if (!py::isinstance<py::dict>(v)) throw InvalidArgument(what + ": expected a dict");
      const auto d = py::reinterpret_borrow<py::dict>(v);
      if (!d.contains("category")) throw InvalidArgument(what + ": missing key 'category'");
      features::ViewFeatures id;
      id.category = d["category"].cast<std::string>();
      id.instance = d.contains("instance") ? d["instance"].cast<std::string>() : id.category;
      id.index = d.contains("index") ? d["index"].cast<int>() : static_cast<int>(i);
      ids_.push_back(id);
    }
  }
  ~ListViewSource() override {
    py::gil_scoped_acquire gil;
    views_ = py::list();
  }
  std::size_t size() const override { return ids_.size(); }
  features::ViewFeatures id(std::size_t i) const override { return ids_.at(i); }
  features::ObjectView load(std::size_t i) const override {
    py::gil_scoped_acquire gil;
    return objectViewFromDict(views_[i], "views[" + std::to_string(i) + "]");
  }

 private:
  py::list views_;
  std::vector<features::ViewFeatures> ids_;
};

std::vector<features::DescriptorInstance> descriptorsOf(const py::object& names,
                                                        const py::dict& options,
                                                        std::vector<std::string>& which) {
  const features::DescriptorRegistry registry = features::builtinRegistry();
  which = names.is_none() ? registry.names() : names.cast<std::vector<std::string>>();
  std::vector<features::DescriptorInstance> descriptors;
  for (const auto& n : which) {
    Json o = Json::object();
    if (options.contains(n.c_str())) o = jsonFromPython(options[n.c_str()]);
    descriptors.push_back(registry.create(n, o));
  }
  return descriptors;
}

}  // namespace

void bindFeatures(py::module_ m) {
  m.def(
      "fuse",
      [](const std::string& calibration, const py::object& color, const py::object& tof_depth,
         int upsample_factor, bool radial_depth) {
        const io::TofColorCalibration cal = io::readTofColorCalibration(calibration);
        fusion::TofToColorOptions o;
        o.upsample_factor = upsample_factor;
        o.radial_depth = radial_depth;
        o.validate();
        const cv::Mat c = colorFromArray(color, "color");
        const cv::Mat d = depthFromArray(tof_depth, "tof_depth");
        fusion::FusedView f;
        {
          py::gil_scoped_release unlocked;
          f = fusion::TofToColorRegistration(cal, o).fuse(c, d);
        }
        py::dict out;
        out["color"] = colorToArray(f.color);
        out["points"] = matToArray(f.points);
        out["valid"] = matToArray(f.valid);
        out["camera"] = cameraToDict(f.camera);
        return out;
      },
      py::arg("calibration"), py::arg("color"), py::arg("tof_depth"),
      py::arg("upsample_factor") = 3, py::arg("radial_depth") = false,
      "Time-of-flight -> colour registration (sec. 2.3.1, Eq. 1-2, `mop fuse`): calibration "
      "JSON file, colour image uint8 RGB [H,W,3], ToF depth float [m] at the ToF camera's "
      "resolution. Returns dict(color, points (float32 [h,w,3] colour-camera frame, NaN = "
      "invalid), valid (uint8), camera) on the upsampled ToF grid: an object view without mask.");
  m.def(
      "names", []() { return features::builtinRegistry().names(); },
      "Names of the eight built-in descriptors (four 2D, four 3D; docs/features.md).");
  m.def(
      "compute",
      [](const py::dict& view, const py::object& names, const py::dict& options) {
        const features::ObjectView v = objectViewFromDict(view, "view");
        std::vector<std::string> which;
        const auto descriptors = descriptorsOf(names, options, which);
        std::vector<cv::Mat> values;
        {
          py::gil_scoped_release unlocked;
          values = features::computeDescriptors(v, descriptors);
        }
        py::dict out;
        for (std::size_t k = 0; k < which.size(); ++k) {
          py::array a = matToArray(values[k]);
          if (!descriptors[k].isBagOfWords()) a = a.attr("reshape")(-1);
          out[py::str(which[k])] = a;
        }
        return out;
      },
      py::arg("view"), py::arg("names") = py::none(), py::arg("options") = py::dict(),
      "Descriptors of an object view dict(color uint8 RGB [H,W,3], points float32 [H,W,3], "
      "camera, mask=None, seed=0): name -> float32 vector (global descriptors) or [n, d] local "
      "descriptors (bag-of-words ones: surf, selfsim). names: a subset of names(); options: "
      "name -> dict of that descriptor's options (docs/features.md).");
  m.def(
      "extract",
      [](const py::list& views, const std::string& out, const py::object& names,
         const py::dict& options, int threads, const std::string& dataset) {
        std::vector<std::string> which;
        const auto descriptors = descriptorsOf(names, options, which);
        features::ExtractionOptions eo;
        eo.threads = threads;
        eo.resume = false;
        eo.validate();
        ListViewSource source(views);
        ProgressOptions quiet;
        quiet.quiet = true;
        features::ExtractionResult r;
        {
          py::gil_scoped_release unlocked;
          r = features::extractFeatures(source, descriptors, dataset, out, eo, quiet);
        }
        return r.views;
      },
      py::arg("views"), py::arg("out"), py::arg("names") = py::none(),
      py::arg("options") = py::dict(), py::arg("threads") = 0, py::arg("dataset") = "python",
      "Computes the descriptors of every view into a feature file (what `mop features` "
      "writes; mop.classify.train reads it). views: list of object view dicts with "
      "category (the class) and instance (the object; default: the category). Returns the "
      "number of views written.");
}

}  // namespace mop::python
